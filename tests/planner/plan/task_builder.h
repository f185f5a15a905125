#ifndef SEXTANT_TESTS_PLANNER_PLAN_TASK_BUILDER_H_
#define SEXTANT_TESTS_PLANNER_PLAN_TASK_BUILDER_H_

// Builds ground Tasks by hand for the plan IO and validator tests, so that they do not depend
// on the PDDL front end: facts are named by their text ("at auv s"), actions by schema and
// arguments, times in PDDL units at resolution 1000.

#include <algorithm>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "planner/task.h"

namespace sextant::planner::testing {

class TaskBuilder {
 public:
  explicit TaskBuilder(Time resolution = 1000) { task_.resolution = resolution; task_.epsilon = 1; }

  // "at auv s" -> the fact (at auv s), created on first use.
  FactId F(const std::string& text) {
    auto it = ids_.find(text);
    if (it != ids_.end()) return it->second;
    std::istringstream in(text);
    Fact fact;
    in >> fact.predicate;
    for (std::string arg; in >> arg;) fact.args.push_back(arg);
    const FactId id = static_cast<FactId>(task_.facts.size());
    task_.facts.push_back(fact);
    ids_[text] = id;
    return id;
  }

  // Ticks from PDDL time units (exact for the values the tests use).
  Time T(double units) const {
    return static_cast<Time>(units * static_cast<double>(task_.resolution) + 0.5);
  }

  // A new action "schema args..." with a fixed duration; returns it for filling in.
  GroundAction& Action(const std::string& text, double duration) {
    std::istringstream in(text);
    GroundAction a;
    in >> a.schema;
    for (std::string arg; in >> arg;) a.args.push_back(arg);
    a.min_duration = a.max_duration = T(duration);
    task_.actions.push_back(a);
    return task_.actions.back();
  }

  void Init(const std::string& text) { task_.init.push_back(F(text)); }
  void Til(double time, const std::string& text, bool positive) {
    task_.timed_literals.push_back({T(time), F(text), positive});
  }
  void Goal(const std::string& text) { task_.goal_pos.push_back(F(text)); }
  void GoalNot(const std::string& text) { task_.goal_neg.push_back(F(text)); }

  Task Build() const;

 private:
  Task task_;
  std::map<std::string, FactId> ids_;
};

inline Task TaskBuilder::Build() const {
  Task t = task_;
  std::sort(t.init.begin(), t.init.end());
  t.init.erase(std::unique(t.init.begin(), t.init.end()), t.init.end());
  std::stable_sort(t.timed_literals.begin(), t.timed_literals.end(),
                   [](const TimedLiteral& a, const TimedLiteral& b) { return a.time < b.time; });
  return t;
}

}  // namespace sextant::planner::testing

#endif  // SEXTANT_TESTS_PLANNER_PLAN_TASK_BUILDER_H_
