#ifndef SEXTANT_PLANNER_POP_TIMED_REACH_H_
#define SEXTANT_PLANNER_POP_TIMED_REACH_H_

// Deadline-aware reachability: can every goal still be reached in time from a search state?
//
// The relaxed plan (relaxed_plan.h) ignores time, so it cannot see that a target whose window
// closes at 39 is out of reach of a satellite that is busy until 35 and needs 6 to turn to it:
// the search finds out only when the closing timed literal is applied, many happenings later,
// and by then it has explored every ordering of the happenings in between. This is the timed
// relaxation POPF's temporal relaxed planning graph uses, as a dead-end test: a Dijkstra pass
// over the snaps by earliest time, deletes ignored, where
// - a fact of the state is available from the earliest time a new happening may read it (after
//   the happenings that added it on the path, PathContext::EarliestRead);
// - a fact that only timed literals add, and some timed literal deletes (a "window" fact, such
//   as a target's visibility), holds exactly in its windows: a snap that reads it must happen
//   inside one, and an action that needs it over all must fit its shortest duration into one;
// - an action's end comes its shortest duration after its start (its longest when
//   contingent, as the search assumes), a running action's after the start on the path;
// - a goal step starts inside its window ([earliest, latest]).
// Every fact any plan through the state can reach by time t is reached here by t (deletes and
// negative conditions only remove options; other facts, once reached, stay), so a goal left
// unreached proves that no plan through the state exists: pruning it loses nothing.
//
// Deadlines compiled into the domain (no timed literal; a clock of tick actions inside a day
// envelope, envelope.h) are windows too: a fact nothing adds that a tick's end deletes holds
// until that tick's latest end, and each tick's end has its latest time, both measured from
// the running envelope's start. The pass then counts every time from that start (the STN's
// distances from it, PathContext::TimesAfter; what is not ordered after it, as early as it
// likes), which the claim above holds for as well: the bounds hold in every plan, whenever
// the envelope starts.
//
// Ignoring deletes, a truck that drives off to load a package is still where it was, and
// unloads there at once: courier-compiled p04's states with a delivery out of reach looked in
// time, and the search spent 109,554 expansions on them. Where a group of facts is a token
// (token_groups.h: a truck's place), each snap that needs a fact p and a fact w of the group
// waits, when p is not in the state and each achiever of p needs a fact v of the group, until
// p's earliest achiever at v plus the drive from v to w (the least over p's places v): p's
// last achiever before the snap had the token at v, which then moved to w. Each bound holds
// in every plan, so the claim holds for the pass too; p04 then plans after 74 expansions, p05
// after about 20,000 (none in 30 s before). The bounds are conditions within the one pass
// (issue 25 section 4): where p has one place v (a package loaded where it waits), the bound
// is p's own time plus the drive, taken as the snap fires; else each (p, w) is an entry of
// the heap of its own, at the achievers' times in this pass. Session 15 ran a first pass
// without the bounds and a second with them, from the first pass's times, where a bound
// delayed anything: the same bounds or weaker, and courier p05's first plan took 8.9 s of CPU
// where the pass without bounds took 6.0.

#include <cstdint>
#include <utility>
#include <vector>

#include <memory>

#include "planner/pop/compiled_task.h"
#include "planner/pop/envelope.h"
#include "planner/pop/path_context.h"
#include "planner/pop/token_groups.h"

namespace sextant::planner::pop {

class TimedReach {
 public:
  // `token_bounds`: with the token groups' bounds (TokenBound below).
  explicit TimedReach(const CompiledTask* task, bool token_bounds = true);

  // Whether the test is worth running on this task: some action reads a window fact that a
  // timed literal opens, or two or more deadline facts (timed literals', or a compiled
  // clock's: envelope.h) are read (see the constructor). When not, Reachable is always true.
  bool enabled() const { return enabled_; }
  // Enabled by deadlines alone: no window a snap reads is opened by a timed literal. There the
  // search takes its helpful actions from this pass (Reachable's `helpful`): the relaxed
  // plan's, blind to time, send a truck to a delivery another reaches in time (courier p05:
  // no plan in 30 s with them, 66,039 expansions with these). Not where windows open: a
  // satellite's earliest achiever waits for its window, and skywatch p16 lost its plan.
  bool deadlines_only() const { return enabled_ && !opens_windows_; }

