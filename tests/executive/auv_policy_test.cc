// The paper's behaviours on its AUV plans, under each policy search, through the executive.

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/executive/auv_fixtures.h"
#include "tests/executive/test_mission.h"

namespace sextant::executive::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Fig. 1b under the paper's search: proactive toward sample Vent2, the return deferred to its
// latest start.
TEST(AuvInitialPlan, PaperDispatchesTowardSampleEarlyAndDefersTheReturn) {
  AuvPlan f = InitialPlan();
  TestMission m(f.plan, "paper");
  m.RunUntil(kMissionEnd);
  EXPECT_TRUE(m.errors().empty());
  EXPECT_EQ(m.StartTime(f.go_s_v1), 0);
  EXPECT_EQ(m.StartTime(f.go_v1_v2), 60);
  EXPECT_EQ(m.StartTime(f.sample_v2), 70);
  EXPECT_EQ(m.EndTime(f.sample_v2), 191);
  // Latest start of the return: 20:00 - 70 min = 18:50.
  EXPECT_EQ(m.StartTime(f.go_v2_v1), kMissionEnd - kVent1Vent2 - kSurfaceVent1);
  EXPECT_EQ(m.StartTime(f.go_v1_s), kMissionEnd - kSurfaceVent1);
  EXPECT_EQ(m.EndTime(f.go_v1_s), kMissionEnd);
  EXPECT_EQ(m.exec().plan().goals[f.sample_vent2].status, planner::GoalStatus::kAchieved);
  EXPECT_EQ(m.exec().plan().goals[f.at_surface].status, planner::GoalStatus::kAchieved);

  // Explanations: the first go names the goal and the causal path to it.
  const std::vector<Decision> first = m.About(f.go_s_v1);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].action, DecisionAction::kDispatch);
  EXPECT_EQ(first[0].reason, DecisionReason::kProactive);
  EXPECT_EQ(first[0].policy.policy, Policy::kEarliestStart);
  EXPECT_EQ(first[0].policy.goal, f.sample_vent2);
  EXPECT_EQ(first[0].policy.distance, 3);
  const StepId goal_step = m.exec().plan().goals[f.sample_vent2].step;
  EXPECT_THAT(first[0].path, ElementsAre(f.go_s_v1, f.go_v1_v2, f.sample_v2, goal_step));
  EXPECT_THAT(first[0].explanation, HasSubstr("from goal sample-vent2 via (go auv surface vent1)"));

  // The return waits, every tick from the end of sampling, explained by the operational goal,
  // and goes at its latest start.
  const std::vector<Decision> ret = m.About(f.go_v2_v1);
  ASSERT_EQ(ret.size(), static_cast<size_t>(650 - 191 + 1));
  EXPECT_EQ(ret.front().tick, 191);
  EXPECT_EQ(ret.front().action, DecisionAction::kWait);
  EXPECT_EQ(ret.front().reason, DecisionReason::kDeferred);
  EXPECT_EQ(ret.front().policy.goal, f.at_surface);
  EXPECT_THAT(ret.front().explanation, HasSubstr("wait until 650"));
  EXPECT_THAT(ret.front().explanation, HasSubstr("LATEST_START from goal at-surface"));
  EXPECT_EQ(ret.back().action, DecisionAction::kDispatch);
  EXPECT_EQ(ret.back().reason, DecisionReason::kLatestStartReached);
  EXPECT_THAT(ret.back().explanation, HasSubstr("latest start reached"));
}

TEST(AuvInitialPlan, ProactiveBaselineIsBackAt1221) {
  AuvPlan f = InitialPlan();
  TestMission m(f.plan, "proactive");
  m.RunUntil(kMissionEnd);
  EXPECT_TRUE(m.errors().empty());
  EXPECT_EQ(m.StartTime(f.go_v2_v1), 191);
  EXPECT_EQ(m.EndTime(f.go_v1_s), 261);  // 12:21
}

