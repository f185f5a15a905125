// The mission simulator on the experiment model (200 ticks, Ship + 10 waypoints).

#include "executive/sim/mission_sim.h"

#include <algorithm>
#include <string>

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

TEST(MissionSim, RecordsRoundsTimelineAndGoals) {
  SimOptions o;
  o.random_goals = 0;
  o.record = true;
  GoalRequest g;
  g.name = "sample-wp8";
  g.predicate = "sampled";
  g.args = {"wp8"};
  o.scheduled_goals.emplace_back(127, g);
  GoalInserter refuse = [](const Plan&, const GoalRequest& goal, Time) -> absl::StatusOr<Plan> {
    return absl::FailedPreconditionError("no room for " + goal.name);
  };
  auto r = RunMission(o, "proactive", 0, refuse);
  ASSERT_TRUE(r.ok()) << r.status();
  // One record per tick; the goal arrives at the tick of 127.
  ASSERT_EQ(r->rounds.size(), 202u);
  EXPECT_EQ(r->rounds[127].now, 127);
  EXPECT_EQ(r->rounds[127].goals_arrived, 1);
  EXPECT_EQ(r->rounds[0].proactive, r->rounds[0].dispatched);
  EXPECT_GT(r->rounds[0].dispatched, 0);
  // The vehicle went out and back: 10 legs out, a survey, 10 legs back, a recovery or none.
  ASSERT_GE(r->timeline.size(), 21u);
  EXPECT_EQ(r->timeline[0].schema, "go");
  EXPECT_EQ(r->timeline[0].start, 0);
  EXPECT_EQ(r->timeline[0].end, 15);
  EXPECT_EQ(r->timeline.back().end, 76);
  ASSERT_EQ(r->goals.size(), 3u);
  EXPECT_EQ(r->goals[2].name, "sample-wp8");
  EXPECT_EQ(r->goals[2].arrived, 127);
  EXPECT_EQ(r->goals[2].admission, "refused: no room for sample-wp8");
  EXPECT_FALSE(r->goals[2].achieved);
  EXPECT_TRUE(r->goals[0].achieved);
  // CSV: one line per record, as many fields as the header.
  const std::string rounds = RoundsCsv("proactive", 0, *r, 1);
  EXPECT_EQ(std::count(rounds.begin(), rounds.end(), '\n'), 202);
  const std::string header = kRoundsCsvHeader;
  const std::string first = rounds.substr(0, rounds.find('\n') + 1);
  EXPECT_EQ(std::count(first.begin(), first.end(), ','),
            std::count(header.begin(), header.end(), ','));
  EXPECT_THAT(TimelineCsv("proactive", 0, *r, 1),
              ::testing::StartsWith("proactive,0,(go auv ship wp1),go,auv ship wp1,0,15\n"));
  EXPECT_THAT(GoalsCsv("proactive", 0, *r, 1),
              ::testing::HasSubstr("proactive,0,sample-wp8,127,refused: no room for sample-wp8,0,\n"));
}

TEST(MissionSim, ReactionRoundsApplyEndsBetweenTicksAtTheirTime) {
  SimOptions o;
  o.random_goals = 0;
  o.tick_period = 4;  // the first leg ends at 15, between the ticks at 12 and 16
  auto late = RunMission(o, "proactive", 0, nullptr);
  o.reaction_rounds = true;
  auto on_time = RunMission(o, "proactive", 0, nullptr);
  ASSERT_TRUE(late.ok() && on_time.ok());
  EXPECT_EQ(late->reactions, 0);
  EXPECT_GT(late->makespan, 76);  // each leg waits for the next tick
  EXPECT_GT(on_time->reactions, 0);
  EXPECT_EQ(on_time->makespan, 76);
  EXPECT_EQ(on_time->errors, 0);
  EXPECT_EQ(on_time->ticks, late->ticks);  // reaction rounds are not ticks
}

}  // namespace
}  // namespace sextant::executive::sim