  // False when some goal, or the end of some running item, cannot be reached in time from the
  // state (`facts`, a bitset; `running`; timed literals from `next_til` on still to come) at
  // the end of `context`'s path. `unreached` (may be null) is then a goal fact that is not
  // reached (a window goal's done fact for a goal with a window), or -1 when it is the end of
  // a running item.
  // `slack` (may be null) is then the least slack of a goal not yet achieved: the latest time
  // its achievers' windows allow minus the earliest time it is reached here (kInfinity when no
  // goal has a deadline). The search prefers, among states with the same estimate, the one
  // whose most urgent goal has the most time left: a satellite that turns towards the target
  // whose window closes first, not towards the one that opens last.
  // `helpful` (may be null) is then, when it is reachable, the snaps that can happen now
  // (every condition in the state, or a running action's end) of the relaxed plan extracted
  // from this pass (sorted snap ids): each goal from the achiever that reaches it first, so
  // within its deadline, then that achiever's conditions the same way, as POPF extracts its
  // relaxed plan from the temporal planning graph.
  bool Reachable(const uint64_t* facts, const std::vector<int32_t>& running, int32_t next_til,
                 const PathContext& context, FactId* unreached = nullptr,
                 Time* slack = nullptr, std::vector<int32_t>* helpful = nullptr);
  // Dijkstra passes run so far, one per Reachable call that the test is enabled for.
  int64_t passes() const { return passes_; }

 private:
  struct Window {
    Time open;   // the fact holds from here ...
    Time close;  // ... until just before here (a reader happens at close - 1 at the latest)
  };
  int32_t RunFact(int32_t runnable) const { return num_facts_ + runnable; }
  // The earliest time >= t0 at which snap `id` can happen given its window facts, or
  // kInfinity.
  Time Feasible(int32_t id, Time t0) const;
  // The latest time snap `id` can happen given this evaluation's windows (kInfinity: no
  // window bounds it).
  Time Latest(int32_t id) const;
  void BuildWindows(const uint64_t* facts, int32_t next_til, const PathContext& context);
  // The earliest time a new happening may read fact `f` of the state (relative to frame_'s
  // happening when there is one).
  Time ReadTime(FactId f, const PathContext& context) const;

  const CompiledTask* task_;
  bool enabled_ = false;
  bool opens_windows_ = false;  // some snap reads a window fact a timed literal opens
  int32_t num_facts_ = 0;  // task facts + done facts
  int32_t num_rfacts_ = 0;  // + one "running" fact per runnable
  int32_t num_snaps_ = 0;
  std::vector<int32_t> window_index_;  // per fact: index into windows_, or -1
  std::vector<FactId> window_facts_;
  std::vector<std::vector<int32_t>> window_tils_;  // per window fact: the timed literals on it
  std::vector<std::vector<Window>> windows_;       // per window fact: this evaluation's windows
  // Per snap (flat, offset + data): conditions that are not window facts (plus the running
  // fact of an end), window facts read, window facts needed over all; and effects.
  std::vector<int32_t> pre_off_, pre_, read_off_, read_, inv_off_, inv_, eff_off_, eff_;
  // Per inv_ entry: the action's end reads the fact only as an over-all condition, so the end
  // may happen at the window's close (the interval is open; see PathContext).
  std::vector<uint8_t> inv_open_;
  std::vector<Time> length_;    // a start's shortest duration (to its end), else 0
  std::vector<Time> earliest_, latest_;  // a goal step's window; else [0, infinity]
  std::vector<int32_t> users_off_, users_;  // non-window fact -> snaps with it as a condition
  std::vector<int32_t> goals_;
  std::vector<std::vector<int32_t>> goal_achievers_;  // per goal: the snaps that add it
  // Scratch.
  // The Dijkstra pass from the state (see Reachable), with the token groups' pairs as
  // conditions of their snaps (see pair_time_). False when a goal or the end of something
  // running is not reached.
  bool Pass(const uint64_t* facts, const std::vector<int32_t>& running, int32_t next_til,
            const PathContext& context, FactId* unreached);
  // Token groups (token_groups.h): the pairs a snap needs at once of a fact p whose every
  // achiever needs a fact of one group and a fact w of that group. p's last achiever before
  // the snap needed its fact v of the group, so the token moved from v to w in between: the
  // snap comes no earlier than that achiever's earliest time plus the distance from v to w.
  void BuildTokenPairs();
  // Fills `helpful` from achiever_ (see Reachable).
  void ExtractHelpful(const uint64_t* facts, const std::vector<int32_t>& running,
                      std::vector<int32_t>* helpful);

