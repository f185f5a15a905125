#ifndef SEXTANT_PLANNER_POP_COMPILED_TASK_H_
#define SEXTANT_PLANNER_POP_COMPILED_TASK_H_

// The task as the search sees it: every happening the search can add ("op": an action's start or
// end, a timed initial literal, a goal step's start or end) with its conditions and effects, and
// the goals. Goals with a time window become goal steps: a start that reads the fact inside the
// window and an end min_duration later, the fact holding in between; each adds a "done" fact
// (ids after the task's facts) that the goal test asks for.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/pop/numeric_ops.h"
#include "planner/task.h"

namespace sextant::planner::pop {

enum class OpKind : uint8_t { kStart, kEnd, kTimedLiteral, kGoalStart, kGoalEnd };

struct Op {
  OpKind kind = OpKind::kStart;
  int32_t index = 0;  // action, timed literal or window-goal index
  friend bool operator==(const Op&, const Op&) = default;
};

// A goal with a window (see planner/plan.h TimeWindow): the fact must hold (or not, when
// !positive) from some start in [earliest, latest] for min_duration.
struct WindowGoal {
  std::string name;
  FactId fact = -1;
  bool positive = true;
  TimeWindow window;
  Policy policy = Policy::kNone;
  int32_t priority = 0;
};

// What a happening needs and does, in the search's terms.
struct Snap {
  std::vector<FactId> pre_pos, pre_neg;    // must hold just before (checked on the state)
  std::vector<FactId> read_pos, read_neg;  // what it reads, for causal links and orderings
  std::vector<FactId> add, del;
  // Invariants that start holding with this happening (an action's over-all conditions, a goal
  // step's fact) and are released by the matching end.
  std::vector<FactId> inv_pos, inv_neg;
  // The over-all conditions this happening reads only on the action's open interval (PDDL 2.1,
  // Fox & Long 2003, and VAL): a start's that are not also at-start conditions nor touched by
  // the start's effects, so their achiever may happen at the same time as the start; an end's
  // that are not also at-end conditions nor touched by the end's effects, so their deleter may
  // happen at the same time as the end. A subset of read_pos / read_neg (the end's: of
  // read_pos and read_neg together), sorted; PathContext orders them without epsilon where
  // the semantics allows it.
  std::vector<FactId> hold_pos, hold_neg;
  // An end's over-all conditions that the end itself undoes (deletes; adds, for an over-all
  // "not"), touched no other way by it: another happening that undoes them too may share the
  // end's time. Sorted.
  std::vector<FactId> release_pos, release_neg;
  // Facts the happening both deletes and adds: the state keeps them (add after delete, so
  // they are in `add` only), but for interference the happening touches them both ways.
  std::vector<FactId> del_add;
  // Facts the written condition mentions (GroundAction::start_mentions, VAL's mutex rule)
  // that the happening neither needs nor changes: read for orderings only (PathContext keeps
  // their changers epsilon away), never linked. Sorted.
  std::vector<FactId> mention;

  // For an end: whether a timed literal undoing over-all condition `fact` (`positive`: the
  // fact must hold; else must not) may happen at the end's own time (hold or release).
  bool OpenAtEnd(FactId fact, bool positive) const {
    const auto in = [fact](const std::vector<FactId>& v) {
      return std::binary_search(v.begin(), v.end(), fact);
    };
    return positive ? in(hold_pos) || in(release_pos) : in(hold_neg) || in(release_neg);
  }
};

class CompiledTask {
 public:
  // INVALID_ARGUMENT when a fact id is out of range, a duration is negative or min > max, a
  // timed literal is out of order, or a window is empty.
  static absl::StatusOr<std::shared_ptr<const CompiledTask>> Create(
      std::shared_ptr<const Task> task, std::vector<WindowGoal> window_goals);

  const Task& task() const { return *task_; }
  const std::shared_ptr<const Task>& shared_task() const { return task_; }
  const std::vector<WindowGoal>& window_goals() const { return window_goals_; }

