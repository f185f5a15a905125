// Step failures reach the replanner (issue 5): the plan follows, the causal links the failed
// step supported are broken and the rest is repaired, and the goals that can no longer be met
// are reported FAILED with why; each change is a new plan version, published. Also: an overdue
// timepoint is published once, not every tick, and a goal edit's decisions come with its plan.
// A step that ends at a time its duration does not allow (later or earlier than planned) goes
// the same way; and the replanner's repairs after observations run under the mission's edit
// budget (MissionLimits::edit_max_expansions), as goal edits do.

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

using ::testing::HasSubstr;

constexpr char kFirstTransit[] = "(go auv1 ship waypoint1)";

const v1::GoalInfo* GoalOf(const v1::PlanInfo& plan, const std::string& literal) {
  for (const v1::GoalInfo& g : plan.goals()) {
    if (g.literal() == literal) return &g;
  }
  ADD_FAILURE() << "no goal " << literal;
  return nullptr;
}

// The active action steps with this label.
std::vector<v1::StepInfo> Steps(const v1::PlanInfo& plan, const std::string& label) {
  std::vector<v1::StepInfo> out;
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.kind() == v1::ACTION && s.label() == label) out.push_back(s);
  }
  return out;
}

v1::Observation Failed(int32_t step, int64_t at) {
  v1::Observation o;
  o.set_kind(v1::OBSERVED_FAILED);
  o.set_step(step);
  *o.mutable_at() = Ms(at);
  return o;
}

v1::Observation Ended(int32_t step, int64_t at) {
  v1::Observation o = Failed(step, at);
  o.set_kind(v1::OBSERVED_ENDED);
  return o;
}

const v1::StepInfo* StepById(const v1::PlanInfo& plan, int32_t id) {
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.id() == id) return &s;
  }
  ADD_FAILURE() << "no step " << id;
  return nullptr;
}

class StepFailure : public ::testing::Test {
 protected:
  void Make(bool proactive, const MissionLimits& limits = {}) {
    absl::StatusOr<std::unique_ptr<TestMission>> m = MakeMission(Experiment(proactive), limits);
    ASSERT_TRUE(m.ok()) << m.status();
    m_ = std::move(*m);
  }
  absl::Status Report(const std::vector<v1::Observation>& observations) {
    v1::ReportObservationRequest r;
    for (const v1::Observation& o : observations) *r.add_observations() = o;
    return (*m_)->Observe(r).status();
  }
  // The events published since `from` (an index into m_->events).
  std::vector<v1::MissionEvent> Since(size_t from) const {
    return {m_->events.begin() + static_cast<std::ptrdiff_t>(from), m_->events.end()};
  }
  std::unique_ptr<TestMission> m_;
};

// The proactive mission dispatches the transit from the ship at once. It fails 5 s in: the
// vehicle has left the ship (the start's effect) but is nowhere (the end's effect never comes),
// so no repair can meet any goal any more: each is FAILED with the failure as its reason.
TEST_F(StepFailure, ATransitThatFailsFailsTheGoalsThatNeededIt) {
  Make(/*proactive=*/true);
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const std::vector<v1::StepInfo> transit = Steps(before, kFirstTransit);
  ASSERT_EQ(transit.size(), 1u);
  ASSERT_TRUE(transit[0].has_started_at());
  const size_t mark = m_->events.size();

  ASSERT_TRUE(Report({Failed(transit[0].id(), 5 * kSecond)}).ok());

  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version() + 1);
  bool step_failed = false;
  for (const v1::StepInfo& s : after.steps()) {
    if (s.id() == transit[0].id()) step_failed = s.status() == v1::STEP_FAILED;
  }
  EXPECT_TRUE(step_failed);
  ASSERT_NE(GoalOf(after, "(sampled waypoint10)"), nullptr);
  ASSERT_NE(GoalOf(after, "(recovered auv1)"), nullptr);
  for (const v1::GoalInfo& goal : after.goals()) {
    const v1::GoalInfo* g = &goal;
    EXPECT_EQ(g->status(), v1::FAILED) << g->literal();
    EXPECT_THAT(g->reason(), HasSubstr(std::string(kFirstTransit) + " failed at +0:00:05;"));
  }
  // Published: the new version with its cause, and each goal's failure.
  bool plan_event = false;
  int goal_events = 0;
  for (const v1::MissionEvent& e : Since(mark)) {
    if (e.has_plan_changed()) {
      plan_event = true;
      EXPECT_EQ(e.plan_changed().version(), after.version());
      EXPECT_THAT(e.plan_changed().cause(), HasSubstr("failed at +0:00:05: repaired"));
    }
    goal_events += e.has_goal_status() && e.goal_status().goal().status() == v1::FAILED;
    // The failure went through the replanner: nothing was refused.
    EXPECT_FALSE(e.has_observation() && !e.observation().ok()) << e.observation().error();
  }
  EXPECT_TRUE(plan_event);
  EXPECT_EQ(goal_events, after.goals_size());
}

