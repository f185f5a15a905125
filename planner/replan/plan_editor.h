#ifndef SEXTANT_PLANNER_REPLAN_PLAN_EDITOR_H_
#define SEXTANT_PLANNER_REPLAN_PLAN_EDITOR_H_

// The mission editor: one plan under execution, changed only by transactions. Every operation
// works on the plan in place (rolled back through an STN checkpoint) and either commits it as a new version (Plan::version + 1) with the
// list of what changed, or leaves the plan exactly as it was (byte for byte: CanonicalDump).
//
// Adding a goal: (1) refine the current plan, keeping all its steps, links and orderings: reuse a
// producer already in the plan, else splice in a sub-plan found by the forward search from the
// state at a quiescent cut (earliest first); (2) if that fails, replan the unexecuted rest from
// the current state for every open goal (executed and running steps stay); (3) if that fails and
// the newcomer has a higher priority than some open goals, drop the lowest-priority ones, one
// more at a time, and replan (the answer lists them); (4) else refuse, saying why. Every plan
// committed validates from the current state (planner/plan/validator.h, from-state mode).
//
// Observations fix executed timepoints in the STN; a broken causal link, an overdue timepoint or
// an observation the plan cannot absorb triggers a repair (replan the unexecuted rest for every
// open goal, dropping the lowest-priority goals that can no longer be met: reported failed).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/replan/splice.h"
#include "planner/replan/state.h"

namespace sextant::planner::replan {

struct GoalSpec {
  std::string name;     // "" : the literal text
  std::string literal;  // "(sampled vent1)" or "(not (at auv1 surface))"
  TimeWindow window;    // ticks from the mission origin
  Policy policy = Policy::kEarliestStart;
  int32_t priority = 0;
  bool safety = false;  // Goal::safety
};

enum class EditOutcome {
  kAdmitted,           // the goal is in the plan
  kAdmittedWithDrops,  // ... and lower-priority goals were dropped (EditResult::dropped)
  kRefused,            // nothing changed; EditResult::reason says why
  kApplied,            // a cancel / change / observation / time advance took effect
  kRepaired,           // an observation broke the plan and it was repaired
};
std::string EditOutcomeName(EditOutcome outcome);

enum class Method { kNone, kReuse, kSplice, kReplan };
std::string MethodName(Method method);

struct BoundsChange {
  stn::TimepointId timepoint = 0;
  stn::Bounds before, after;
};

struct PlanChanges {
  int64_t version_before = 0;
  int64_t version_after = 0;
  // A step keeps its id for its life (a bridge names steps by id): one that a replan of the
  // rest took out and planned again (the same ground action) is in neither list.
  std::vector<StepId> steps_added, steps_removed;
  // Steps in both versions that have new timepoints (planned again by a replan of the rest):
  // their schedule is that of Plan::steps[id].start / end now, not of their old timepoints
  // (which bounds_moved may list, unconstrained and unused).
  std::vector<StepId> steps_retimed;
  std::vector<LinkId> links_added, links_removed;
  std::vector<BoundsChange> bounds_moved;  // timepoints of the old plan whose bounds changed
};

struct EditResult {
  EditOutcome outcome = EditOutcome::kRefused;
  GoalId goal = -1;  // the goal added / cancelled / changed
  Method method = Method::kNone;
  std::string reason;            // refused: why, in words a person can act on; repaired: what broke
  std::vector<GoalId> dropped;   // displaced by a higher-priority newcomer
  std::vector<GoalId> failed;    // can no longer be met after an observation (with Goal::reason)
  PlanChanges changes;
  bool committed = false;        // false for a dry run and for a refusal
  std::shared_ptr<const Plan> proposed;  // dry run: the plan it would commit
  double refine_seconds = 0;     // time in refinement (reuse + splice)
  double replan_seconds = 0;     // time in replanning the rest
  // Search expansions made by all the sub-searches of this edit (splices, replans,
  // displacement tries, the refusal's diagnosis, repair tries).
  int64_t expansions = 0;
  // EditOptions::max_total_expansions ran out before every alternative was tried: a refusal's
  // reason (or a repair's failed goals) then says so and at which stage.
  bool budget_spent = false;
};

struct EditOptions {
  bool dry_run = false;
  bool return_proposed = true;  // dry run: also return the plan it would commit (a copy)
  bool refine = true;   // try refinement first
  bool replan = true;   // fall back to replanning the rest
  // Replan the rest before splicing (after reusing a producer): at creation
  // (AdmitWhatFits), where nothing has run and no bridge has seen the plan, the replan is a
  // plan of every goal from the start and keeps as much as a splice would. On a chain of
  // waypoints every cut's splice fails (its sub-plan, woven in by scheduled time, closes an
  // ordering cycle) at the cost of a replan each. The splices still run when the replan fails;
  // a refusal gives the replan's reason, as in the default order.
  bool replan_first = false;
  int32_t max_cuts = 6; // refinement: cuts tried
  SpliceOptions splice;  // per sub-search
  // The node budget of the whole edit, shared by all its sub-searches (each one gets
  // min(splice.max_expansions, what is left)), so one edit costs at most this many expansions
  // however many alternatives it tries. Once spent, the edit tries nothing more: an admission
  // is refused saying so, a repair fails the goals it could not try. Deterministic (a node
  // count, not time). <= 0: unlimited. Exception: a repair (which must commit: the observation
  // happened) re-runs, once, the search of the goal set it settled on, which may exceed the
  // total by that search (it already succeeded within the budget: same input, same plan).
  int64_t max_total_expansions = 100000;  // 5x the default per-search budget
};

enum class ObservationKind { kStarted, kEnded, kFailed };

class PlanEditor {
 public:
  // The plan as it stands (executions in its STN); now = its STN's now (0 if never advanced).
  explicit PlanEditor(Plan plan);

