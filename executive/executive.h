#ifndef SEXTANT_EXECUTIVE_EXECUTIVE_H_
#define SEXTANT_EXECUTIVE_EXECUTIVE_H_

// The plan executive: the paper's Algorithm 1 run once per tick over a flexible plan.
//
// Per tick, in this order:
//   1. apply the queued observations (step started / ended / failed at time t, prev_now <= t <=
//      now), executing the timepoints in the STN at their observed times. They are applied
//      BEFORE now advances so that an end observed between two ticks lands at its true time
//      (after AdvanceNow every open timepoint has lb >= now and an earlier time would no longer
//      fit);
//   2. advance the STN's now to the tick's time (timepoints that can no longer be on time are
//      reported as overdue);
//   3. let the policy search refresh (BeginTick);
//   4. for every timepoint that is enabled, decide (Algorithm 1): a controllable one is
//      dispatched at once when its policy is EARLIEST_START, otherwise only once its latest
//      time is reached; dispatching executes it in the STN at max(now, lb) (its earliest moment
//      in this tick's period: a plan finer than the tick loses no time), which may enable others in the
//      same tick (zero-length separations), and those are decided in the same tick too. A
//      dispatch can also lower the latest time of a timepoint told to wait earlier in the tick
//      down to now: such a wait is decided again, and replaced by a dispatch.
//
// Enabled, precisely: a timepoint t is enabled when it is not executed, lb(t) < now + tick_period
// (it becomes possible within this tick's period; with a period of 1, lb(t) <= now), and every
// timepoint that must not come after it has executed. "Must not come after" is read off the
// STN's active constraints, per plan version: a constraint from u to t with min >= 0 (t - u >= 0:
// causal links, durations, threat orderings), or from t to u with max <= 0. When two timepoints
// are forced equal, the lower id goes first and the other follows in the same tick.
//
// Which timepoints the executive decides: action starts; action ends when controllable (flexible
// duration, min < max, under EndControl::kControllableIfFlexible); the start and end of goal
// steps (bookkeeping, decided by the goal's own policy). Contingent ends (fixed-duration actions,
// or every action under kAllContingent) are only observed. Timepoints of the initial step and of
// timed literals, and timepoints owned by no step, happen at their time: executed as soon as
// they are enabled.
//
// At the end of the mission (nothing left the executive will ever execute, see Done) the goal
// steps still open, deferred without a deadline (the problem's "be at the surface" goals, held
// until the end), are closed: their goals hold at the end and are recorded achieved.
//
// "Latest time reached": ub(t) < now + tick_period, i.e. waiting for the next tick would miss
// it. With a tick period of 1 this is the paper's "upper bound <= current tick".

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "executive/clock.h"
#include "executive/dispatch_limits.h"
#include "executive/policy_search.h"
#include "planner/plan.h"
#include "stn/network.h"

