#ifndef SEXTANT_STN_NETWORK_H_
#define SEXTANT_STN_NETWORK_H_

// The incremental Simple Temporal Network under Sextant's planner and executive.
//
// A network holds timepoints (0 is the origin, fixed at time 0) and constraints
// `min <= t(to) - t(from) <= max`. Every timepoint's bounds [lb, ub] relative to the origin are
// kept up to date incrementally: adding a constraint propagates only through the timepoints
// whose bounds change. The network is always consistent: a constraint that would create a
// negative cycle is refused, the network is left exactly as it was, and the refusal explains
// which constraints form the cycle.
//
// This contract is shared by stn/, planner/ and executive/; change it only with all of them.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "stn/time.h"

namespace sextant::stn {

struct NetworkState;  // stn/network_state.h

using TimepointId = int32_t;
using ConstraintId = int32_t;

inline constexpr TimepointId kOrigin = 0;

struct Bounds {
  Time lb = -kInfinity;
  Time ub = kInfinity;
  friend bool operator==(const Bounds&, const Bounds&) = default;
};

struct Constraint {
  TimepointId from = kOrigin;
  TimepointId to = kOrigin;
  Time min = -kInfinity;  // t(to) - t(from) >= min
  Time max = kInfinity;   // t(to) - t(from) <= max
  std::string label;      // caller's words for it ("duration of (go auv s v1)"), for explanations
};

// One bound of one constraint, as it appears on a negative cycle or as the reason a bound is
// tight. kMax is the edge from -> to with weight max; kMin the edge to -> from with weight -min.
enum class Side { kMin, kMax };
struct ConstraintSide {
  ConstraintId id = -1;
  Side side = Side::kMax;
  friend bool operator==(const ConstraintSide&, const ConstraintSide&) = default;
};

// Why a change was refused: the constraints (with the bound of each that matters) on a negative
// cycle, in cycle order. The refused constraint itself appears with id kCandidate; executed
// times and "now" appear with ids kExecution and kNow.
inline constexpr ConstraintId kCandidate = -2;
inline constexpr ConstraintId kExecution = -3;
inline constexpr ConstraintId kNow = -4;
// The directed edge (t(to) - t(from) <= weight) that one side of a cycle stands for.
struct CycleEdge {
  TimepointId from = kOrigin;
  TimepointId to = kOrigin;
  Time weight = 0;
  friend bool operator==(const CycleEdge&, const CycleEdge&) = default;
};
struct Conflict {
  std::vector<ConstraintSide> cycle;
  std::string message;  // readable, names the labels of the constraints involved
  // Added: parallel to `cycle`, the edge of each side, so that callers (and tests) can see which
  // timepoint an execution or "now" side is about, and check the cycle closes with weight < 0.
  std::vector<CycleEdge> edges;
};

// A lower bound lb(t) is tight along a constraint side when lb(t) == lb(other) + weight: the
// earliest time of t depends on `other` through that constraint.
struct Support {
  ConstraintSide via;
  TimepointId other = kOrigin;
};

class Network {
 public:
  Network();  // with the origin only
  ~Network();
  Network(const Network&);
  Network& operator=(const Network&);
  Network(Network&&) noexcept;
  Network& operator=(Network&&) noexcept;

  // --- building -----------------------------------------------------------------------------
  // A new timepoint, unconstrained: bounds (-inf, +inf). The name is for explanations.
  // (Once AdvanceNow has been called, a new timepoint is not yet executed, so it starts at
  // [now, +inf).) Undo retracts timepoint and constraint ids issued after the checkpoint; they
  // may be issued again.
  TimepointId AddTimepoint(std::string_view name = "");
  // Added: the same, with the time it is expected at (a hint, not a constraint). It seeds the
  // feasible potential kept inside, so that constraints that agree with the expectation (a
  // planned schedule being entered) need no repair: entering an n-step plan whose timepoints
  // start without hints repairs potentials along the chain for each link (quadratic).
  TimepointId AddTimepoint(std::string_view name, Time expected);
  int32_t num_timepoints() const;
  const std::string& name(TimepointId t) const;

  // Adds `min <= t(to) - t(from) <= max`. Either bound may be infinite; min > max is
  // INVALID_ARGUMENT; an unknown timepoint is INVALID_ARGUMENT. If it would make the network
  // inconsistent, returns FAILED_PRECONDITION whose message explains the cycle, fills
  // *conflict (when given), and leaves the network exactly as it was.
  absl::StatusOr<ConstraintId> AddConstraint(TimepointId from, TimepointId to, Time min, Time max,
                                             std::string_view label = "",
                                             Conflict* conflict = nullptr);

  // Removes a constraint added earlier (not undone). Bounds loosen where they depended on it;
  // the cost follows the timepoints whose bounds it supported, not the network's size.
  absl::Status RemoveConstraint(ConstraintId id);
  // Added: removes several constraints at once, loosening the bounds they supported in one pass
  // (removing a plan's unexecuted rest one constraint at a time would re-settle the rest of a
  // chain for each). The ids must be distinct and active: else NOT_FOUND / INVALID_ARGUMENT
  // and nothing is removed.
  absl::Status RemoveConstraints(const std::vector<ConstraintId>& ids);

  bool IsActive(ConstraintId id) const;  // added, and not removed or undone
  const Constraint& constraint(ConstraintId id) const;
  // Constraint ids ever issued; inactive ones are skipped by callers via IsActive.
  int32_t num_constraint_ids() const;

