#ifndef SEXTANT_STN_NETWORK_IMPL_H_
#define SEXTANT_STN_NETWORK_IMPL_H_

// Internal state of stn::Network. Not part of the contract: only stn/*.cc include it.
//
// The network is the distance graph of the constraints: a constraint [min, max] from a to b is
// the edge a -> b of weight max and the edge b -> a of weight -min. On top of the edges the
// caller adds:
//   - an execution of t at time x is the constraint origin -> t [x, x] (id kExecution);
//   - "now" is an implicit edge t -> origin of weight -now for every timepoint that is subject
//     to now (not the origin, not executed, not exempted as overdue by the last AdvanceNow).
//     It is implicit so that AdvanceNow does not touch the edge lists of every timepoint.
//
// Three things are kept per timepoint:
//   - a feasible potential pot (a solution: pot(v) - pot(u) <= w for every edge u -> v). It
//     certifies consistency and makes every reduced cost w + pot(u) - pot(v) non-negative, so
//     that every propagation below is a Dijkstra (Johnson reweighting) instead of a
//     Bellman-Ford, and costs what it touches.
//   - ub = shortest distance origin -> t, with the edge that set it (ub_parent: the
//     shortest-path tree, used to find what a removed edge supported);
//   - lb = -(shortest distance t -> origin), with lb_parent (the reverse tree). A lower bound
//     whose tree path ends at a now edge is kept relative to now (lb_rel_: lb_ holds lb - now),
//     since it moves with now: AdvanceNow then changes no bound that only follows now (a
//     waiting step and everything after it), and looks only at bounds that stop following
//     something fixed and start following now (Impl::cross_, below).
// All of them are 128-bit internally: sums of many int64 weights can never overflow; the
// public Time values are clamped to +-kInfinity only on the way out.

#include <cstdint>
#include <string>
#include <memory>
#include <vector>

#include "absl/status/status.h"
#include "stn/network.h"
#include "stn/time.h"

namespace sextant::stn::internal {

__extension__ typedef __int128 Wide;  // __extension__: -Wpedantic knows no __int128
inline constexpr Wide kWideInf = Wide{1} << 100;

inline Wide ToWide(Time t) {
  if (t >= kInfinity) return kWideInf;
  if (t <= -kInfinity) return -kWideInf;
  return t;
}
inline Time ToTime(Wide w) {
  if (w >= kInfinity) return kInfinity;
  if (w <= -kInfinity) return -kInfinity;
  return static_cast<Time>(w);
}

// An edge reference: >= 0 indexes edges_; kNoEdge is none; <= -2 is the implicit "now" edge of
// timepoint -2 - ref.
using EdgeRef = int32_t;
inline constexpr EdgeRef kNoEdge = -1;
inline constexpr EdgeRef NowRef(TimepointId t) { return -2 - t; }
inline constexpr bool IsNowRef(EdgeRef r) { return r <= -2; }
inline constexpr TimepointId NowRefNode(EdgeRef r) { return -2 - r; }

struct Edge {
  TimepointId from = kOrigin;
  TimepointId to = kOrigin;
  Time weight = 0;              // finite
  ConstraintId cid = -1;        // owning constraint, or kExecution
  Side side = Side::kMax;
  int32_t out_pos = -1;         // index in out_[from], -1 when detached
  int32_t in_pos = -1;          // index in in_[to]
};

struct ConstraintRecord {
  Constraint c;
  EdgeRef edge_max = kNoEdge;
  EdgeRef edge_min = kNoEdge;
  bool active = false;
};

// One undoable change. Every write to the state below goes through a recording setter, so the
// trail is the exact list of what to restore, and rolling back a refused operation is the same
// code as Undo.
enum class TrailKind : uint8_t {
  kUb,             // a = timepoint, b = old parent, v = old ub
  kLb,             // a = timepoint, b = old parent, v = old lb (absolute)
  kLbRelative,     // the same, the old lb relative to now (lb_rel_ was 1)
  kPot,            // a = timepoint, v = old potential
  kNewTimepoint,   // undo: pop the last timepoint
  kNewConstraint,  // undo: pop the last constraint record
  kNewEdge,        // undo: pop the last edge
  kAttach,         // a = edge; undo: pop it from the back of its two lists
  kDetach,         // a = edge, b = out_pos, v = in_pos; undo: put it back at those positions
  kActive,         // a = constraint, b = old flag
  kExecuted,       // a = timepoint, b = old flag
  kExempt,         // a = timepoint, b = old flag
  kNow,            // v = old now
};
struct TrailEntry {
  TrailKind kind;
  int32_t a = 0;
  int32_t b = 0;
  Wide v = 0;
};

// A timepoint whose lower bound AdvanceNow raises, with the value and the tree edge.
struct LbSource {
  TimepointId t;
  Wide value;
  EdgeRef parent;
};

struct HeapItem {
  Wide key;
  TimepointId node;
  bool operator>(const HeapItem& o) const {
    return key > o.key || (key == o.key && node > o.node);
  }
};

}  // namespace sextant::stn::internal

