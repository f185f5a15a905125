// The mission simulator on the battery mission (examples/auv-battery/mission-12h.pddl with its
// configuration's reserve and safety goal; "sample Vent1" arriving at 11:30): the vehicle keeps
// its true battery, drains it at every start and end with the consumption it draws, and reports
// the level with every end to the replanner, as a sextantd bridge does. What
// bench/executive/battery_missions.sh measures on 500 missions per policy, on a few.

#include <string>
#include <vector>

#include "executive/sim/mission_sim.h"
#include "executive/sim/pddl_mission.h"
#include "gtest/gtest.h"

namespace sextant::executive::sim {
namespace {

const std::string kBattery = std::string(SEXTANT_EXAMPLES_DIR) + "/auv-battery/";

ConsumptionRule Rule(const std::string& action, const std::string& fluent, double min,
                     double max);

// `declared`: the mission's contingent_consumption, planned with (the plan counts the most).
SimOptions BatteryScenario(int32_t missions, const std::vector<ConsumptionRule>& declared = {}) {
  planner::ResourceRule battery;
  battery.where = "test";
  battery.fluent = "(battery auv1)";
  battery.unit = "Wh";
  battery.has_reserve = true;
  battery.reserve = 200;
  auto planned = PlanPddlMission(kBattery + "domain.pddl", kBattery + "mission-12h.pddl", {},
                                 {battery}, {"(at auv1 surface)"}, declared);
  EXPECT_TRUE(planned.ok()) << planned.status();
  if (!planned.ok()) return SimOptions{};
  SimOptions o = PaperScenario(*std::move(planned), missions, /*reaction_rounds=*/true);
  o.report_level = ReplanLevelReporter();
  o.consumption_rules = declared;
  return o;
}

ConsumptionRule Rule(const std::string& action, const std::string& fluent, double min,
                     double max) {
  ConsumptionRule r;
  r.where = "test";
  r.action = action;
  r.fluent = fluent;
  r.min_percent = min;
  r.max_percent = max;
  return r;
}

TEST(BatterySim, ConsumptionRules) {
  auto r = ParseConsumptionRule("go:90:120");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->action, "go");
  EXPECT_EQ(r->fluent, "");
  EXPECT_EQ(r->max_percent, 120);
  r = ParseConsumptionRule("go:(battery auv1):95:110");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->fluent, "(battery auv1)");
  EXPECT_EQ(r->min_percent, 95);
  for (const char* bad : {"go:90", "go:90:95", "go:0:120", ":90:120", "go:a:b", "go:90:2000"}) {
    auto x = ParseConsumptionRule(bad);
    EXPECT_FALSE(x.ok()) << bad;
    EXPECT_NE(x.status().message().find(bad), std::string_view::npos) << x.status();
  }
  const std::vector<ConsumptionRule> rules = {Rule("*", "", 95, 105), Rule("go", "", 90, 120),
                                              Rule("go", "(battery auv1)", 80, 150)};
  // The most specific rule: the schema and the fluent, then the schema, then "*".
  EXPECT_DOUBLE_EQ(DrawConsumptionFactor(rules, "go", "(battery auv1)", -10,
                                         Durations::kAdversarial, 0, 0.5),
                   1.5);
  EXPECT_DOUBLE_EQ(
      DrawConsumptionFactor(rules, "go", "(tank auv1)", -10, Durations::kAdversarial, 0, 0.5),
      1.2);
  EXPECT_DOUBLE_EQ(DrawConsumptionFactor(rules, "sample", "(battery auv1)", -10,
                                         Durations::kUniform, 0, 0.5),
                   1.0);
  // The rules bound consumption only: a gain is drawn within the spread, its worst case the
  // least given back; exact is the domain's.
  EXPECT_DOUBLE_EQ(
      DrawConsumptionFactor(rules, "go", "(tank auv1)", 10, Durations::kAdversarial, 0, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(
      DrawConsumptionFactor(rules, "go", "(tank auv1)", 10, Durations::kAdversarial, 0.2, 0.5),
      0.8);
  EXPECT_DOUBLE_EQ(
      DrawConsumptionFactor(rules, "go", "(tank auv1)", -10, Durations::kExact, 0, 0.99), 1.0);
  // No rule: the spread.
  EXPECT_DOUBLE_EQ(
      DrawConsumptionFactor({}, "go", "(tank auv1)", -10, Durations::kUniform, 0.1, 0.0), 0.9);
}

TEST(BatterySim, ExactConsumptionIsWhatThePlanSays) {
  SimOptions o = BatteryScenario(2);
  auto s = RunSimulation(o, {"paper", "proactive"}, ReplanGoalInserter());
  ASSERT_TRUE(s.ok()) << s.status();
  for (const PolicySummary& p : *s) {
    SCOPED_TRACE(p.policy);
    EXPECT_TRUE(p.resources);
    EXPECT_EQ(p.goals_total, 6);
    EXPECT_GT(p.level_reports, 0);
    EXPECT_EQ(p.level_report_failures, 0);
    EXPECT_EQ(p.ran_out, 0);
    EXPECT_EQ(p.goals_failed_for_resources, 0);
    EXPECT_EQ(p.goals_lost_vs_proactive, 0);
    EXPECT_EQ(p.errors, 0);
  }
  // paper waits at Vent2 and samples Vent1 on the way back: 1600 Wh - 1294 (Vent2 and back) -
  // 44 (Vent1) = 262 Wh, 62 above the reserve.
  EXPECT_EQ((*s)[0].goals_achieved, 6);
  EXPECT_NEAR((*s)[0].lowest_margin, 62, 1e-6);
  // proactive is on its way home at 11:30: going back for Vent1 (600 Wh more) is refused for
  // the battery, with it in the reason; it ends on 306 Wh.
  EXPECT_EQ((*s)[1].goals_achieved, 4);
  EXPECT_EQ((*s)[1].goals_refused_for_resources, 2);
  EXPECT_NEAR((*s)[1].lowest_margin, 106, 1e-6);
}

TEST(BatterySim, HungryTransitsFailGoalsForTheBatteryAndTheVehicleStillComesHome) {
  // Every transit draws 115% of what the domain says (the plan does not know it): the levels
  // the vehicle reports show the plan it cannot pay for Vent1 above the reserve: the goal is
  // refused (or failed) with the battery in its reason, and the safety goal brings the vehicle
  // home, on the reserve (released for it: not a run-out).
  SimOptions o = BatteryScenario(1);
  o.consumption = Durations::kAdversarial;
  o.consumption_rules = {Rule("go", "", 100, 115)};
  auto r = RunMission(o, "paper", 0, ReplanGoalInserter());
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_GT(r->level_reports, 0);
  EXPECT_GT(r->goals_failed_for_resources + r->goals_refused_for_resources, 0);
  bool home = false;
  for (const GoalRecord& g : r->goals) {
    if (g.name == "(at auv1 surface)") home = g.achieved;
    if (g.for_resources) {
      EXPECT_TRUE(g.reason.find("(battery auv1)") != std::string::npos ||
                  g.admission.find("(battery auv1)") != std::string::npos)
          << g.name << ": " << g.reason << " / " << g.admission;
    }
  }
  EXPECT_TRUE(home);
  EXPECT_FALSE(r->below_zero);
  EXPECT_FALSE(r->ran_out);
  EXPECT_LT(r->lowest_margin, 0);
}

TEST(BatterySim, WithoutLevelReportsThePlanSpendsTheReserve) {
  // The same hungry transits, the levels not reported: the plan keeps its predictions, admits
  // and pursues every goal, and the true battery falls below the reserve: the mission ran out.
  SimOptions o = BatteryScenario(1);
  o.consumption = Durations::kAdversarial;
  o.consumption_rules = {Rule("go", "", 100, 115)};
  o.report_level = nullptr;
  auto r = RunMission(o, "paper", 0, ReplanGoalInserter());
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->level_reports, 0);
  EXPECT_EQ(r->goals_failed_for_resources, 0);
  EXPECT_TRUE(r->ran_out);
  EXPECT_LT(r->lowest_margin, 0);
}

TEST(BatterySim, DeclaredBoundsAreNeverRunOutOf) {
  // The mission declares that a transit draws 90-105% of its energy and a sample 90-130%; the
  // plan counts the most, the vehicle draws anywhere in the bounds or always the most: it never
  // runs out, and the levels it reports above the plan's count need no repair.
  const std::vector<ConsumptionRule> declared = {Rule("go", "", 90, 105),
                                                 Rule("sample", "", 90, 130)};
  for (Durations draws : {Durations::kUniform, Durations::kAdversarial}) {
    SCOPED_TRACE(DurationsName(draws));
    SimOptions o = BatteryScenario(3, declared);
    o.consumption = draws;
    auto s = RunSimulation(o, {"paper", "proactive", "deferred"}, ReplanGoalInserter());
    ASSERT_TRUE(s.ok()) << s.status();
    for (const PolicySummary& p : *s) {
      SCOPED_TRACE(p.policy);
      EXPECT_EQ(p.ran_out, 0);
      EXPECT_EQ(p.below_zero, 0);
      EXPECT_GE(p.lowest_margin, 0);
      EXPECT_EQ(p.goals_failed_for_resources, 0);
      EXPECT_EQ(p.goals_lost_vs_proactive, 0);
      EXPECT_GT(p.level_reports, 0);
      EXPECT_EQ(p.errors, 0);
    }
  }
}

}  // namespace
}  // namespace sextant::executive::sim
