// The executive's own behaviour: enabling, controllable and contingent ends, observations,
// bad input, plan versions, clocks.

#include "executive/executive.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "executive/sim/plan_builder.h"
#include "tests/executive/auv_fixtures.h"
#include "tests/executive/test_mission.h"

namespace sextant::executive::testing {
namespace {

using ::testing::HasSubstr;
using planner::ConditionKind;
using planner::Happening;

std::unique_ptr<Executive> Make(planner::Plan plan, const char* policy,
                                ExecutiveOptions options = {}) {
  auto exec = Executive::Create(std::move(plan), *MakePolicySearch(policy), options);
  EXPECT_TRUE(exec.ok()) << exec.status();
  return *std::move(exec);
}

TEST(Executive, ControllableEndOfAFlexibleActionFollowsThePolicy) {
  // A survey that may last 10..50, feeding an EARLIEST goal, then one feeding nothing.
  sim::PlanBuilder b({{"at", {"auv", "v"}}}, 500);
  const auto at = b.Fact("at", {"auv", "v"});
  const StepId s1 = *b.Action("sample", {"auv", "v"}, 10, 50);
  ASSERT_TRUE(b.Link(b.initial(), Happening::kEnd, at, s1, ConditionKind::kAtStart).ok());
  const auto done = b.Fact("sampled", {"v"});
  const GoalId g = *b.Goal("sample-v", done, Policy::kEarliestStart, {});
  ASSERT_TRUE(b.Link(s1, Happening::kEnd, done, b.plan().goals[g].step, ConditionKind::kGoal).ok());
  const StepId s2 = *b.Action("loiter", {"auv", "v"}, 10, 50);
  ASSERT_TRUE(b.Link(b.initial(), Happening::kEnd, at, s2, ConditionKind::kAtStart).ok());
  ASSERT_TRUE(b.Order(b.EndOf(s1), b.StartOf(s2), 0, "one thing at a time").ok());
  TestMission m(b.Build(), "paper");
  m.RunUntil(500);
  EXPECT_TRUE(m.errors().empty());
  EXPECT_EQ(m.exec().role(m.exec().plan().steps[s1].end), TimepointRole::kControllable);
  EXPECT_EQ(m.StartTime(s1), 0);
  EXPECT_EQ(m.EndTime(s1), 10);   // EARLIEST: as short as allowed
  EXPECT_EQ(m.StartTime(s2), 490);  // default LATEST: latest start = 500 - 10 (min duration)
  EXPECT_EQ(m.EndTime(s2), 500);  // and its end at its latest
  const std::vector<Decision> ends = m.About(s2, Happening::kEnd);
  ASSERT_FALSE(ends.empty());
  EXPECT_EQ(ends.back().reason, DecisionReason::kLatestStartReached);
  EXPECT_EQ(ends.back().policy.source, PolicySource::kDefault);
  EXPECT_THAT(ends.back().explanation, HasSubstr("default LATEST_START: no goal reached"));
}

TEST(Executive, ContingentEndsAreOnlyObserved) {
  AuvPlan f = InitialPlan();
  auto exec = Make(f.plan, "paper");
  const auto& go = exec->plan().steps[f.go_s_v1];
  EXPECT_EQ(exec->role(go.start), TimepointRole::kControllable);
  EXPECT_EQ(exec->role(go.end), TimepointRole::kContingent);
  ASSERT_TRUE(exec->Tick({0, 0}).ok());
  EXPECT_TRUE(exec->plan().stn.IsExecuted(go.start));
  // No report: the end stays open however long we wait, and is reported overdue once late.
  for (stn::Time t = 1; t <= 60; ++t) ASSERT_TRUE(exec->Tick({t, t}).ok());
  EXPECT_FALSE(exec->plan().stn.IsExecuted(go.end));
  auto late = exec->Tick({61, 61});
  ASSERT_TRUE(late.ok());
  ASSERT_EQ(late->overdue.size(), 1u);
  EXPECT_EQ(late->overdue[0].timepoint, go.end);
}

TEST(Executive, AnObservedEndLandsAtItsTimeBetweenTicks) {
  AuvPlan f = InitialPlan();
  ExecutiveOptions o;
  o.tick_period = 7;
  auto exec = Make(f.plan, "paper", o);
  ASSERT_TRUE(exec->Tick({0, 0}).ok());
  for (int k = 1; k <= 8; ++k) ASSERT_TRUE(exec->Tick({k, 7 * k}).ok());  // now = 56
  ASSERT_TRUE(exec->Observe({f.go_s_v1, ObservationKind::kEnded, 60}).ok());
  auto r = exec->Tick({9, 63});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->errors.empty()) << r->errors.front();
  EXPECT_EQ(exec->plan().stn.lb(exec->plan().steps[f.go_s_v1].end), 60);
  // The next go is enabled at 60 and dispatched at the first tick after: 63.
  EXPECT_EQ(exec->plan().stn.lb(exec->plan().steps[f.go_v1_v2].start), 63);
}

TEST(Executive, ZeroSeparationsAreDecidedInTheSameTick) {
  // The sample's end and the EARLIEST goal's start and end all happen in the tick of the end.
  AuvPlan f = InitialPlan();
  TestMission m(f.plan, "paper");
  m.RunUntil(191);
  const StepId goal_step = m.exec().plan().goals[f.sample_vent2].step;
  EXPECT_EQ(m.StartTime(goal_step), 191);
  EXPECT_EQ(m.EndTime(goal_step), 191);
}

TEST(Executive, RefusesBadInputAndKeepsItsState) {
  AuvPlan f = InitialPlan();
  planner::Plan broken = f.plan;
  broken.steps[2].start = 999;
  auto bad = Executive::Create(broken, *MakePolicySearch("paper"));
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("plan step 2 refers to timepoint 999"));
  EXPECT_FALSE(Executive::Create(f.plan, nullptr).ok());