// The vehicle reports that the transit failed and that it is back at the ship: the repair
// plans the mission again from the ship (a new transit step), and every goal is still met.
TEST_F(StepFailure, ATransitThatFailsIsReplacedByAnotherWhenTheVehicleIsStillReachable) {
  Make(/*proactive=*/true);
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const std::vector<v1::StepInfo> transit = Steps(before, kFirstTransit);
  ASSERT_EQ(transit.size(), 1u);

  v1::Observation back;
  back.set_kind(v1::OBSERVED_FACT);
  back.set_fact("(at auv1 ship)");
  *back.mutable_at() = Ms(5 * kSecond);
  ASSERT_TRUE(Report({back, Failed(transit[0].id(), 5 * kSecond)}).ok());

  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version() + 2);  // the fact, then the failure
  const std::vector<v1::StepInfo> transits = Steps(after, kFirstTransit);
  ASSERT_EQ(transits.size(), 2u);
  std::vector<int32_t> failed, others;
  for (const v1::StepInfo& s : transits) {
    (s.status() == v1::STEP_FAILED ? failed : others).push_back(s.id());
  }
  EXPECT_THAT(failed, ::testing::ElementsAre(transit[0].id()));
  ASSERT_EQ(others.size(), 1u);
  for (const v1::GoalInfo& g : after.goals()) {
    EXPECT_EQ(g.status(), v1::ADMITTED) << g.literal() << ": " << g.reason();
  }
  // The new transit serves the proactive sample: it is dispatched at once, at now.
  bool dispatched = false;
  for (const v1::MissionEvent& e : m_->events) {
    dispatched |= e.has_decision() && e.decision().step() == others[0] &&
                  e.decision().action() == v1::DISPATCH && Ms(e.now()) == 5 * kSecond;
  }
  EXPECT_TRUE(dispatched);
}

// A start and a failure of the same step in one request, both stamped between two ticks
// (everything deferred: the executive had not started the step): the round applies the start
// first (the executive decides on it), then gives the failure to the replanner, which must see
// the start in its plan.
TEST_F(StepFailure, AStartAndAFailureInOneRoundAreAppliedInOrder) {
  Make(/*proactive=*/false);
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const std::vector<v1::StepInfo> transit = Steps(before, kFirstTransit);
  ASSERT_EQ(transit.size(), 1u);
  ASSERT_FALSE(transit[0].has_started_at());
  v1::Observation started;
  started.set_kind(v1::OBSERVED_STARTED);
  started.set_step(transit[0].id());
  *started.mutable_at() = Ms(5 * kSecond + 200);
  const size_t mark = m_->events.size();
  ASSERT_TRUE(Report({started, Failed(transit[0].id(), 5 * kSecond + 700)}).ok());
  EXPECT_EQ((*m_)->pending_observations(), 2u);  // both ahead of the clock
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());
  for (const v1::MissionEvent& e : Since(mark)) {
    EXPECT_FALSE(e.has_observation() && !e.observation().ok()) << e.observation().error();
  }
  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version() + 1);
  for (const v1::StepInfo& s : after.steps()) {
    if (s.id() != transit[0].id()) continue;
    EXPECT_EQ(s.status(), v1::STEP_FAILED);
    EXPECT_EQ(Ms(s.started_at()), 5 * kSecond + 200);
  }
  const v1::GoalInfo* sample = GoalOf(after, "(sampled waypoint10)");
  ASSERT_NE(sample, nullptr);
  EXPECT_EQ(sample->status(), v1::FAILED);
  EXPECT_THAT(sample->reason(), HasSubstr(std::string(kFirstTransit) + " failed at"));
}

