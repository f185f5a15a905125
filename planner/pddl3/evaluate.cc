// Judging a plan against PDDL3 constraints on its own trajectory, independently of the
// compilation (planner/pddl3/README.md, "Reading of each constraint").

#include <algorithm>
#include <map>
#include <vector>

#include "planner/pddl/variants.h"
#include "planner/pddl3/pddl3.h"

namespace sextant::planner::pddl3 {
namespace {

using pddl::Pddl3Constraint;
using pddl::Pddl3Kind;
using pddl::Pddl3Literal;

// The states of a plan: the initial one at time 0, then the state after all happenings of each
// distinct time (a plan's happenings at one time form one step; deletes before adds). Every
// timed literal is a happening, also those after the plan's last action (as for the
// validator's goals, planner/plan/validator.h).
struct Trajectory {
  std::vector<Time> times;
  std::vector<std::vector<char>> states;
};

Trajectory Build(const Task& task, const IpcPlan& plan) {
  std::vector<pddl::PlannedAction> named;
  for (const TimedAction& a : plan.actions) named.push_back({a.start, a.duration, a.action});
  const std::vector<ActionId> chosen = pddl::ChooseVariants(task, named);
  struct Step {
    std::vector<FactId> add, del;
  };
  std::map<Time, Step> steps;
  for (size_t i = 0; i < plan.actions.size(); ++i) {
    const GroundAction& g = task.actions[chosen[i]];
    const TimedAction& a = plan.actions[i];
    Step& s = steps[a.start];
    s.add.insert(s.add.end(), g.start_add.begin(), g.start_add.end());
    s.del.insert(s.del.end(), g.start_del.begin(), g.start_del.end());
    Step& e = steps[a.end()];
    e.add.insert(e.add.end(), g.end_add.begin(), g.end_add.end());
    e.del.insert(e.del.end(), g.end_del.begin(), g.end_del.end());
  }
  for (const TimedLiteral& t : task.timed_literals) {
    Step& s = steps[t.time];
    (t.positive ? s.add : s.del).push_back(t.fact);
  }
  Trajectory out;
  std::vector<char> state(task.facts.size(), 0);
  for (FactId f : task.init) state[f] = 1;
  out.times.push_back(0);
  out.states.push_back(state);
  for (const auto& [time, s] : steps) {
    for (FactId f : s.del) state[f] = 0;
    for (FactId f : s.add) state[f] = 1;
    out.times.push_back(time);
    out.states.push_back(state);
  }
  return out;
}

bool Holds(const std::vector<Pddl3Literal>& conj, const std::vector<char>& state) {
  for (const Pddl3Literal& l : conj) {
    const bool v = l.fact < 0 ? l.value : (state[l.fact] != 0) == l.positive;
    if (!v) return false;
  }
  return true;
}

bool Satisfied(const Pddl3Constraint& c, const Trajectory& t) {
  const size_t n = t.states.size();
  auto a = [&](size_t i) { return Holds(c.a, t.states[i]); };
  auto b = [&](size_t i) { return Holds(c.b, t.states[i]); };
  switch (c.kind) {
    case Pddl3Kind::kGoal:
      return a(n - 1);
    case Pddl3Kind::kAlways:
      for (size_t i = 0; i < n; ++i) {
        if (!a(i)) return false;
      }
      return true;
    case Pddl3Kind::kSometime:
      for (size_t i = 0; i < n; ++i) {
        if (a(i)) return true;
      }
      return false;
    case Pddl3Kind::kWithin:
      for (size_t i = 0; i < n && t.times[i] <= c.t1; ++i) {
        if (a(i)) return true;
      }
      return false;
    case Pddl3Kind::kAtMostOnce: {
      int rises = 0;
      for (size_t i = 0; i < n; ++i) rises += a(i) && (i == 0 || !a(i - 1)) ? 1 : 0;
      return rises <= 1;
    }
    case Pddl3Kind::kSometimeBefore: {
      bool seen = false;
      for (size_t i = 0; i < n; ++i) {
        if (a(i) && !seen) return false;
        seen = seen || b(i);
      }
      return true;
    }
    case Pddl3Kind::kSometimeAfter: {
      bool pending = false;
      for (size_t i = 0; i < n; ++i) {
        if (b(i)) {
          pending = false;
        } else if (a(i)) {
          pending = true;
        }
      }
      return !pending;
    }
    case Pddl3Kind::kHoldDuring:
    case Pddl3Kind::kHoldAfter: {
      // Every state in force at some instant of [t1, t2) (t2 infinite for hold-after), and every
      // state whose time is in [t1, t2) (Gerevini & Long's reading; it adds the initial state
      // when happenings at time 0 replace it at once): the stricter of the two readings.
      const Time t1 = c.t1;
      const Time t2 = c.kind == Pddl3Kind::kHoldAfter ? stn::kInfinity : c.t2;
      if (t2 <= t1) return true;
      for (size_t i = 0; i < n; ++i) {
        const Time from = t.times[i];
        const Time to = i + 1 < n ? t.times[i + 1] : stn::kInfinity;
        const bool in_force = from < t2 && to > t1;
        const bool stamped = from >= t1 && from < t2;
        if ((in_force || stamped) && !a(i)) return false;
      }
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<int> ViolatedConstraints(const Task& task, const pddl::Pddl3Spec& spec, const IpcPlan& plan) {
  const Trajectory t = Build(task, plan);
  std::vector<int> out;
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    if (!Satisfied(spec.constraints[i], t)) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace sextant::planner::pddl3