  // --- backtracking ---------------------------------------------------------------------------
  // A checkpoint is a mark on the trail; Undo(c) restores the network exactly (timepoints,
  // constraints, bounds, executions, now) to what it was when c was taken. Cost proportional to
  // what is undone. Checkpoints nest; undoing to c invalidates checkpoints taken after c.
  using Checkpoint = int64_t;
  Checkpoint MakeCheckpoint();
  absl::Status Undo(Checkpoint checkpoint);
  // Added: forgets a checkpoint, keeping every change made since (a transaction that commits,
  // or one that was undone and is not retried). Other checkpoints stay valid. The trail is kept
  // only back to the oldest live checkpoint, so a caller that releases what it no longer needs
  // does not accumulate it (every Undo(c) keeps c valid: release it too when done).
  // INVALID_ARGUMENT for an unknown checkpoint.
  absl::Status Release(Checkpoint checkpoint);
  int32_t num_checkpoints() const;  // live checkpoints (for tests and leak checks)

  // --- queries --------------------------------------------------------------------------------
  Bounds bounds(TimepointId t) const;  // relative to the origin, always up to date
  Time lb(TimepointId t) const { return bounds(t).lb; }
  Time ub(TimepointId t) const { return bounds(t).ub; }

  // The tightest (shortest-path) distance: the largest value t(b) - t(a) may take. Computed on
  // demand (no all-pairs matrix); kInfinity when unbounded.
  Time Distance(TimepointId a, TimepointId b) const;
  // min(Distance(a, b), cap), cheaper when the cap is small: for "is t(b) - t(a) at most x"
  // ask DistanceCapped(a, b, x + 1) <= x.
  Time DistanceCapped(TimepointId a, TimepointId b, Time cap) const;
  // Whether t(b) - t(a) >= separation is consistent with the network (a may precede b by at
  // least `separation`; 0 allows simultaneity).
  bool MayPrecede(TimepointId a, TimepointId b, Time separation = 0) const;

  // The constraint sides along which lb(t) is tight (empty for the origin, for a timepoint
  // whose lb is -inf, and for a timepoint whose lb comes only from its execution or from now).
  std::vector<Support> LowerBoundSupport(TimepointId t) const;
  // The same into *supports (cleared first): no allocation once it has grown, for walks.
  void LowerBoundSupport(TimepointId t, std::vector<Support>* supports) const;
  // For callers' caches of what rests on lower bounds (not state, not in ExportState):
  // changes whenever some lb value may have changed or a constraint was added, removed,
  // (de)activated or undone. An execution that leaves every lb as it was (a timepoint executed
  // at its lb with nothing resting on "now") leaves it as it is, and only appends to
  // ExecutionLog: the timepoints executed, in order (an undone execution leaves it; a network
  // rebuilt by FromState lists them in id order).
  uint64_t LowerBoundEpoch() const;
  const std::vector<TimepointId>& ExecutionLog() const;
  // Whether lb(t) was raised by AdvanceNow (lb == now because of now, not a constraint).
  bool LowerBoundFromNow(TimepointId t) const;
  // Added: whether lb(t) moves with now: it rests, through the constraints, on a timepoint
  // waiting for now (a step held past its earliest time, and what comes after it), so the next
  // AdvanceNow raises it by as much as now moves, at no cost (such bounds are kept relative to
  // now). False when something fixed (the origin, a window, an execution) sets it; on a tie
  // either may be named.
  bool LowerBoundFollowsNow(TimepointId t) const;

  // --- execution ------------------------------------------------------------------------------
  // Fixes t at the observed time. If that contradicts the network, returns FAILED_PRECONDITION
  // with the conflict (the constraints it violates) and changes nothing: the caller repairs
  // (removes constraints) and executes again.
  absl::Status Execute(TimepointId t, Time at, Conflict* conflict = nullptr);
  bool IsExecuted(TimepointId t) const;

  // Moves "now" forward: every timepoint not yet executed gets lb >= now. Timepoints that can no
  // longer be on time (ub < now) are not moved; they are returned as overdue, with the
  // constraints that bound their ub, and the network is left consistent. now never decreases:
  // an earlier time is INVALID_ARGUMENT.
  struct Overdue {
    TimepointId timepoint = kOrigin;
    Time ub = 0;
    std::vector<ConstraintSide> bounded_by;
  };
  absl::StatusOr<std::vector<Overdue>> AdvanceNow(Time now);
  Time now() const;  // -kInfinity until AdvanceNow is first called
  // AdvanceNow looks only at the timepoints it may change (lb below now, or overdue, and bounds
  // a waiting timepoint overtakes): a round costs what is due, not the network's size, also
  // while a step waits (the bounds that follow now move with it untouched). With full_scan it
  // looks at every timepoint, as it once did: the same results and state (for the property
  // test and side-by-side benchmarks).
  // Not state: copies keep it, FromState starts without it.
  void SetAdvanceNowFullScan(bool full_scan);

  // How explanations (conflict messages, refusals) write times and durations: the owner's
  // words for them (a mission's clock, planner/time_text.h); unset: plain ticks. Kept by copies;
  // not part of the state (ExportState / FromState): set it again on a network rebuilt so.
  void SetTimeFormat(std::shared_ptr<const TimeFormat> format);
  const TimeFormat& time_format() const;

  // Bytes held by this network (for the memory benchmarks).
  size_t MemoryBytes() const;

  // The whole state as plain data (stn/network_state.h), and a network rebuilt from it that
  // behaves exactly as this one (the same bounds, supports, explanations and tie-breaks).
  // ExportState between operations (no live checkpoint): FAILED_PRECONDITION otherwise.
  // FromState checks the state's shape (sizes, edge and timepoint references) and refuses an
  // inconsistent one with INVALID_ARGUMENT naming what is wrong.
  absl::StatusOr<NetworkState> ExportState() const;
  static absl::StatusOr<Network> FromState(const NetworkState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sextant::stn

#endif  // SEXTANT_STN_NETWORK_H_