// The transit from the ship (15 s, its end observed, never reported) is overdue from 15 s on.
// A minute of ticks publishes one OVERDUE for it, not one per tick.
TEST_F(StepFailure, AnOverdueEndIsPublishedOnce) {
  Make(/*proactive=*/true);
  const int32_t step = Steps(m_->Plan(), kFirstTransit).at(0).id();
  ASSERT_TRUE((*m_)->AdvanceBy(60 * kSecond).ok());
  int overdue = 0;
  for (const v1::MissionEvent& e : m_->events) {
    if (!e.has_overdue()) continue;
    EXPECT_EQ(e.overdue().step(), step) << e.overdue().label();
    ++overdue;
  }
  EXPECT_EQ(overdue, 1);
  // Nor later: still overdue, still not news.
  const size_t mark = m_->events.size();
  ASSERT_TRUE((*m_)->AdvanceBy(30 * kSecond).ok());
  for (const v1::MissionEvent& e : Since(mark)) {
    EXPECT_FALSE(e.has_overdue()) << e.overdue().label();
  }
}

// A goal edit runs a decision round at once: changing the deferred sample to EARLIEST_START
// dispatches the first transit at the mission's now, right after the new plan's event (not at
// the next tick).
TEST_F(StepFailure, AGoalEditsDecisionsComeWithItsPlan) {
  Make(/*proactive=*/false);
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const int32_t step = Steps(before, kFirstTransit).at(0).id();
  const v1::GoalInfo* sample = GoalOf(before, "(sampled waypoint10)");
  ASSERT_NE(sample, nullptr);
  v1::ChangeGoalRequest r;
  r.set_goal_id(sample->id());
  r.set_policy(v1::EARLIEST_START);
  r.set_priority(sample->priority());
  const size_t mark = m_->events.size();
  v1::ChangeGoalResponse response;
  const absl::Status changed = (*m_)->ChangeGoal(r, &response);
  ASSERT_TRUE(changed.ok()) << changed;
  bool plan_event = false, dispatched = false;
  for (const v1::MissionEvent& e : Since(mark)) {
    EXPECT_EQ(Ms(e.now()), 5 * kSecond);
    plan_event |= e.has_plan_changed();
    dispatched |= plan_event && e.has_decision() && e.decision().step() == step &&
                  e.decision().action() == v1::DISPATCH;
  }
  EXPECT_TRUE(plan_event);
  EXPECT_TRUE(dispatched);
  EXPECT_TRUE(Steps(m_->Plan(), kFirstTransit).at(0).has_started_at());
}