namespace sextant::stn {

struct Network::Impl {
  using Wide = internal::Wide;
  using EdgeRef = internal::EdgeRef;
  using Edge = internal::Edge;
  using ConstraintRecord = internal::ConstraintRecord;
  using TrailEntry = internal::TrailEntry;
  using TrailKind = internal::TrailKind;
  using HeapItem = internal::HeapItem;

  Impl();

  // --- state ----------------------------------------------------------------------------------
  std::vector<std::string> names_;
  std::vector<Wide> lb_, ub_, pot_;  // lb_: read through Lb() (relative ones add now)
  std::vector<EdgeRef> lb_parent_, ub_parent_;
  // 1: lb_[t] is lb(t) - now, because lb_parent_ ends at a now edge: t's own (NowRef(t)) or
  // that of the timepoint its parent edge leads to (so the flag follows the tree). Such a bound
  // follows now with no work. The origin and timepoints without a finite lb are never relative.
  std::vector<uint8_t> lb_rel_;
  int32_t num_relative_ = 0;  // timepoints with lb_rel_ set
  Wide Lb(TimepointId t) const { return lb_rel_[t] ? Wide{now_} + lb_[t] : lb_[t]; }
  // The flag a lower bound set along `parent` (a lower-bound tree edge of t) takes.
  uint8_t RelativeVia(TimepointId t, EdgeRef parent) const {
    if (parent == internal::NowRef(t)) return 1;
    return parent >= 0 ? lb_rel_[edges_[parent].to] : 0;
  }
  std::vector<uint8_t> executed_, exempt_;
  std::vector<std::vector<EdgeRef>> out_, in_;
  std::vector<Edge> edges_;
  std::vector<ConstraintRecord> constraints_;
  Time now_ = -kInfinity;  // -kInfinity: AdvanceNow never called, no "now" edges
  // How explanations write times (Network::SetTimeFormat); null: plain ticks. Not state: a
  // network rebuilt from its state (FromState) has none until its owner sets it again.
  std::shared_ptr<const TimeFormat> format_;
  const TimeFormat& Format() const {
    static const TimeFormat kTicks;
    return format_ != nullptr ? *format_ : kTicks;
  }

