#include "tests/executive/auv_fixtures.h"

#include <cstdlib>
#include <iostream>

namespace sextant::executive::testing {
namespace {

using planner::ConditionKind;
using planner::Happening;
using planner::Policy;

// Fixtures are fixed data: a failure to build one is a bug in the fixture or the STN.
template <typename T>
T Must(absl::StatusOr<T> v, const char* what) {
  if (!v.ok()) {
    std::cerr << "fixture " << what << ": " << v.status() << "\n";
    std::abort();
  }
  return *std::move(v);
}
void Must(absl::Status s, const char* what) {
  if (!s.ok()) {
    std::cerr << "fixture " << what << ": " << s << "\n";
    std::abort();
  }
}

AuvPlan Build(bool guard) {
  sim::PlanBuilder b({{"at", {"auv", "surface"}}}, kMissionEnd);
  AuvPlan f;
  const auto at = [&](const char* l) { return b.Fact("at", {"auv", l}); };
  f.go_s_v1 = Must(b.Action("go", {"auv", "surface", "vent1"}, kSurfaceVent1, kSurfaceVent1), "go");
  Must(b.Link(b.initial(), Happening::kEnd, at("surface"), f.go_s_v1, ConditionKind::kAtStart), "l");
  f.go_v1_v2 = Must(b.Action("go", {"auv", "vent1", "vent2"}, kVent1Vent2, kVent1Vent2), "go");
  Must(b.Link(f.go_s_v1, Happening::kEnd, at("vent1"), f.go_v1_v2, ConditionKind::kAtStart), "l");
  f.sample_v2 = Must(b.Action("sample", {"auv", "vent2"}, kSampleVent2, kSampleVent2), "sample");
  Must(b.Link(f.go_v1_v2, Happening::kEnd, at("vent2"), f.sample_v2, ConditionKind::kAtStart), "l");
  const auto sampled2 = b.Fact("sampled", {"vent2"});
  f.sample_vent2 = Must(b.Goal("sample-vent2", sampled2, Policy::kEarliestStart, {}), "goal");
  Must(b.Link(f.sample_v2, Happening::kEnd, sampled2, b.plan().goals[f.sample_vent2].step,
              ConditionKind::kGoal),
       "l");
  f.go_v2_v1 = Must(b.Action("go", {"auv", "vent2", "vent1"}, kVent1Vent2, kVent1Vent2), "go");
  Must(b.Link(f.go_v1_v2, Happening::kEnd, at("vent2"), f.go_v2_v1, ConditionKind::kAtStart), "l");
  Must(b.Order(b.EndOf(f.sample_v2), b.StartOf(f.go_v2_v1), 0,
               "go V2->V1 deletes (at auv vent2), which sample V2 needs over all"),
       "o");
  f.go_v1_s = Must(b.Action("go", {"auv", "vent1", "surface"}, kSurfaceVent1, kSurfaceVent1), "go");
  Must(b.Link(f.go_v2_v1, Happening::kEnd, at("vent1"), f.go_v1_s, ConditionKind::kAtStart), "l");
  if (guard) {
    f.guard = Must(b.Goal("surface-1300", at("surface"), Policy::kNone,
                          planner::TimeWindow{kGuardTime, kGuardTime, 0}),
                   "guard");
    Must(b.Link(f.go_v1_s, Happening::kEnd, at("surface"), b.plan().goals[f.guard].step,
                ConditionKind::kGoal),
         "l");
  }
  f.at_surface = Must(b.Goal("at-surface", at("surface"), Policy::kLatestStart,
                             planner::TimeWindow{0, kMissionEnd, 0}),
                      "goal");
  Must(b.Link(f.go_v1_s, Happening::kEnd, at("surface"), b.plan().goals[f.at_surface].step,
              ConditionKind::kGoal),
       "l");
  f.plan = b.Build();
  return f;
}

}  // namespace

AuvPlan InitialPlan() { return Build(false); }
AuvPlan GuardPlan() { return Build(true); }

AuvPlan InsertSampleVent1(const AuvPlan& fixture, const Plan& current) {
  AuvPlan f = fixture;
  sim::PlanBuilder b(current);
  const auto at = [&](const char* l) { return b.Fact("at", {"auv", l}); };
  const StepId final_step = current.goals[f.at_surface].step;
  // The final goal will be reached by the last go: its link from the mid-day surfacing goes.
  for (planner::CausalLink& l : b.mutable_plan().links) {
    if (l.consumer == final_step) l.active = false;
  }
  f.go_s_v1_again =
      Must(b.Action("go", {"auv", "surface", "vent1"}, kSurfaceVent1, kSurfaceVent1), "go");
  Must(b.Link(f.go_v1_s, Happening::kEnd, at("surface"), f.go_s_v1_again, ConditionKind::kAtStart),
       "l");
  Must(b.Order(b.EndOf(current.goals[f.guard].step), b.StartOf(f.go_s_v1_again), 0,
               "go S->V1 deletes (at auv surface), which the 13:00 surfacing needs"),
       "o");
  f.sample_v1 = Must(b.Action("sample", {"auv", "vent1"}, kSampleVent1, kSampleVent1), "sample");
  Must(b.Link(f.go_s_v1_again, Happening::kEnd, at("vent1"), f.sample_v1, ConditionKind::kAtStart),
       "l");
  const auto sampled1 = b.Fact("sampled", {"vent1"});
  f.sample_vent1 = Must(b.Goal("sample-vent1", sampled1, Policy::kEarliestStart, {}), "goal");
  Must(b.Link(f.sample_v1, Happening::kEnd, sampled1, b.plan().goals[f.sample_vent1].step,
              ConditionKind::kGoal),
       "l");
  f.go_v1_s_final =
      Must(b.Action("go", {"auv", "vent1", "surface"}, kSurfaceVent1, kSurfaceVent1), "go");
  Must(b.Link(f.go_s_v1_again, Happening::kEnd, at("vent1"), f.go_v1_s_final,
              ConditionKind::kAtStart),
       "l");
  Must(b.Order(b.EndOf(f.sample_v1), b.StartOf(f.go_v1_s_final), 0,
               "go V1->S deletes (at auv vent1), which sample V1 needs over all"),
       "o");
  Must(b.Link(f.go_v1_s_final, Happening::kEnd, at("surface"), final_step, ConditionKind::kGoal),
       "l");
  f.plan = b.Build();
  return f;
}

}  // namespace sextant::executive::testing