// The transit from the ship (15 s, dispatched at 0) ends half as long again as planned, at
// 22.5 s (overdue since 15 s). The report is the truth, not an error: the step is recorded
// ended then, the rest of the plan is repaired (a new version, its cause said), and each goal
// is either still met or FAILED with why.
TEST_F(StepFailure, AnEndHalfAgainLaterThanPlannedIsRepairedNotRefused) {
  Make(/*proactive=*/true);
  ASSERT_TRUE((*m_)->AdvanceBy(22 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const std::vector<v1::StepInfo> transit = Steps(before, kFirstTransit);
  ASSERT_EQ(transit.size(), 1u);
  ASSERT_EQ(Ms(transit[0].started_at()), 0);
  ASSERT_EQ(Ms(transit[0].min_duration()), 15 * kSecond);
  ASSERT_EQ(Ms(transit[0].max_duration()), 15 * kSecond);
  const size_t mark = m_->events.size();

  ASSERT_TRUE(Report({Ended(transit[0].id(), 22 * kSecond + 500)}).ok());
  EXPECT_EQ((*m_)->pending_observations(), 1u);  // half a tick ahead of the clock
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());

  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version() + 1);
  const v1::StepInfo* ended = StepById(after, transit[0].id());
  ASSERT_NE(ended, nullptr);
  EXPECT_EQ(ended->status(), v1::FINISHED);
  EXPECT_EQ(Ms(ended->ended_at()), 22 * kSecond + 500);
  for (const v1::GoalInfo& g : after.goals()) {
    if (g.status() == v1::FAILED) {
      EXPECT_THAT(g.reason(), HasSubstr("ended at")) << g.literal();
    } else {
      EXPECT_EQ(g.status(), v1::ADMITTED) << g.literal() << ": " << g.reason();
    }
  }
  bool plan_event = false;
  for (const v1::MissionEvent& e : Since(mark)) {
    if (e.has_plan_changed()) {
      plan_event = true;
      EXPECT_EQ(e.plan_changed().version(), after.version());
      EXPECT_THAT(e.plan_changed().cause(),
                  HasSubstr("ended at +0:00:22.5 after 22.5s instead of 15s: "));
      EXPECT_EQ(Ms(e.now()), 22 * kSecond + 500);
    }
    EXPECT_FALSE(e.has_observation() && !e.observation().ok()) << e.observation().error();
  }
  EXPECT_TRUE(plan_event);
  // The repaired plan goes on: nothing waits on the ended transit any more.
  const size_t later = m_->events.size();
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  for (const v1::MissionEvent& e : Since(later)) {
    EXPECT_FALSE(e.has_overdue() && e.overdue().step() == transit[0].id());
  }
}

// The same transit ends early, after 10 s of its 15: recorded ended at 10 s, plan repaired.
TEST_F(StepFailure, AnEarlyEndIsRecordedAndThePlanFollows) {
  Make(/*proactive=*/true);
  ASSERT_TRUE((*m_)->AdvanceBy(10 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const int32_t step = Steps(before, kFirstTransit).at(0).id();
  const size_t mark = m_->events.size();
  ASSERT_TRUE(Report({Ended(step, 10 * kSecond)}).ok());
  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version() + 1);
  const v1::StepInfo* ended = StepById(after, step);
  ASSERT_NE(ended, nullptr);
  EXPECT_EQ(Ms(ended->ended_at()), 10 * kSecond);
  bool plan_event = false;
  for (const v1::MissionEvent& e : Since(mark)) {
    plan_event |= e.has_plan_changed() &&
                  e.plan_changed().cause().find("ended at +0:00:10 after 10s instead of 15s") !=
                      std::string::npos;
    EXPECT_FALSE(e.has_observation() && !e.observation().ok()) << e.observation().error();
  }
  EXPECT_TRUE(plan_event);
  for (const v1::GoalInfo& g : after.goals()) {
    EXPECT_NE(g.status(), v1::FAILED) << g.literal() << ": " << g.reason();
  }
}

// An end on time keeps the fast path: the executive takes it, no new plan version.
TEST_F(StepFailure, AnEndOnTimeNeedsNoNewPlan) {
  Make(/*proactive=*/true);
  ASSERT_TRUE((*m_)->AdvanceBy(15 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const int32_t step = Steps(before, kFirstTransit).at(0).id();
  const size_t mark = m_->events.size();
  ASSERT_TRUE(Report({Ended(step, 15 * kSecond)}).ok());
  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version());
  EXPECT_EQ(Ms(StepById(after, step)->ended_at()), 15 * kSecond);
  for (const v1::MissionEvent& e : Since(mark)) {
    EXPECT_FALSE(e.has_plan_changed()) << e.plan_changed().cause();
    EXPECT_FALSE(e.has_observation() && !e.observation().ok()) << e.observation().error();
  }
}

// A start and a late end of the same deferred step in one request, both between two ticks:
// the start goes to the executive first, then the end (3 s for a 15 s transit) to the
// replanner, which sees the start in its plan.
TEST_F(StepFailure, AStartAndAnEarlyEndInOneRoundAreAppliedInOrder) {
  Make(/*proactive=*/false);
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  const v1::PlanInfo before = m_->Plan();
  const int32_t step = Steps(before, kFirstTransit).at(0).id();
  ASSERT_FALSE(StepById(before, step)->has_started_at());
  v1::Observation started = Ended(step, 5 * kSecond + 200);
  started.set_kind(v1::OBSERVED_STARTED);
  const size_t mark = m_->events.size();
  ASSERT_TRUE(Report({started, Ended(step, 5 * kSecond + 700)}).ok());
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());
  for (const v1::MissionEvent& e : Since(mark)) {
    EXPECT_FALSE(e.has_observation() && !e.observation().ok()) << e.observation().error();
  }
  const v1::PlanInfo after = m_->Plan();
  EXPECT_EQ(after.version(), before.version() + 1);
  const v1::StepInfo* s = StepById(after, step);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(Ms(s->started_at()), 5 * kSecond + 200);
  EXPECT_EQ(Ms(s->ended_at()), 5 * kSecond + 700);
}

// A request with a late end and a bad observation (the end of a step that never started) is
// refused whole: nothing queued, nothing replanned, nothing published.
TEST_F(StepFailure, ALateEndInABadRequestChangesNothing) {
  Make(/*proactive=*/true);
  ASSERT_TRUE((*m_)->AdvanceBy(22 * kSecond).ok());
  const v1::PlanInfo plan = m_->Plan();
  const int32_t step = Steps(plan, kFirstTransit).at(0).id();
  int32_t unstarted = -1;
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.kind() == v1::ACTION && !s.has_started_at() && unstarted < 0) unstarted = s.id();
  }
  ASSERT_GE(unstarted, 0);
  const std::string fingerprint = m_->Fingerprint();
  const absl::Status st = Report({Ended(step, 22 * kSecond), Ended(unstarted, 22 * kSecond)});
  EXPECT_EQ(st.code(), absl::StatusCode::kFailedPrecondition) << st;
  EXPECT_THAT(std::string(st.message()), HasSubstr("observations[1]"));
  EXPECT_EQ(m_->Fingerprint(), fingerprint);
}

