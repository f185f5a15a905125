// Fact observations reach the replanner: the plan follows what the vehicle saw, a broken causal
// link is repaired, a goal that can no longer be met is reported failed with why, and each
// change is a new plan version, published.

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

using ::testing::HasSubstr;


class HostileFacts : public ::testing::Test {
 protected:
  void SetUp() override {
    // Everything deferred: nothing has started at 0, the whole plan is still to come.
    absl::StatusOr<std::unique_ptr<TestMission>> m = MakeMission(Experiment(/*proactive=*/false));
    ASSERT_TRUE(m.ok()) << m.status();
    m_ = std::move(*m);
    // 5 s in: still nothing started (the first transit's latest start is much later).
    ASSERT_TRUE((*m_)->AdvanceBy(kNow).ok());
  }
  static constexpr int64_t kNow = 5 * kSecond;

  absl::Status See(const std::string& fact, int64_t at) {
    v1::ReportObservationRequest r;
    v1::Observation* o = r.add_observations();
    o->set_kind(v1::OBSERVED_FACT);
    o->set_fact(fact);
    *o->mutable_at() = Ms(at);
    absl::StatusOr<int> n = (*m_)->Observe(r);
    return n.status();
  }

  // Labels of the active action steps.
  std::vector<std::string> Actions() {
    std::vector<std::string> out;
    const v1::PlanInfo plan = m_->Plan();
    for (const v1::StepInfo& s : plan.steps()) {
      if (s.kind() == v1::ACTION) out.push_back(s.label());
    }
    return out;
  }

  const v1::GoalInfo& GoalOf(const v1::PlanInfo& plan, const std::string& literal) {
    for (const v1::GoalInfo& g : plan.goals()) {
      if (g.literal() == literal) return g;
    }
    ADD_FAILURE() << "no goal " << literal;
    return plan.goals(0);
  }

  // The last plan_changed event's cause.
  std::string LastPlanCause() const {
    for (auto it = m_->events.rbegin(); it != m_->events.rend(); ++it) {
      if (it->has_plan_changed()) return it->plan_changed().cause();
    }
    return "";
  }

  std::unique_ptr<TestMission> m_;
};

TEST_F(HostileFacts, ABrokenCausalLinkIsRepairedFromWhatWasSeen) {
  const int64_t version = m_->Plan().version();
  EXPECT_THAT(Actions(), ::testing::Contains("(go auv1 ship waypoint1)"));
  // The vehicle finds itself at Waypoint9, not at the ship: the transit from the ship has lost
  // its condition; the repaired plan starts from Waypoint9.
  ASSERT_TRUE(See("(at auv1 waypoint9)", kNow).ok());
  EXPECT_EQ(m_->Plan().version(), version + 1);
  ASSERT_TRUE(See("(not (at auv1 ship))", kNow).ok());
  const v1::PlanInfo plan = m_->Plan();
  EXPECT_EQ(plan.version(), version + 2);
  EXPECT_THAT(LastPlanCause(), HasSubstr("(not (at auv1 ship)) observed at +0:00:05: repaired"));
  EXPECT_THAT(Actions(), ::testing::Not(::testing::Contains("(go auv1 ship waypoint1)")));
  EXPECT_THAT(Actions(), ::testing::Contains("(go auv1 waypoint9 waypoint10)"));
  for (const v1::GoalInfo& g : plan.goals()) EXPECT_EQ(g.status(), v1::ADMITTED) << g.literal();
  EXPECT_EQ((*m_)->observed_facts().size(), 2u);
  // Later edits plan from the observed state: a new goal is admitted from Waypoint9.
  v1::AddGoalRequest r;
  r.set_literal("(sampled waypoint8)");
  v1::AddGoalResponse response;
  ASSERT_TRUE((*m_)->AddGoal(r, &response).ok());
  EXPECT_EQ(response.goal().status(), v1::ADMITTED);
  EXPECT_THAT(Actions(), ::testing::Not(::testing::Contains("(go auv1 ship waypoint1)")));
}

TEST_F(HostileFacts, AGoalThatCanNoLongerBeMetIsFailedWithWhy) {
  // The mission closes early: no more transits, so no sample; the vehicle is still at the
  // ship, so it can still be recovered there.
  ASSERT_TRUE(See("(not (mission-open))", kNow).ok());
  const v1::PlanInfo plan = m_->Plan();
  const v1::GoalInfo& sample = GoalOf(plan, "(sampled waypoint10)");
  EXPECT_EQ(sample.status(), v1::FAILED);
  EXPECT_THAT(sample.reason(), HasSubstr("(mission-open) observed false"));
  EXPECT_EQ(GoalOf(plan, "(recovered auv1)").status(), v1::ADMITTED);
  bool published = false;
  for (const v1::MissionEvent& e : m_->events) {
    published |= e.has_goal_status() && e.goal_status().goal().status() == v1::FAILED &&
                 e.goal_status().goal().literal() == "(sampled waypoint10)";
  }
  EXPECT_TRUE(published);
  EXPECT_THAT(Actions(), ::testing::Not(::testing::Contains("(go auv1 ship waypoint1)")));
}

TEST_F(HostileFacts, AFactReportedAheadWaitsForItsTime) {
  const int64_t version = m_->Plan().version();
  ASSERT_TRUE(See("(not (at auv1 ship))", kNow + kSecond).ok());
  EXPECT_EQ(m_->Plan().version(), version);  // not yet
  EXPECT_EQ((*m_)->pending_observations(), 1u);
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());
  EXPECT_EQ((*m_)->pending_observations(), 0u);
  EXPECT_GT(m_->Plan().version(), version);
  ASSERT_EQ((*m_)->observed_facts().size(), 1u);
  EXPECT_EQ((*m_)->observed_facts()[0].time, kNow + kSecond);
  EXPECT_FALSE((*m_)->observed_facts()[0].value);
}

TEST_F(HostileFacts, TheLastObservationOfAFactIsKept) {
  ASSERT_TRUE(See("(at auv1 waypoint9)", kNow).ok());
  ASSERT_TRUE(See("(not (at auv1 waypoint9))", kNow).ok());
  ASSERT_EQ((*m_)->observed_facts().size(), 1u);
  EXPECT_FALSE((*m_)->observed_facts()[0].value);
  // The plan is the original one again (from the ship): nothing needed a repair.
  EXPECT_THAT(Actions(), ::testing::Contains("(go auv1 ship waypoint1)"));
}

}  // namespace
}  // namespace sextant::server::hostile
