// The mission simulator on the experiment model (200 ticks, Ship + 10 waypoints).

#include "executive/sim/mission_sim.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace sextant::executive::sim {
namespace {

TEST(ChainPlan, ExperimentModelShape) {
  auto chain = BuildChainPlan(ExperimentSpec());
  ASSERT_TRUE(chain.ok()) << chain.status();
  EXPECT_EQ(chain->outbound.size(), 10u);
  EXPECT_EQ(chain->inbound.size(), 10u);
  EXPECT_EQ(chain->samples.size(), 1u);
  auto bad = BuildChainPlan(ChainSpec{.num_waypoints = 3, .vents = {VentGoal{7}}});
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), ::testing::HasSubstr("waypoint 7"));
}

TEST(MissionSim, PoliciesDifferAsThePaperSays) {
  SimOptions o;
  o.missions = 1;
  o.random_goals = 0;
  auto proactive = RunMission(o, "proactive", 0, nullptr);
  auto paper = RunMission(o, "paper", 0, nullptr);
  auto deferred = RunMission(o, "deferred", 0, nullptr);
  ASSERT_TRUE(proactive.ok() && paper.ok() && deferred.ok());
  // Proactive is back at the ship at tick 76 (15 + 18 + 10 + 18 + 15).
  EXPECT_EQ(proactive->makespan, 76);
  // The paper's search surveys early and defers the return to its latest start: back at 200.
  EXPECT_EQ(paper->makespan, 200);
  EXPECT_EQ(deferred->makespan, 200);
  for (const auto* r : {&*proactive, &*paper, &*deferred}) {
    EXPECT_EQ(r->goals_achieved, 2);
    EXPECT_EQ(r->goals_dropped, 0);
    EXPECT_EQ(r->errors, 0);
    EXPECT_EQ(r->transit, 66);
    EXPECT_EQ(r->ticks, 202);
  }
}

TEST(MissionSim, ArrivingGoalsWithoutAReplannerAreCountedNotInserted) {
  SimOptions o;
  o.missions = 3;
  auto s = RunSimulation(o, {"cached"}, nullptr);
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->size(), 1u);
  EXPECT_EQ((*s)[0].goals_not_inserted, 3);
  EXPECT_EQ((*s)[0].goals_achieved, 6);
}

TEST(MissionSim, AnInserterThatRefusesCountsRefusals) {
  SimOptions o;
  o.missions = 2;
  GoalInserter refuse = [](const Plan&, const GoalRequest& g, Time) -> absl::StatusOr<Plan> {
    return absl::FailedPreconditionError("no room for " + g.name);
  };
  auto s = RunSimulation(o, {"paper"}, refuse);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ((*s)[0].goals_refused, 2);
}

TEST(MissionSim, NoiseVariesDurationsWithinThePlansRanges) {
  SimOptions o;
  o.noise = 0.5;
  o.random_goals = 0;
  auto a = RunMission(o, "proactive", 1, nullptr);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->errors, 0);
  EXPECT_GE(a->transit, 66);
  EXPECT_LE(a->transit, 66 + 33 + 10);
}

}  // namespace
}  // namespace sextant::executive::sim
