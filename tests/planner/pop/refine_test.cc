// Adding a goal to an existing plan by refinement (what goal admission during execution builds
// on): reuse of an existing producer, insertion of steps, refusal leaving the plan unchanged.

#include "planner/pop/refine.h"

#include <string>

#include "gtest/gtest.h"
#include "planner/pop/plan_builder.h"
#include "planner/pop/schedule.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::FindFact;
using testing::FindStep;
using testing::LoadExample;
using testing::SolveChecked;
using testing::ValidationError;

using testing::kMinute;

Plan SolvedPlan(const std::string& mission) {
  SolveResult r = SolveChecked(LoadExample("auv", mission));
  EXPECT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  return std::move(r.plan);
}

Goal MakeGoal(const Plan& plan, const std::string& fact, TimeWindow window) {
  Goal g;
  g.fact = FindFact(*plan.task, fact);
  g.name = fact;
  g.window = window;
  g.policy = Policy::kEarliestStart;
  return g;
}

TEST(RefineTest, SampleVent1IsPlacedAfterThe1300Surfacing) {
  Plan plan = SolvedPlan("mission-12h-surface1300.pddl");
  const Plan before = plan;
  absl::StatusOr<RefineResult> r =
      AddGoalByRefinement(plan, MakeGoal(plan, "(sampled vent1)", TimeWindow{}));
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, Outcome::kSolved) << r->reason;
  EXPECT_FALSE(r->reused_producer);
  EXPECT_EQ(r->steps_added, 3);  // down to Vent1, sample, back up
  EXPECT_EQ(ValidationError(plan), "") << FormatIpcPlan(plan);
  EXPECT_EQ(plan.version, before.version + 1);
  // Every old step is still there, with its id and action.
  ASSERT_GT(plan.steps.size(), before.steps.size());
  for (size_t i = 0; i < before.steps.size(); ++i) {
    EXPECT_EQ(plan.steps[i].kind, before.steps[i].kind);
    EXPECT_EQ(plan.steps[i].action, before.steps[i].action);
    EXPECT_TRUE(plan.steps[i].active);
  }
  const StepId meet = FindStep(plan, "(rendezvous auv1 surface)");
  const StepId sample = FindStep(plan, "(sample auv1 vent1)");
  ASSERT_GE(sample, 0);
  EXPECT_GT(plan.stn.lb(plan.steps[sample].start), plan.stn.lb(plan.steps[meet].end));
  // The new goal has its step and link; "at surface at the end" now comes from the new return.
  const Goal& added = plan.goals[r->goal];
  EXPECT_EQ(added.name, "(sampled vent1)");
  EXPECT_EQ(added.status, GoalStatus::kAdmitted);
  const StepId final_go = FindStep(plan, "(go auv1 vent1 surface)", 1);
  ASSERT_GE(final_go, static_cast<StepId>(before.steps.size()));
  for (const Goal& g : plan.goals) {
    if (g.name != "(at auv1 surface)") continue;
    int active = 0;
    for (const CausalLink& l : plan.links) {
      if (!l.active || l.consumer != g.step) continue;
      ++active;
      EXPECT_EQ(l.producer, final_go);
    }
    EXPECT_EQ(active, 1);
  }
}

TEST(RefineTest, ReusesAnExistingProducer) {
  Plan plan = SolvedPlan("mission-12h.pddl");
  const size_t steps = plan.steps.size();
  // Be at Vent2 at some time in [130, 200]: the vehicle already is, from 125 until it leaves.
  absl::StatusOr<RefineResult> r = AddGoalByRefinement(
      plan, MakeGoal(plan, "(at auv1 vent2)", TimeWindow{130 * kMinute, 200 * kMinute, 0}));
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->outcome, Outcome::kSolved) << r->reason;
  EXPECT_TRUE(r->reused_producer);
  EXPECT_EQ(r->steps_added, 0);
  EXPECT_EQ(plan.steps.size(), steps + 1);  // the goal step only
  EXPECT_EQ(ValidationError(plan), "");
  // The departure from Vent2 now waits for the goal.
  const StepId leave = FindStep(plan, "(go auv1 vent2 vent1)");
  EXPECT_GT(plan.stn.lb(plan.steps[leave].start), 130 * kMinute);
  const Goal& g = plan.goals[r->goal];
  const StepId arrive = FindStep(plan, "(go auv1 vent1 vent2)");
  bool linked = false;
  for (const CausalLink& l : plan.links) {
    linked |= l.active && l.consumer == g.step && l.producer == arrive;
  }
  EXPECT_TRUE(linked);
}

TEST(RefineTest, GoalThatCannotFitIsRefusedAndThePlanIsUnchanged) {
  Plan plan = SolvedPlan("mission-12h-surface1300.pddl");
  const std::string text = FormatIpcPlan(plan);
  const size_t steps = plan.steps.size(), links = plan.links.size(), goals = plan.goals.size();
  const int32_t constraints = plan.stn.num_constraint_ids();
  const int64_t version = plan.version;
  SearchOptions options;
  options.max_expansions = 2000;
  // Vent1 is an hour away: sampling it within the first 30 minutes is impossible.
  absl::StatusOr<RefineResult> r = AddGoalByRefinement(
      plan, MakeGoal(plan, "(sampled vent1)", TimeWindow{0, 30 * kMinute, 0}), options);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_NE(r->outcome, Outcome::kSolved);
  EXPECT_FALSE(r->reason.empty());
  EXPECT_EQ(FormatIpcPlan(plan), text);
  EXPECT_EQ(plan.steps.size(), steps);
  EXPECT_EQ(plan.links.size(), links);
  EXPECT_EQ(plan.goals.size(), goals);
  EXPECT_EQ(plan.stn.num_constraint_ids(), constraints);
  EXPECT_EQ(plan.version, version);
}

TEST(RefineTest, MalformedGoalIsAnError) {
  Plan plan = SolvedPlan("mission-12h.pddl");
  Goal g;
  g.fact = 12345;
  EXPECT_EQ(AddGoalByRefinement(plan, g).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace sextant::planner::pop
