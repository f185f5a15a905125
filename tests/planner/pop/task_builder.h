#ifndef SEXTANT_TESTS_PLANNER_POP_TASK_BUILDER_H_
#define SEXTANT_TESTS_PLANNER_POP_TASK_BUILDER_H_

// Hand-built ground tasks for tests that need exact control over facts and actions.

#include <memory>
#include <string>
#include <vector>

#include "planner/task.h"

namespace sextant::planner::pop::testing {

class TaskBuilder {
 public:
  TaskBuilder() { task_.resolution = 1; task_.epsilon = 1; }
  FactId Fact(const std::string& name) {
    task_.facts.push_back({name, {}});
    return static_cast<FactId>(task_.facts.size()) - 1;
  }
  // Returns a reference valid until the next Action call.
  GroundAction& Action(const std::string& name, Time duration) {
    GroundAction a;
    a.schema = name;
    a.min_duration = a.max_duration = duration;
    task_.actions.push_back(a);
    return task_.actions.back();
  }
  void Init(FactId f) { task_.init.push_back(f); }
  void Goal(FactId f) { task_.goal_pos.push_back(f); }
  void Til(Time t, FactId f, bool positive) { task_.timed_literals.push_back({t, f, positive}); }
  // A transit: from `from` (deleted at its start) to `to` (added at its end).
  void Transit(const std::string& name, Time duration, FactId from, FactId to) {
    GroundAction& a = Action(name, duration);
    a.start_pos = {from};
    a.start_del = {from};
    a.end_add = {to};
  }
  std::shared_ptr<const Task> Build() { return std::make_shared<const Task>(task_); }

 private:
  Task task_;
};

}  // namespace sextant::planner::pop::testing

#endif  // SEXTANT_TESTS_PLANNER_POP_TASK_BUILDER_H_