  auto exec = Make(f.plan, "paper");
  ASSERT_TRUE(exec->Tick({0, 0}).ok());
  ASSERT_TRUE(exec->Tick({5, 5}).ok());
  auto earlier = exec->Tick({4, 4});
  ASSERT_FALSE(earlier.ok());
  EXPECT_EQ(earlier.status().code(), absl::StatusCode::kInvalidArgument);

  EXPECT_THAT(std::string(exec->Observe({42, ObservationKind::kEnded, 5}).message()),
              HasSubstr("unknown step 42"));
  const StepId goal_step = exec->plan().goals[f.sample_vent2].step;
  EXPECT_THAT(std::string(exec->Observe({goal_step, ObservationKind::kEnded, 5}).message()),
              HasSubstr("not an action"));
  // An end that contradicts the plan (the go lasts exactly 60) is reported, not applied.
  ASSERT_TRUE(exec->Observe({f.go_s_v1, ObservationKind::kEnded, 6}).ok());
  auto r = exec->Tick({6, 6});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->errors.size(), 1u);
  EXPECT_THAT(std::string(r->errors[0].message()), HasSubstr("(go auv surface vent1)"));
  EXPECT_FALSE(exec->plan().stn.IsExecuted(exec->plan().steps[f.go_s_v1].end));

  // An older plan version is refused and the current one stays.
  planner::Plan old = exec->plan();
  old.version = 0;
  EXPECT_THAT(std::string(exec->ReplacePlan(old).message()), HasSubstr("not newer"));
  EXPECT_EQ(exec->plan().version, f.plan.version);
}