  std::vector<Time> time_, t0_;
  std::vector<int32_t> achiever_;  // per fact: the snap that reached it first, -1: the state
  std::vector<uint8_t> in_plan_;   // per snap: in the extracted relaxed plan
  std::vector<int32_t> open_facts_;  // extraction's stack
  std::vector<int32_t> counter_;
  std::vector<uint8_t> fired_;
  std::vector<uint8_t> goal_mark_;  // per fact: a goal (all clear between calls)
  std::vector<std::pair<Time, int32_t>> heap_;  // (time, fact), a min-heap
  std::vector<int32_t> pending_;  // snaps whose conditions are all met, to fire

  // Compiled deadlines (tasks without timed literals; null unless they have the shape).
  std::unique_ptr<EnvelopeDeadlines> envelope_;
  std::vector<std::vector<ActionId>> deleters_;  // per window fact: the ticks that delete it
  // Per evaluation: the happening that started the envelope times are counted from (-1:
  // none, absolute times), the ticks' latest ends (per action), the STN's distances from it
  // (per node), and the latest_ entries overridden (snap, static value) to put back.
  int32_t frame_ = -1;
  std::vector<Time> latest_end_, rel_;
  std::vector<int32_t> rel_queue_;
  std::vector<uint8_t> rel_queued_;
  std::vector<std::pair<int32_t, Time>> latest_saved_;

  // Token groups (null when no snap needs a pair, see BuildTokenPairs).
  std::unique_ptr<TokenGroups> tokens_;
  std::vector<int32_t> token_of_;  // per task fact: the group all its achievers need, or -1
  // Per such fact, its slots (slot_off_): the facts of the group its achievers need
  // (slot_fact_).
  std::vector<int32_t> slot_off_;
  std::vector<FactId> slot_fact_;
  std::vector<int32_t> achiever_snap_, achiever_slot_;  // every achiever of those facts
  std::vector<int32_t> snap_slot_off_, snap_slots_;     // per snap: the slots it achieves
  std::vector<int32_t> pair_off_;                       // per snap: its pairs (p, w)
  std::vector<int32_t> token_snaps_;                    // the snaps with pairs
  std::vector<FactId> pair_p_, pair_w_;
  // The distinct pairs (bounds): per bound its w (bound_w_) and the snaps that need it; per
  // slot its fact p and the bounds of p.
  std::vector<FactId> bound_w_;
  // Per snap (flat): its direct pairs' p and distance from p's slot to w, and the p of its
  // other pairs.
  std::vector<int32_t> direct_off_, event_off_;
  std::vector<FactId> direct_p_, event_p_;
  std::vector<Time> direct_d_;
  std::vector<int32_t> bound_snap_off_, bound_snaps_;
  std::vector<FactId> slot_p_;
  std::vector<int32_t> slot_bound_off_, slot_bounds_;
  // Per bound, this pass: the earliest time the token can be at w after an achiever of p
  // (kInfinity: none fired yet; -kInfinity: met). A heap entry of its own (-1 - bound): the
  // pair is a condition of its snaps, so each slot counts at its achievers' times in this
  // pass (session 15's second pass took them from a first pass without the pairs: the same
  // bounds or weaker, and two passes where a bound delayed anything).
  std::vector<Time> bound_time_;
  std::vector<Time> slot_best_;  // per slot, this pass: its earliest achiever fired so far
  int64_t passes_ = 0;
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_TIMED_REACH_H_