TEST(AuvInitialPlan, DeferredBaselineDivesAtTheLastMinute) {
  AuvPlan f = InitialPlan();
  TestMission m(f.plan, "deferred");
  m.RunUntil(kMissionEnd);
  EXPECT_TRUE(m.errors().empty());
  // Everything at its latest start: the round trip of 261 minutes ends at 20:00.
  EXPECT_EQ(m.StartTime(f.go_s_v1), kMissionEnd - 261);
  EXPECT_EQ(m.EndTime(f.go_v1_s), kMissionEnd);
}

TEST(AuvInitialPlan, CachedAndTemporalAgreeWithPaperHere) {
  // No guard: the go steps toward the sample are on a tight path, so temporal is the paper.
  for (const char* policy : {"cached", "temporal"}) {
    AuvPlan f = InitialPlan();
    TestMission m(f.plan, policy);
    m.RunUntil(kMissionEnd);
    EXPECT_TRUE(m.errors().empty()) << policy;
    EXPECT_EQ(m.StartTime(f.go_s_v1), 0) << policy;
    EXPECT_EQ(m.StartTime(f.go_v1_v2), 60) << policy;
    EXPECT_EQ(m.StartTime(f.sample_v2), 70) << policy;
    EXPECT_EQ(m.StartTime(f.go_v2_v1), 650) << policy;
    EXPECT_EQ(m.StartTime(f.go_v1_s), 660) << policy;
  }
}

// Fig. 3 then Fig. 4: sample Vent1 arrives at 11:30 and is placed after the 13:00 surfacing.
struct Fig4Run {
  AuvPlan f;
  std::unique_ptr<TestMission> m;
};

Fig4Run RunFig4(const char* policy) {
  Fig4Run r{GuardPlan(), nullptr};
  r.m = std::make_unique<TestMission>(r.f.plan, policy);
  r.m->RunUntil(kInsertTime - 1);
  r.f = InsertSampleVent1(r.f, r.m->exec().plan());
  EXPECT_TRUE(r.m->exec().ReplacePlan(r.f.plan).ok());
  r.m->RunUntil(kMissionEnd);
  EXPECT_TRUE(r.m->errors().empty()) << policy << ": " << r.m->errors().front();
  return r;
}

TEST(AuvGuardPlan, BeforeTheNewGoalTheReturnIsDeferredToTheGuard) {
  AuvPlan f = GuardPlan();
  TestMission m(f.plan, "paper");
  m.RunUntil(kInsertTime - 1);
  EXPECT_EQ(m.StartTime(f.sample_v2), 70);
  EXPECT_EQ(m.StartTime(f.go_v2_v1), -1);  // still waiting at Vent2 at 11:29
  const std::vector<Decision> w = m.About(f.go_v2_v1);
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w.back().action, DecisionAction::kWait);
  EXPECT_EQ(w.back().latest, kGuardTime - kVent1Vent2 - kSurfaceVent1);  // 11:50
}

TEST(AuvFig4, PaperMakesTheStepsTowardTheMiddaySurfacingProactive) {
  Fig4Run r = RunFig4("paper");
  const AuvPlan& f = r.f;
  TestMission& m = *r.m;
  // At 11:30 the return becomes proactive (it now leads to sample Vent1) ...
  EXPECT_EQ(m.StartTime(f.go_v2_v1), kInsertTime);
  EXPECT_EQ(m.StartTime(f.go_v1_s), kInsertTime + kVent1Vent2);
  // ... and the vehicle surfaces at 12:40, 20 minutes before the 13:00 guard (Fig. 7's caption).
  EXPECT_EQ(m.EndTime(f.go_v1_s), 280);
  const Decision d = m.About(f.go_v2_v1).back();
  EXPECT_EQ(d.reason, DecisionReason::kProactive);
  EXPECT_EQ(d.policy.goal, f.sample_vent1);
  EXPECT_THAT(d.explanation, HasSubstr("from goal sample-vent1"));
  // After the guard: to Vent1 at once, sample, then the final return deferred to 19:00.
  EXPECT_EQ(m.StartTime(f.go_s_v1_again), kGuardTime);
  EXPECT_EQ(m.StartTime(f.sample_v1), kGuardTime + kSurfaceVent1);
  EXPECT_EQ(m.EndTime(f.sample_v1), 490);
  EXPECT_EQ(m.StartTime(f.go_v1_s_final), 660);  // 19:00: 2:50 at Vent1 after sampling
  EXPECT_EQ(m.About(f.go_v1_s_final).back().reason, DecisionReason::kLatestStartReached);
  EXPECT_EQ(m.exec().plan().goals[f.sample_vent1].status, planner::GoalStatus::kAchieved);
}