TEST(Executive, AFailedStepBlocksWhatDependsOnIt) {
  AuvPlan f = InitialPlan();
  auto exec = Make(f.plan, "paper");
  ASSERT_TRUE(exec->Tick({0, 0}).ok());
  ASSERT_TRUE(exec->Observe({f.go_s_v1, ObservationKind::kFailed, 30}).ok());
  auto r = exec->Tick({30, 30});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->failed.size(), 1u);
  EXPECT_EQ(exec->plan().steps[f.go_s_v1].status, planner::StepStatus::kFailed);
  for (stn::Time t = 31; t < 100; ++t) {
    auto rr = exec->Tick({t, t});
    ASSERT_TRUE(rr.ok());
    for (const Decision& d : rr->decisions) EXPECT_NE(d.step, f.go_v1_v2);
  }
  EXPECT_TRUE(exec->Done());
}

TEST(Executive, DoneWhenOnlyUnboundedDeferredStepsRemain) {
  AuvPlan f = InitialPlan();
  TestMission m(f.plan, "paper");
  m.RunUntil(kMissionEnd);
  EXPECT_TRUE(m.exec().Done());
}

TEST(Executive, GoalsHeldUntilTheEndAreAchievedWhenTheMissionCompletes) {
  // The return to the surface is deferred without a deadline: its goal step stays open while
  // anything else may still happen, and is closed (achieved) once nothing is left.
  AuvPlan f = InitialPlan();
  TestMission m(f.plan, "paper");
  m.RunUntil(kMissionEnd);
  ASSERT_TRUE(m.exec().Done());
  EXPECT_TRUE(m.errors().empty());
  for (const planner::Goal& g : m.exec().plan().goals) {
    EXPECT_EQ(g.status, planner::GoalStatus::kAchieved) << g.name;
  }
}

TEST(Executive, AGoalWithoutDeadlineIsClosedAtTheEndOfTheMission) {
  // "Be at the surface", deferred and with no latest time (a problem file's goal): its step
  // would wait for ever; once the dive back is done and nothing else is left, it is closed at
  // the end of the mission and the goal is achieved, without errors or overdue reports.
  sim::PlanBuilder b({{"at", {"auv", "vent1"}}}, kMissionEnd);
  const auto surface = b.Fact("at", {"auv", "surface"});
  const StepId go = b.Action("go", {"auv", "vent1", "surface"}, 60, 60).value();
  ASSERT_TRUE(b.Link(b.initial(), Happening::kEnd, b.Fact("at", {"auv", "vent1"}), go,
                     ConditionKind::kAtStart)
                  .ok());
  const planner::GoalId goal =
      b.Goal("at-surface", surface, Policy::kLatestStart, planner::TimeWindow{}).value();
  ASSERT_TRUE(b.Link(go, Happening::kEnd, surface, b.plan().goals[goal].step,
                     ConditionKind::kGoal)
                  .ok());
  TestMission m(b.Build(), "paper");
  m.RunUntil(kMissionEnd + 10);  // the dive back is deferred to its latest start (ends at 720)
  EXPECT_TRUE(m.exec().Done());
  EXPECT_TRUE(m.errors().empty());
  EXPECT_EQ(m.exec().plan().goals[goal].status, planner::GoalStatus::kAchieved);
  int closed = 0;
  for (const Decision& d : m.decisions()) closed += d.reason == DecisionReason::kMissionEnd;
  EXPECT_EQ(closed, 2);  // the goal step's start and end
}

TEST(Clock, SimulatedTicksAreEvenlySpaced) {
  SimulatedClock c(5, 100);
  EXPECT_EQ(c.Next().now, 100);
  const Tick t = c.Next();
  EXPECT_EQ(t.index, 1);
  EXPECT_EQ(t.now, 105);
}

TEST(Clock, RealTimeTicksCarryMissionTimeNotWallTime) {
  RealTimeClock c(1000, std::chrono::milliseconds(2));
  const auto t0 = std::chrono::steady_clock::now();
  Tick t;
  for (int i = 0; i < 4; ++i) t = c.Next();
  EXPECT_EQ(t.index, 3);
  EXPECT_EQ(t.now, 3000);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(6));
}

}  // namespace
}  // namespace sextant::executive::testing