  // AdvanceNow's due list, so that a round costs what is due rather than the network's size:
  // open_ is a lazy min-heap of (key, t) with, while open_valid_, for every timepoint t that is
  // not the origin and not executed, open_key_[t] <= lb(t) and an entry (open_key_[t], t) in
  // open_ (the setters push one whenever lb drops below open_key_; entries whose key is not
  // open_key_ of their timepoint are leftovers, skipped when popped). A timepoint that AdvanceNow
  // must look at has lb < now: an overdue one (ub < now, and lb <= ub), one whose lb or potential
  // now raises (pot - pot(origin) >= lb holds for any feasible potential). So AdvanceNow pops
  // only the entries below now. Exempt timepoints are the other case (they may stop being
  // overdue): exempt_list_ holds every one of them (and maybe others: checked when used).
  // Not state (not in ExportState); open_valid_ is false until AdvanceNow first builds it.
  std::vector<HeapItem> open_;
  std::vector<Wide> open_key_;  // per timepoint; kWideInf: no entry counts
  std::vector<TimepointId> exempt_list_;
  bool open_valid_ = false;
  bool full_scan_ = false;  // Network::SetAdvanceNowFullScan: the reference path, no heap
  // Since lb only rises as now moves, a key filed under lb stays <= lb; only an undo that moves
  // now back can break that, and it then drops the heap (Rewind).
  void Open(TimepointId t) {
    if (open_valid_ && t != kOrigin && !executed_[t] && Lb(t) < open_key_[t]) {
      open_key_[t] = Lb(t);
      OpenPush(open_key_[t], t);
    }
  }
  void OpenPush(Wide key, TimepointId t);
  HeapItem OpenPop();
  void BuildOpen();   // and the crossings
  void BuildCross();
  // The crossings: an absolute lb(t) (not relative) becomes relative once now passes
  // lb(t) + w - (lb(q) - now) for an edge t -> q (weight w) whose head q is relative: from then
  // on lb(q) - w > lb(t). That threshold does not move with now. cross_ is a lazy min-heap with,
  // while open_valid_, an entry (key <= threshold, t) for every such pair: cross_key_[t] (the
  // lowest key filed, kWideInf: none) is pushed whenever a pair appears or its threshold drops
  // (a bound set or restored, an edge attached or restored, an execution undone); entries
  // whose key is not cross_key_ of their timepoint are leftovers. A crossing always starts
  // from one: a bound that starts following now does so along a path whose last absolute
  // timepoint's edge into a relative one crosses, or whose end is a constrained timepoint whose
  // own absolute lb is below now (open_). Not state, like open_.
  std::vector<HeapItem> cross_;
  std::vector<Wide> cross_key_;
  // Files the pairs t is part of: as the tail (t absolute) and as the head (t relative).
  void FileCrossings(TimepointId t);
  void FileCrossingEdge(EdgeRef e);
  void CrossPush(Wide key, TimepointId t);
  // For an absolute, unexecuted t (not the origin): the edge t -> q into a relative q with the
  // largest lb(q) - w (the first in adjacency order on ties) and that value relative to now, or
  // kNoEdge.
  EdgeRef BestRelativeEdge(TimepointId t, Wide* relative) const;
  // Pops the entries below `now`: appends to *crossing the timepoints that cross at `now` (the
  // caller raises them), files the others again under their threshold.
  void PopCrossings(Time now, std::vector<TimepointId>* crossing);
  // Pops every entry below `now`; appends to *due the timepoints popped that are unexecuted
  // with lb < now (the caller files them again), files the others again under their lb.
  void PopDue(Time now, std::vector<TimepointId>* due);

  // Change feed for callers' caches (Network::LowerBoundEpoch, ExecutionLog); not state.
  uint64_t lb_epoch_ = 0;
  std::vector<TimepointId> execution_log_;

  std::vector<TrailEntry> trail_;
  struct CheckpointMark {
    Checkpoint id;
    size_t trail_pos;
  };
  std::vector<CheckpointMark> checkpoints_;  // sorted by id (and so by trail_pos)
  Checkpoint next_checkpoint_ = 1;

  // --- scratch (no allocation per operation once warm) ------------------------------------------
  std::vector<Wide> tmp_;
  std::vector<EdgeRef> pred_;
  std::vector<uint32_t> stamp_;
  uint32_t epoch_ = 0;
  std::vector<HeapItem> heap_;
  std::vector<TimepointId> list_;
  std::vector<EdgeRef> one_edge_;
  std::vector<TimepointId> due_;  // AdvanceNow's candidates
  std::vector<TimepointId> crossing_;  // AdvanceNow's crossings
  std::vector<internal::LbSource> sources_;  // RaiseLowerBoundsToNow's

  // --- small helpers ---------------------------------------------------------------------------
  int32_t n() const { return static_cast<int32_t>(names_.size()); }
  bool ValidTimepoint(TimepointId t) const { return t >= 0 && t < n(); }
  bool NowSet() const { return now_ > -kInfinity; }
  // Whether the implicit edge t -> origin of weight -now exists.
  bool Constrained(TimepointId t) const {
    return NowSet() && t != kOrigin && !executed_[t] && !exempt_[t];
  }
  TimepointId From(EdgeRef r) const {
    return internal::IsNowRef(r) ? internal::NowRefNode(r) : edges_[r].from;
  }
  TimepointId To(EdgeRef r) const { return internal::IsNowRef(r) ? kOrigin : edges_[r].to; }
  Wide Weight(EdgeRef r) const {
    return internal::IsNowRef(r) ? -Wide{now_} : Wide{edges_[r].weight};
  }
  ConstraintSide SideOf(EdgeRef r) const {
    if (internal::IsNowRef(r)) return {kNow, Side::kMin};
    return {edges_[r].cid, edges_[r].side};
  }
  const std::string& DisplayName(TimepointId t, std::string* buf) const;