// The replanner's repairs after observations run under the mission's node budget: the failed
// transit with the vehicle back at the ship (replanned from there with the default budget,
// above) cannot be replanned in one expansion, so with edit_max_expansions = 1 the sample,
// which needs a new transit, fails.
TEST_F(StepFailure, RepairsAfterObservationsRunUnderTheMissionsEditBudget) {
  MissionLimits tiny;
  tiny.edit_max_expansions = 1;
  for (const bool small : {false, true}) {
    SCOPED_TRACE(small ? "edit_max_expansions 1" : "default limits");
    Make(/*proactive=*/true, small ? tiny : MissionLimits{});
    ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
    const int32_t step = Steps(m_->Plan(), kFirstTransit).at(0).id();
    v1::Observation back;
    back.set_kind(v1::OBSERVED_FACT);
    back.set_fact("(at auv1 ship)");
    *back.mutable_at() = Ms(5 * kSecond);
    ASSERT_TRUE(Report({back, Failed(step, 5 * kSecond)}).ok());
    const v1::PlanInfo after = m_->Plan();
    // The sample needs a new transit (a search); being back at the ship needs none.
    EXPECT_EQ(Steps(after, kFirstTransit).size(), small ? 1u : 2u);
    const v1::GoalInfo* sample = GoalOf(after, "(sampled waypoint10)");
    ASSERT_NE(sample, nullptr);
    EXPECT_EQ(sample->status(), small ? v1::FAILED : v1::ADMITTED) << sample->reason();
    if (small) {
      EXPECT_THAT(sample->reason(), HasSubstr("no repair can meet it"));
      continue;
    }
    for (const v1::GoalInfo& g : after.goals()) {
      EXPECT_EQ(g.status(), v1::ADMITTED) << g.literal() << ": " << g.reason();
    }
  }
}

}  // namespace
}  // namespace sextant::server::hostile
