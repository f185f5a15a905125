// Safety goals (Goal::safety, issue 13): never displaced for another goal, kept first by a
// repair, and pursued late rather than failed when their own deadline can no longer be met.

#include <string>

#include "gtest/gtest.h"
#include "planner/replan/mission.h"
#include "planner/replan/state.h"
#include "tests/planner/replan/test_util.h"

namespace sextant::planner::replan {
namespace {

using testing::CheckPlan;
using testing::ExecuteEarliestUntil;
using testing::FindAction;
using testing::LoadAuv;
using testing::Min;
using testing::SolveOrDie;

GoalId GoalNamed(const Plan& p, const std::string& name) {
  for (const Goal& g : p.goals) {
    if (g.name == name) return g.id;
  }
  return -1;
}

TEST(SafetyGoalTest, NeverDisplacedForAHigherPriorityGoal) {
  // MissionTest.HigherPriorityGoalDisplacesLowerOneOtherwiseRefused: a priority-5 goal at
  // Vent2 at 12:40 displaces the 13:00 rendezvous. Once the rendezvous is a safety goal it is
  // refused instead, and nothing changes.
  Plan plan = SolveOrDie(LoadAuv("mission-12h-surface1300.pddl"));
  const GoalId meet = GoalNamed(plan, "(met-ship auv1)");
  ASSERT_GE(meet, 0);
  plan.goals[meet].safety = true;
  Mission m(plan);
  const std::string dump = CanonicalDump(m.plan());
  GoalSpec g;
  g.literal = "(at auv1 vent2)";
  g.window.earliest = g.window.latest = Min(plan, 280);
  g.window.min_duration = Min(plan, 50);
  g.priority = 5;
  absl::StatusOr<EditResult> r = m.AddGoal(g);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->outcome, EditOutcome::kRefused) << r->reason;
  EXPECT_TRUE(r->dropped.empty());
  EXPECT_EQ(CanonicalDump(m.plan()), dump);
}

// The vehicle must be at Vent1 by minute 62 (a goal with its own deadline); the dive there
// ends late, at 70. Returns the mission after the repair.
Mission LateDive(bool safety, EditResult* repair) {
  Plan plan = SolveOrDie(LoadAuv("mission-12h.pddl"));
  ExecuteEarliestUntil(plan, Min(plan, 1));
  Mission m(plan);
  GoalSpec g;
  g.literal = "(at auv1 vent1)";
  g.window.latest = Min(plan, 62);
  g.policy = Policy::kLatestStart;
  g.safety = safety;
  absl::StatusOr<EditResult> add = m.AddGoal(g);
  EXPECT_TRUE(add.ok()) << add.status();
  if (add.ok()) {
    EXPECT_EQ(add->outcome, EditOutcome::kAdmitted) << add->reason;
  }
  const StepId dive = FindAction(m.plan(), "(go auv1 surface vent1)");
  EXPECT_GE(dive, 0);
  absl::StatusOr<EditResult> r = m.ObserveStep(dive, ObservationKind::kEnded, Min(plan, 70));
  EXPECT_TRUE(r.ok()) << r.status();
  if (r.ok()) *repair = *r;
  return m;
}

TEST(SafetyGoalTest, PursuedLateRatherThanFailedWhenItsDeadlinePasses) {
  for (const bool safety : {false, true}) {
    EditResult r;
    Mission m = LateDive(safety, &r);
    EXPECT_EQ(r.outcome, EditOutcome::kRepaired) << r.reason;
    const GoalId g = GoalNamed(m.plan(), "(at auv1 vent1)");
    ASSERT_GE(g, 0);
    const Goal& goal = m.plan().goals[g];
    if (!safety) {
      EXPECT_EQ(goal.status, GoalStatus::kFailed) << goal.reason;
      continue;
    }
    EXPECT_NE(goal.status, GoalStatus::kFailed) << goal.reason;
    EXPECT_NE(goal.reason.find("pursued as soon as possible (late)"), std::string::npos)
        << goal.reason;
    EXPECT_EQ(CheckPlan(m), "");
  }
}

}  // namespace
}  // namespace sextant::planner::replan