  void NewEpoch();
  bool Marked(TimepointId t) const { return stamp_[t] == epoch_; }
  void Mark(TimepointId t) { stamp_[t] = epoch_; }
  void HeapPush(Wide key, TimepointId t);
  HeapItem HeapPop();

  // --- trail (trail.cc) -------------------------------------------------------------------------
  void SetUb(TimepointId t, Wide v, EdgeRef parent);
  // v is the lower bound itself (at the current now); it is stored relative to now when the
  // parent leads to a now edge (RelativeVia).
  void SetLb(TimepointId t, Wide v, EdgeRef parent);
  void SetPot(TimepointId t, Wide v);
  void SetActive(ConstraintId c, bool active);
  void SetExecuted(TimepointId t, bool executed);
  void SetExempt(TimepointId t, bool exempt);
  void SetNow(Time now);
  void Attach(EdgeRef e);
  void Detach(EdgeRef e);
  void Rewind(size_t trail_pos);
  // Called at the end of every public mutation: without a checkpoint nothing can be undone, so
  // the trail is dropped and a long-running executive does not accumulate it.
  void EndOperation();

  // --- building (network.cc) --------------------------------------------------------------------
  TimepointId AddTimepoint(std::string_view name);
  EdgeRef NewEdge(TimepointId from, TimepointId to, Time weight, ConstraintId cid, Side side);

  // --- propagation (propagation.cc) -------------------------------------------------------------
  // Attaches a new edge and restores every invariant. On a negative cycle returns false with the
  // cycle's edges in *cycle (starting with e); the caller rewinds the trail.
  bool InsertEdge(EdgeRef e, std::vector<EdgeRef>* cycle);
  bool RepairPotential(EdgeRef e, std::vector<EdgeRef>* cycle);
  // Drain heap_ (keys: ub - pot, resp. pot - lb), relaxing forward (resp. backward); with
  // restrict_to_marked only into timepoints marked in the current epoch.
  void RunUbDijkstra(bool restrict_to_marked);
  void RunLbDijkstra(bool restrict_to_marked);
  // AdvanceNow: raises potentials so that every implicit now edge holds (multi-source reverse
  // Dijkstra). Fails only on an internal inconsistency, which the callers rule out beforehand.
  // Looks at `candidates` (ascending ids, every constrained timepoint with lb < now among them)
  // or, when null, at every timepoint.
  absl::Status RaisePotentialsForNow(const std::vector<TimepointId>* candidates);
  // Then the lower bounds that now raises, and propagation: lb = now for the timepoints
  // RaisePotentialsForNow found below it (absolute ones: a relative lb of a constrained
  // timepoint is never below now), and those that cross (`crossing`, ascending ids). Relative
  // bounds followed now already.
  void RaiseLowerBoundsToNow(const std::vector<TimepointId>& crossing);

  // --- removal (removal.cc) ---------------------------------------------------------------------
  // Loosens the bounds an edge that is already gone (detached, or an implicit now edge whose
  // timepoint is no longer constrained) supported: resets the subtree it supported in each
  // shortest-path tree and recomputes it from the remaining edges.
  void LoosenAfterRemoval(EdgeRef e);
  // The same for several removed edges at once: one reset and one Dijkstra over the union of
  // the subtrees they supported.
  void LoosenUb(const std::vector<EdgeRef>& removed);
  void LoosenLb(const std::vector<EdgeRef>& removed);
  void LoosenLb(EdgeRef e) {
    one_edge_.assign(1, e);
    LoosenLb(one_edge_);
  }

  // --- explanation (explanation.cc) -------------------------------------------------------------
  std::string DescribeSide(EdgeRef r, ConstraintId candidate) const;
  void FillConflict(const std::vector<EdgeRef>& cycle, ConstraintId candidate,
                    const std::string& what, Conflict* conflict) const;
  std::string ConstraintText(TimepointId from, TimepointId to, Time min, Time max) const;

  size_t MemoryBytes() const;
};

}  // namespace sextant::stn

#endif  // SEXTANT_STN_NETWORK_IMPL_H_