namespace sextant::executive {

using stn::TimepointId;

enum class ObservationKind { kStarted, kEnded, kFailed };

struct Observation {
  StepId step = -1;
  ObservationKind kind = ObservationKind::kEnded;
  Time at = 0;
  // The caller's name for it, given back in TickResult::observations (a server ties each
  // report to its outcome event with it); -1: none.
  int64_t tag = -1;
};

// What became of one observation applied in a tick.
struct ObservationOutcome {
  Observation observation;
  absl::Status status;  // OK: applied (or a confirmation of what was executed)
};

enum class DecisionAction { kDispatch, kWait };

enum class DecisionReason {
  kProactive,           // policy EARLIEST_START: dispatched as soon as enabled
  kLatestStartReached,  // deferred until its latest time, which is now
  kDeferred,            // waiting: policy LATEST_START and its latest time is later
  kScheduled,           // initial state, timed literal or internal timepoint: at its time
  kMissionEnd,          // a goal step closed when nothing else is left: its goal holds
};

struct Decision {
  int64_t tick = 0;
  Time now = 0;
  StepId step = -1;  // -1 for a timepoint owned by no step
  Happening happening = Happening::kStart;
  TimepointId timepoint = stn::kOrigin;
  Time at = 0;  // when it is dispatched: max(now, lb), within this tick's period
  DecisionAction action = DecisionAction::kWait;
  DecisionReason reason = DecisionReason::kDeferred;
  PolicyDecision policy;
  Time latest = stn::kInfinity;  // ub of the timepoint when decided
  // Added: a wait of dynamic controllability: the timepoint may not happen before the
  // contingent end of this step has been observed (or `wait_until` has passed); else -1.
  StepId waits_for_step = -1;
  Time wait_until = stn::kInfinity;
  std::vector<StepId> path;  // causal path to the goal the policy came from (when explaining)
  std::string explanation;   // readable (when explaining)
};

struct TickResult {
  Tick tick;
  std::vector<Decision> decisions;  // in decision order; dispatches and waits
  std::vector<stn::Network::Overdue> overdue;
  std::vector<StepId> failed;          // steps observed failed this tick
  // Observations or executions that could not be applied: first those of `observations`
  // (in their order), then the dispatches'.
  std::vector<absl::Status> errors;
  std::vector<ObservationOutcome> observations;  // every observation applied this tick
  // The dispatches of this tick that the network refused (also in `errors`): a timepoint
  // whose latest time passed while it waited on a predecessor (an end reported late), or a
  // timed literal whose time came while a step it must follow had not happened. The plan no
  // longer allows what must happen next: the caller repairs it (a server replans the rest).
  struct Refused {
    StepId step = -1;
    Happening happening = Happening::kStart;
    TimepointId timepoint = stn::kOrigin;
    Time at = 0;      // when it was to be dispatched
    Time latest = 0;  // its latest time in the network
  };
  std::vector<Refused> refused;
};

enum class EndControl {
  kControllableIfFlexible,  // an action's end is decided when min_duration < max_duration
  kAllContingent,           // every action's end is observed from the vehicle
};

struct ExecutiveOptions {
  Time tick_period = 1;
  bool explain = true;  // fill Decision::path and ::explanation
  EndControl end_control = EndControl::kControllableIfFlexible;
  // Added. Plans with contingent steps (GroundAction::contingent) are dispatched by a dynamic
  // execution strategy (executive/dispatch_limits.h): latest times leave room for the longest
  // contingent durations, and waits hold timepoints until a contingent end is seen. False:
  // the STN's bounds only, as if every duration were the planner's choice (for comparisons).
  bool dynamic_control = true;
  // How late a contingent end may be learnt: the vehicle's report reaches the executive at
  // its next round. < 0: one tick period.
  Time observation_delay = -1;
  // The limits' DC check folds what has executed into the origin (stn::DcOptions::
  // fold_executed): same limits, work in proportion to what is left. False: the whole plan
  // every time (the reference, for dispatch_dc_bench's side-by-side figures).
  bool fold_executed = true;
  // The limits' DC check is incremental (stn::DcMemo): after an execution it re-runs only the
  // back-propagations the change reaches and settles only the bounds it changes; same limits. False: a full check every time (the
  // reference, for the differential test and dispatch_dc_bench).
  bool incremental_dc = true;
};

// How the executive treats a timepoint (per plan version).
enum class TimepointRole { kControllable, kContingent, kScheduled, kUnused };

// The executive's state beyond its plan (which carries executions, statuses and the STN), for
// snapshots: restored over a plan equal to the live one, the executive decides as the live one
// would. Roles and successor lists are derived from the plan (Rebuild) and not part of it.
struct ExecutiveState {
  std::vector<int32_t> pending;       // per timepoint: predecessors not yet executed
  std::vector<TimepointId> frontier;  // ascending
  std::vector<Observation> queue;     // observations not yet applied
  int64_t last_tick = -1;
  Time last_now = -stn::kInfinity;
  std::vector<int32_t> search;        // PolicySearch::ExportState
  DispatchLimits::State limits;
};

class Executive {
 public:
  // Takes its own copy of the plan: it executes timepoints in that copy's STN and records step
  // and goal status there. INVALID_ARGUMENT (and nothing built) when the plan's steps or links
  // refer to timepoints or steps that do not exist, or `search` is null.
  static absl::StatusOr<std::unique_ptr<Executive>> Create(planner::Plan plan,
                                                           std::unique_ptr<PolicySearch> search,
                                                           ExecutiveOptions options = {});

  // Queues an observation for the next tick. INVALID_ARGUMENT (nothing queued) for a step that
  // does not exist, is inactive, or is not an action (only the vehicle's actions are observed).
  // Its time is checked when applied: an observation that cannot be applied is reported in
  // TickResult::errors.
  absl::Status Observe(const Observation& observation);

