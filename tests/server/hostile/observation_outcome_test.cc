// What becomes of each observation a bridge reports (issue 14, defects 1-3): a resend of what
// is recorded is a duplicate, a report that reaches the server after the clock moved on is
// applied at its own time when the plan still allows it, and every acknowledged report ends in
// exactly one ObservationApplied event that names it (the report, its request id, its index).

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

class ObservationOutcomes : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<TestMission>> m = MakeMission(Experiment());
    ASSERT_TRUE(m.ok()) << m.status();
    m_ = std::move(*m);
    // Tick 0 dispatched the first transit (ship -> waypoint1, 15 s) at once.
    const v1::PlanInfo plan = m_->Plan();
    for (const v1::StepInfo& s : plan.steps()) {
      if (s.kind() == v1::ACTION && s.has_started_at()) first_ = s.id();
      if (s.label() == "(go auv1 waypoint1 waypoint2)") second_ = s.id();
    }
    ASSERT_GT(first_, 0);
    ASSERT_GT(second_, 0);
  }

  static v1::Observation Report(v1::ObservationKind kind, int step, int64_t at_ms) {
    v1::Observation o;
    o.set_kind(kind);
    o.set_step(step);
    *o.mutable_at() = Ms(at_ms);
    return o;
  }
  absl::StatusOr<int> Send(const std::vector<v1::Observation>& observations,
                           const std::string& request_id) {
    v1::ReportObservationRequest r;
    for (const v1::Observation& o : observations) *r.add_observations() = o;
    return (*m_)->Observe(r, request_id);
  }
  // The ObservationApplied events published since event index `from`.
  std::vector<v1::ObservationApplied> OutcomesSince(size_t from) const {
    std::vector<v1::ObservationApplied> out;
    for (size_t i = from; i < m_->events.size(); ++i) {
      if (m_->events[i].has_observation()) out.push_back(m_->events[i].observation());
    }
    return out;
  }
  v1::StepInfo Step(int id) {
    const v1::PlanInfo plan = m_->Plan();
    for (const v1::StepInfo& s : plan.steps()) {
      if (s.id() == id) return s;
    }
    return {};
  }

  std::unique_ptr<TestMission> m_;
  int first_ = -1, second_ = -1;
};

// Defect 1: after a reconnect a bridge resends the start it reported (or the server
// dispatched) at 0. It used to be re-stamped to the round time and refused on the stream.
TEST_F(ObservationOutcomes, AResendOfWhatIsRecordedIsADuplicateNotARefusal) {
  ASSERT_TRUE((*m_)->AdvanceBy(5 * kSecond).ok());
  const int64_t version = m_->Plan().version();
  const size_t mark = m_->events.size();
  absl::StatusOr<int> n = Send({Report(v1::OBSERVED_STARTED, first_, 0)}, "resend-1");
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_EQ(*n, 1);
  const std::vector<v1::ObservationApplied> out = OutcomesSince(mark);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].ok()) << out[0].error();
  EXPECT_TRUE(out[0].duplicate());
  EXPECT_EQ(out[0].request_id(), "resend-1");
  EXPECT_EQ(out[0].index(), 0);
  EXPECT_EQ(out[0].observation().step(), first_);
  EXPECT_EQ(Ms(out[0].observation().at()), 0);
  EXPECT_EQ(m_->Plan().version(), version);

  // The end, reported on time, then resent five seconds later: applied once, then a duplicate.
  ASSERT_TRUE((*m_)->AdvanceBy(9 * kSecond).ok());  // now 14 s
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, first_, 15 * kSecond)}, "end").ok());
  ASSERT_TRUE((*m_)->AdvanceBy(6 * kSecond).ok());  // now 20 s
  const size_t mark2 = m_->events.size();
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, first_, 15 * kSecond)}, "end-again").ok());
  const std::vector<v1::ObservationApplied> again = OutcomesSince(mark2);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_TRUE(again[0].ok()) << again[0].error();
  EXPECT_TRUE(again[0].duplicate());
  EXPECT_EQ(Ms(Step(first_).ended_at()), 15 * kSecond);
}