  int32_t num_actions() const { return static_cast<int32_t>(task_->actions.size()); }
  int32_t num_tils() const { return static_cast<int32_t>(task_->timed_literals.size()); }
  int32_t num_window_goals() const { return static_cast<int32_t>(window_goals_.size()); }
  int32_t num_task_facts() const { return static_cast<int32_t>(task_->facts.size()); }
  // Task facts plus one "done" fact per window goal.
  int32_t num_facts() const { return num_task_facts() + num_window_goals(); }
  FactId done_fact(int32_t goal) const { return num_task_facts() + goal; }

  int32_t num_ops() const { return static_cast<int32_t>(snaps_.size()); }
  int32_t OpId(Op op) const;
  Op OpAt(int32_t id) const;
  const Snap& snap(Op op) const { return snaps_[OpId(op)]; }
  const Snap& snap(int32_t op_id) const { return snaps_[op_id]; }

  // Runnable items (actions, then goal steps) share one index space for "running" sets.
  int32_t num_runnables() const { return num_actions() + num_window_goals(); }

  // Actions whose start may be applicable when `fact` holds (indexed by their first positive
  // start condition), and those with no positive start condition.
  const std::vector<ActionId>& StartsTriggeredBy(FactId fact) const { return triggers_[fact]; }
  const std::vector<ActionId>& UntriggeredStarts() const { return untriggered_; }
  // Whether the start of action `a` is applicable to `facts` (a bitset) as far as its own
  // conditions go: its start conditions hold and its over-all conditions hold once its start
  // effects are applied. Exactly that test, on a flat record per action.
  bool StartConditionsHold(ActionId a, const uint64_t* facts) const {
    return RecordHolds(&start_records_[start_record_[a]], facts);
  }
  // Calls visit(a) for every action triggered by `fact` (StartsTriggeredBy; -1: the
  // untriggered ones) whose StartConditionsHold, in that list's order. The records of one
  // list are contiguous: the search tests thousands of candidate starts per expansion on a
  // large task, and reading each one's Snap vectors cost a cache miss per vector.
  template <typename Visit>
  void ForEachStartThatHolds(FactId fact, const uint64_t* facts, Visit visit) const {
    const size_t list = fact < 0 ? triggers_.size() : static_cast<size_t>(fact);
    const int32_t* p = start_records_.data() + start_list_off_[list];
    const int32_t* end = start_records_.data() + start_list_off_[list + 1];
    while (p != end) {
      if (RecordHolds(p, facts)) visit(static_cast<ActionId>(p[0]));
      p += 2 + std::max(p[1], 0);
    }
  }

  // A readable name for an op ("start (go auv a b)").
  std::string OpName(Op op) const;

  // The numeric conditions and effects of the actions' snaps (numeric_ops.h); empty() on a
  // task without numbers. Fluent f is "fact" num_facts() + f in PathContext's orderings.
  const NumericOps& numeric() const { return numeric_; }
  int32_t num_fluents() const { return numeric_.num_fluents(); }

 private:
  CompiledTask() = default;
  std::shared_ptr<const Task> task_;
  std::vector<WindowGoal> window_goals_;
  std::vector<Snap> snaps_;
  NumericOps numeric_;
  std::vector<std::vector<ActionId>> triggers_;
  std::vector<ActionId> untriggered_;
  // A start's record: action, n, then n tests (f: must hold, ~f: must not hold before the
  // start); n = -1 when an over-all condition contradicts the start's own effects.
  static bool RecordHolds(const int32_t* record, const uint64_t* facts) {
    if (record[1] < 0) return false;
    for (const int32_t *t = record + 2, *end = t + record[1]; t != end; ++t) {
      const FactId f = *t >= 0 ? *t : ~*t;
      if (static_cast<bool>(facts[f >> 6] >> (f & 63) & 1) != (*t >= 0)) return false;
    }
    return true;
  }
  // Records grouped by trigger list (triggers_ order, then the untriggered), and where each
  // action's record is.
  std::vector<int32_t> start_records_, start_list_off_, start_record_;
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_COMPILED_TASK_H_
