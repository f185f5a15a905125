#ifndef SEXTANT_TESTS_PLANNER_PLAN_AUV_TASK_H_
#define SEXTANT_TESTS_PLANNER_PLAN_AUV_TASK_H_

// The 12-hour AUV mission of examples/auv/mission-12h.pddl, ground by hand (minutes,
// resolution 1000): Surface - Vent1 - Vent2, transits 60 and 65, sampling 11, the mission
// closes at 720.

#include "planner/task.h"
#include "tests/planner/plan/task_builder.h"

namespace sextant::planner::testing {

enum AuvAction : ActionId {
  kGoSV1 = 0,
  kGoV1S,
  kGoV1V2,
  kGoV2V1,
  kSampleV1,
  kSampleV2,
};

inline Task AuvTask() {
  TaskBuilder b;
  const FactId open = b.F("mission-open");
  const auto go = [&](const std::string& from, const std::string& to, double minutes) {
    GroundAction& a = b.Action("go auv1 " + from + " " + to, minutes);
    const FactId at_from = b.F("at auv1 " + from);
    const FactId at_to = b.F("at auv1 " + to);
    a.start_pos = {at_from, open};
    a.over_pos = {open};
    a.start_del = {at_from};
    a.end_add = {at_to};
  };
  go("surface", "vent1", 60);
  go("vent1", "surface", 60);
  go("vent1", "vent2", 65);
  go("vent2", "vent1", 65);
  for (const std::string vent : {"vent1", "vent2"}) {
    GroundAction& a = b.Action("sample auv1 " + vent, 11);
    const FactId at = b.F("at auv1 " + vent);
    a.start_pos = {at, open};
    a.over_pos = {at, open};
    a.end_add = {b.F("sampled " + vent)};
  }
  b.Init("at auv1 surface");
  b.Init("mission-open");
  b.Til(720, "mission-open", false);
  b.Goal("sampled vent2");
  b.Goal("at auv1 surface");
  Task t = b.Build();
  t.domain_name = "auv";
  t.problem_name = "mission-12h";
  return t;
}

}  // namespace sextant::planner::testing

#endif  // SEXTANT_TESTS_PLANNER_PLAN_AUV_TASK_H_