// Defect 2: the next transit is dispatched an epsilon after the first one's end (its `at`,
// 15.001 s, lies after the round at 15 s). The bridge reports the start at that `at` after the
// clock moved on to 16 s: it is what the server recorded, accepted with no refusal.
TEST_F(ObservationOutcomes, AStartReportedAtItsDispatchTimeAfterTheNextRoundIsAccepted) {
  ASSERT_TRUE((*m_)->AdvanceBy(14 * kSecond).ok());
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, first_, 15 * kSecond)}, "end").ok());
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());  // the round at 15 s
  const v1::StepInfo second = Step(second_);
  ASSERT_TRUE(second.has_started_at());
  const int64_t at = Ms(second.started_at());
  EXPECT_GT(at, 15 * kSecond) << "dispatched an epsilon after the end";
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());  // 16 s: the report comes after this round
  const size_t mark = m_->events.size();
  absl::StatusOr<int> n = Send({Report(v1::OBSERVED_STARTED, second_, at)}, "late-start");
  ASSERT_TRUE(n.ok()) << n.status();
  for (const v1::ObservationApplied& o : OutcomesSince(mark)) {
    EXPECT_TRUE(o.ok()) << o.error();
  }
  ASSERT_EQ(OutcomesSince(mark).size(), 1u);
  EXPECT_EQ(Ms(Step(second_).started_at()), at);
}

// Defect 2, an end: the first transit's end (15 s) reaches the server only after the round at
// 16 s. The plan still allows it at 15 s (its start is executed, its duration fixed): it is
// applied at 15 s, with no repair. It used to be stamped 16 s, off plan, and repaired.
TEST_F(ObservationOutcomes, ALateReportIsAppliedAtItsOwnTimeWhenThePlanAllowsIt) {
  ASSERT_TRUE((*m_)->AdvanceBy(16 * kSecond).ok());
  const int64_t version = m_->Plan().version();
  const size_t mark = m_->events.size();
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, first_, 15 * kSecond)}, "late-end").ok());
  EXPECT_EQ(Ms(Step(first_).ended_at()), 15 * kSecond);
  EXPECT_EQ(m_->Plan().version(), version) << "no repair for an end on time";
  const std::vector<v1::ObservationApplied> out = OutcomesSince(mark);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].ok()) << out[0].error();
  EXPECT_FALSE(out[0].duplicate());
  EXPECT_EQ(Ms(out[0].observation().at()), 15 * kSecond);
}

// The same with a contingent transit (13.5 s - 16.5 s): at 16 s its end is not overdue, its
// lower bound is the clock's; the true end at 15 s, reported after that round, is within its
// bounds: applied at 15 s, no repair.
TEST(ObservationOutcomesContingent, ALateEndWithinAContingentRangeIsAppliedWithNoRepair) {
  v1::CreateMissionRequest request = Experiment();
  v1::ContingentDuration* c = request.mutable_config()->add_contingent_durations();
  c->set_action("go");
  c->set_min_percent(90);
  c->set_max_percent(110);
  absl::StatusOr<std::unique_ptr<TestMission>> made = MakeMission(request);
  ASSERT_TRUE(made.ok()) << made.status();
  TestMission& m = **made;
  int first = -1;
  {
    const v1::PlanInfo plan = m.Plan();
    for (const v1::StepInfo& s : plan.steps()) {
      if (s.kind() == v1::ACTION && s.has_started_at()) first = s.id();
    }
  }
  ASSERT_GT(first, 0);
  ASSERT_TRUE(m->AdvanceBy(16 * kSecond).ok());
  const int64_t version = m.Plan().version();
  v1::ReportObservationRequest r;
  v1::Observation* o = r.add_observations();
  o->set_kind(v1::OBSERVED_ENDED);
  o->set_step(first);
  *o->mutable_at() = Ms(15 * kSecond);
  const size_t mark = m.events.size();
  ASSERT_TRUE(m->Observe(r, "late").ok());
  EXPECT_EQ(m.Plan().version(), version) << "an end within its range needs no repair";
  int outcomes = 0;
  for (size_t i = mark; i < m.events.size(); ++i) {
    if (!m.events[i].has_observation()) continue;
    ++outcomes;
    EXPECT_TRUE(m.events[i].observation().ok()) << m.events[i].observation().error();
  }
  EXPECT_EQ(outcomes, 1);
  const v1::PlanInfo plan = m.Plan();
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.id() == first) {
      EXPECT_EQ(Ms(s.ended_at()), 15 * kSecond);
    }
  }
}