  const Plan& plan() const { return plan_; }
  // The plan, moved out of an editor that is done: a caller that installs the edited plan
  // takes it without copying it (a copy costs as much as the rest of a small edit).
  Plan TakePlan() && { return std::move(plan_); }
  Time now() const { return now_; }
  const std::vector<FactObservation>& observations() const { return observations_; }
  // The DC check of every plan committed folds the executed past (stn::DcOptions::
  // fold_executed); false: the whole plan (replan_dc_bench's side-by-side figures).
  void set_dc_fold_executed(bool fold) { dc_fold_executed_ = fold; }

  // INVALID_ARGUMENT / NOT_FOUND (nothing changed) for malformed input: a literal that names no
  // fact, an empty window, an unknown goal, a step that is not an action, time going back.
  absl::StatusOr<EditResult> AddGoal(const GoalSpec& spec, const EditOptions& options = {});
  absl::StatusOr<EditResult> CancelGoal(GoalId goal, const EditOptions& options = {});
  absl::StatusOr<EditResult> ChangeGoal(GoalId goal, const TimeWindow& window, Policy policy,
                                        int32_t priority, const EditOptions& options = {});

  // Time and observations: `options` bounds the repair they may trigger (options.splice: the
  // search budget per sub-search; give a node budget and only a large wall limit where the
  // outcome must not depend on machine load, e.g. a journal replay). They always commit:
  // dry_run and return_proposed are ignored (the observation happened).
  absl::StatusOr<EditResult> AdvanceTime(Time now, const EditOptions& options = {});
  // A step started / ended / failed at `at` (at <= now is applied as is; a later time advances
  // now first). An end at a time its duration does not allow (longer or shorter than planned)
  // is taken as the truth: the step's duration constraint is dropped, its end executed at
  // `at`, and the rest of the plan repaired (goals that can no longer be met: failed).
  absl::StatusOr<EditResult> ObserveStep(StepId step, ObservationKind kind, Time at,
                                         const EditOptions& options = {});
  // A fact seen true or false at `at`.
  absl::StatusOr<EditResult> ObserveFact(std::string_view literal, bool value, Time at,
                                         const EditOptions& options = {});
  absl::StatusOr<EditResult> ObserveFact(FactId fact, bool value, Time at,
                                         const EditOptions& options = {});
  // A resource level reported at `at` (Plan::levels): a level the rest of the plan still works
  // with is recorded (kApplied); one it does not (a condition or a reserve would break later)
  // triggers a repair that fails the lowest-priority goals first, safety goals last, each with
  // the level and the condition in its reason (kRepaired).
  absl::StatusOr<EditResult> ObserveLevel(FluentId fluent, double value, Time at,
                                          const EditOptions& options = {});

 private:
  // The expansions left to one edit (mission.cc).
  class Budget;
  // The admission pipeline for trial.goals[goal] (status admitted, no step yet).
  bool Admit(Plan& trial, GoalId goal, const EditOptions& options, Budget& budget,
             EditResult& result);
  // Replans the unexecuted rest of `trial` for `goals` (all else open is dropped from the try).
  // RESOURCE_EXHAUSTED (nothing searched) when the budget is already spent. The steps of the
  // old rest that the new one still has keep their ids (SpliceAt's `reusable`), as may those
  // in `taken_out`: steps this edit removed earlier.
  absl::Status ReplanRest(Plan& trial, const std::vector<GoalId>& goals,
                          const SpliceOptions& options, Budget& budget,
                          const std::vector<TakenOut>& taken_out = {}) const;
  // Replans the rest for every open goal, failing the lowest-priority ones until it works.
  absl::Status Repair(Plan& trial, const std::string& trigger, const EditOptions& options,
                      Budget& budget, EditResult& result,
                      const std::vector<TakenOut>& taken_out = {}) const;
  std::string RefusalReason(const Plan& trial, GoalId goal, const EditOptions& options,
                            const std::string& last, Budget& budget) const;
  // Why the resources refuse `goals` together: the first numeric condition (or reserve) that
  // a plan for them alone, planned blind to numbers, would break, with its time; "" if that is
  // not why (no such plan either, or it breaks none).
  std::string ResourceShortfall(const Plan& trial, const std::vector<GoalId>& goals,
                                const EditOptions& options, Budget& budget) const;
  std::string Valid(const Plan& plan) const;
  // A validator message with its leading "at <PDDL time>: " in the mission's clock.
  std::string WithMissionTime(const std::string& message) const;
  std::string TimeText(Time t) const;
  std::string DurationText(Time d) const;

  Plan plan_;
  Time now_ = 0;
  bool dc_fold_executed_ = true;
  std::vector<FactObservation> observations_;
};

// For a mission simulator's goal inserter (executive/sim GoalInserter): a new version of
// `current` that also achieves `goal` at `now`, or FAILED_PRECONDITION with the refusal reason.
absl::StatusOr<Plan> InsertGoal(const Plan& current, const GoalSpec& goal, Time now,
                                const EditOptions& options = {});

}  // namespace sextant::planner::replan

#endif  // SEXTANT_PLANNER_REPLAN_PLAN_EDITOR_H_