TEST(AuvFig4, CachedMakesTheSameDecisionsAsPaper) {
  Fig4Run p = RunFig4("paper");
  Fig4Run c = RunFig4("cached");
  const auto& a = p.m->decisions();
  const auto& b = c.m->decisions();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].tick, b[i].tick);
    EXPECT_EQ(a[i].timepoint, b[i].timepoint);
    EXPECT_EQ(a[i].action, b[i].action);
    EXPECT_EQ(a[i].policy, b[i].policy) << i;
    EXPECT_EQ(a[i].explanation, b[i].explanation);
  }
}

TEST(AuvFig4, TemporalDefersUntilTheLatestStartThatStillMeetsTheGuard) {
  Fig4Run r = RunFig4("temporal");
  const AuvPlan& f = r.f;
  TestMission& m = *r.m;
  // The return leaves Vent2 at 11:50, the last moment that still surfaces by 13:00 ...
  EXPECT_EQ(m.StartTime(f.go_v2_v1), kGuardTime - kVent1Vent2 - kSurfaceVent1);
  EXPECT_EQ(m.EndTime(f.go_v1_s), kGuardTime);
  // ... deferred while waiting costs sample Vent1 nothing, proactive from the moment it would.
  const std::vector<Decision> ret = m.About(f.go_v2_v1);
  Decision at_1129, at_1149;
  for (const Decision& d : ret) {
    if (d.tick == kInsertTime) at_1129 = d;
    if (d.tick == 229) at_1149 = d;
  }
  EXPECT_EQ(at_1129.action, DecisionAction::kWait);
  EXPECT_EQ(at_1129.policy.source, PolicySource::kNotTight);
  EXPECT_EQ(at_1129.policy.goal, f.sample_vent1);
  EXPECT_EQ(at_1149.action, DecisionAction::kWait);
  EXPECT_EQ(ret.back().tick, 230);
  EXPECT_EQ(ret.back().action, DecisionAction::kDispatch);
  EXPECT_EQ(ret.back().policy.source, PolicySource::kTight);
  EXPECT_EQ(ret.back().policy.goal, f.sample_vent1);
  EXPECT_THAT(ret.back().explanation, HasSubstr("goal waits on it"));
  // After the guard the steps are proactive: the guard cut proactivity before it, not after.
  EXPECT_EQ(m.StartTime(f.go_s_v1_again), kGuardTime);
  const Decision after = m.About(f.go_s_v1_again).back();
  EXPECT_EQ(after.reason, DecisionReason::kProactive);
  EXPECT_EQ(after.policy.source, PolicySource::kTight);
  EXPECT_EQ(m.StartTime(f.sample_v1), kGuardTime + kSurfaceVent1);
  // The final return is still deferred to 19:00.
  EXPECT_EQ(m.StartTime(f.go_v1_s_final), 660);
  EXPECT_EQ(m.exec().plan().goals[f.sample_vent1].status, planner::GoalStatus::kAchieved);
}

TEST(AuvFig4, TemporalExplainsTheTightPath) {
  Fig4Run r = RunFig4("temporal");
  const Decision after = r.m->About(r.f.go_s_v1_again).back();
  const StepId goal_step = r.m->exec().plan().goals[r.f.sample_vent1].step;
  EXPECT_THAT(after.path, ElementsAre(r.f.go_s_v1_again, r.f.sample_v1, goal_step));
}

}  // namespace
}  // namespace sextant::executive::testing