// Defect 3: every report ends in exactly one event naming it, applied or refused. Applied ones
// used to be silent, and a refusal's echo was empty.
TEST_F(ObservationOutcomes, EveryReportEndsInExactlyOneEventNamingIt) {
  ASSERT_TRUE((*m_)->AdvanceBy(14 * kSecond).ok());
  const size_t mark = m_->events.size();
  // Index 0: the end, due at 15 s (queued); 1: a resend of the start (a duplicate); 2: a fact
  // (through the replanner).
  v1::Observation fact;
  fact.set_kind(v1::OBSERVED_FACT);
  fact.set_fact("(at auv1 ship)");
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, first_, 15 * kSecond),
                    Report(v1::OBSERVED_STARTED, first_, 0), fact},
                   "batch-7")
                  .ok());
  ASSERT_TRUE((*m_)->AdvanceBy(2 * kSecond).ok());
  std::vector<int> indices;
  for (const v1::ObservationApplied& o : OutcomesSince(mark)) {
    EXPECT_EQ(o.request_id(), "batch-7");
    EXPECT_TRUE(o.has_observation());
    indices.push_back(o.index());
    if (o.index() == 0) {
      EXPECT_TRUE(o.ok()) << o.error();
      EXPECT_EQ(o.observation().kind(), v1::OBSERVED_ENDED);
      EXPECT_EQ(Ms(o.observation().at()), 15 * kSecond);
    }
    if (o.index() == 1) {
      EXPECT_TRUE(o.duplicate());
    }
    if (o.index() == 2) {
      EXPECT_EQ(o.observation().fact(), "(at auv1 ship)");
    }
  }
  EXPECT_THAT(indices, ::testing::UnorderedElementsAre(0, 1, 2));
}

// An end off the plan goes to the replanner; whatever it makes of it, the outcome is one event
// that carries the report.
TEST_F(ObservationOutcomes, AnOffPlanEndEndsInOneEventCarryingTheReport) {
  ASSERT_TRUE((*m_)->AdvanceBy(14 * kSecond).ok());
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, first_, 15 * kSecond)}, "end").ok());
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());
  // The second transit runs from 15.001 s for 2 s; its end at 15.5 s is before the shortest
  // duration allows and the replanner cannot follow a transit shorter than it can be planned
  // (the plan's duration is fixed): refused, with the report.
  const size_t mark = m_->events.size();
  ASSERT_TRUE(Send({Report(v1::OBSERVED_ENDED, second_, 15 * kSecond + 500)}, "short").ok());
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());
  const std::vector<v1::ObservationApplied> out = OutcomesSince(mark);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].request_id(), "short");
  EXPECT_EQ(out[0].observation().step(), second_);
  EXPECT_EQ(Ms(out[0].observation().at()), 15 * kSecond + 500);
  // Applied (the replanner follows the truth) or refused with a reason: either way one event.
  if (!out[0].ok()) {
    EXPECT_FALSE(out[0].error().empty());
  }
}

}  // namespace
}  // namespace sextant::server::hostile