  // A new plan version (from the replanner, built on plan()). INVALID_ARGUMENT when its version
  // is not newer or it is malformed; the current plan then stays. Every cache is rebuilt.
  absl::Status ReplacePlan(planner::Plan plan);
  // The same; on success the previous plan is moved to *retired (not null) instead of being
  // destroyed here, so that a caller on a latency path (a server answering a goal edit) can
  // free it once its answer is out. On refusal *retired is left as it was.
  absl::Status ReplacePlan(planner::Plan plan, planner::Plan* retired);

  // Keeps the record of a goal that is not in the plan (refused at admission): appended to
  // plan().goals with the next id, which it returns. The plan's schedule, version and every
  // decision stay as they were (no step refers to it). INVALID_ARGUMENT for a goal with a step
  // or the status kAdmitted.
  absl::StatusOr<planner::GoalId> RecordGoal(planner::Goal goal);

  // One tick of Algorithm 1. INVALID_ARGUMENT (nothing changed) when the tick's time is earlier
  // than the previous tick's.
  absl::StatusOr<TickResult> Tick(const executive::Tick& tick);

  // Snapshots (ExecutiveState). Restore is Create over `plan` (the plan as exported, with its
  // version) followed by the state; INVALID_ARGUMENT when the state does not fit the plan.
  ExecutiveState ExportState() const;
  static absl::StatusOr<std::unique_ptr<Executive>> Restore(planner::Plan plan,
                                                            std::unique_ptr<PolicySearch> search,
                                                            ExecutiveOptions options,
                                                            ExecutiveState state);

  const planner::Plan& plan() const { return plan_; }
  PolicySearch& search() { return *search_; }
  const ExecutiveOptions& options() const { return options_; }
  TimepointRole role(TimepointId t) const;
  // No open timepoint left that the executive will ever execute or observe: the remaining ones
  // are deferred with an infinite latest time (the paper's Go(Surface, ?)) or wait on a failed
  // step.
  bool Done();

  // Added: the dynamic-control limits (empty for plans without contingent steps).
  DispatchLimits& limits() { return limits_; }
  // Added: the window the executive will use for an open controllable timepoint: the STN's
  // bounds, narrowed by the dynamic-control strategy on plans with contingent steps (what a
  // plan display should show as "room to defer"). Other timepoints: the STN's bounds.
  stn::Bounds DispatchWindow(TimepointId t);

  // "(go auv surface vent1)", "goal sample-vent2", "initial state", "timed literal 3".
  static std::string StepLabel(const planner::Plan& plan, StepId step);

 private:
  Executive(planner::Plan plan, std::unique_ptr<PolicySearch> search, ExecutiveOptions options);
  void Rebuild();  // per plan version: roles, predecessor lists, frontier; binds the search
  void OnExecuted(TimepointId t, std::vector<TimepointId>* newly_enabled);
  absl::Status Apply(const Observation& o);
  void Decide(TimepointId t, const executive::Tick& tick, TickResult* result,
              std::vector<TimepointId>* newly_enabled);
  std::string Explain(const Decision& d) const;
  // A time as the plan's texts write it (planner/time_text.h).
  std::string T(Time t) const { return planner::TimeTextOf(plan_).Time(t); }
  // The window the executive may use for t: the STN's bounds, narrowed by the dynamic-control
  // limits when they apply (hold: the wait that raised the earliest time, if any).
  stn::Bounds Window(TimepointId t, DispatchLimits::Hold* hold);

  struct TimepointInfo {
    StepId step = -1;
    Happening happening = Happening::kStart;
    TimepointRole role = TimepointRole::kScheduled;
  };

  planner::Plan plan_;
  std::unique_ptr<PolicySearch> search_;
  ExecutiveOptions options_;
  DispatchLimits limits_;
  std::vector<TimepointInfo> info_;
  // Successor lists (CSR) of the "must not come after" relation, and open predecessor counts.
  std::vector<int32_t> succ_begin_;
  std::vector<TimepointId> succ_;
  std::vector<int32_t> pending_;
  std::set<TimepointId> frontier_;  // open, every predecessor executed; ordered: determinism
  std::vector<Observation> queue_;
  int64_t last_tick_ = -1;
  Time last_now_ = -stn::kInfinity;
};

std::string_view DecisionReasonName(DecisionReason r);

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_EXECUTIVE_H_
