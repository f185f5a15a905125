// Observations: every malformed or contradictory report is refused whole (the valid ones in the
// same request are not applied either), with the field named, and the mission unchanged; what a
// vehicle legitimately sends (an end stamped up to one tick period ahead, a repeat after a
// reconnect) is accepted.

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

using ::testing::HasSubstr;


class HostileObservations : public ::testing::Test {
 protected:
  void SetUp() override {
    MissionLimits limits;
    limits.max_observations_per_request = 5;
    limits.max_pending_observations = 3;
    absl::StatusOr<std::unique_ptr<TestMission>> m = MakeMission(Experiment(), limits);
    ASSERT_TRUE(m.ok()) << m.status();
    m_ = std::move(*m);
    // Tick 0 dispatched the first transit (ship -> waypoint1, 15 s) at once.
    const v1::PlanInfo plan = m_->Plan();
    for (const v1::StepInfo& s : plan.steps()) {
      if (s.kind() == v1::ACTION && s.has_started_at()) running_ = s;
      if (s.kind() == v1::ACTION && !s.has_started_at() && idle_.id() == 0) idle_ = s;
      if (s.kind() == v1::INITIAL) initial_ = s.id();
    }
    ASSERT_GT(running_.id(), 0);
    ASSERT_GT(idle_.id(), 0);
  }

  static v1::Observation Ended(int step, int64_t at) {
    v1::Observation o;
    o.set_kind(v1::OBSERVED_ENDED);
    o.set_step(step);
    *o.mutable_at() = Ms(at);
    return o;
  }
  static v1::Observation Fact(const std::string& literal, int64_t at) {
    v1::Observation o;
    o.set_kind(v1::OBSERVED_FACT);
    o.set_fact(literal);
    *o.mutable_at() = Ms(at);
    return o;
  }

  // The request `good` + `bad` is refused with `code` naming `what`; nothing changed.
  void ExpectRefused(const v1::Observation& bad, absl::StatusCode code, const std::string& what) {
    v1::ReportObservationRequest r;
    // A valid observation first: it must not be applied when a later one is refused.
    *r.add_observations() = Ended(running_.id(), (*m_)->now());
    *r.add_observations() = bad;
    const std::string before = m_->Fingerprint();
    absl::StatusOr<int> n = (*m_)->Observe(r);
    EXPECT_EQ(n.status().code(), code) << bad.ShortDebugString() << ": " << n.status();
    EXPECT_THAT(n.status().message(), HasSubstr(what)) << bad.ShortDebugString();
    EXPECT_EQ(m_->Fingerprint(), before) << bad.ShortDebugString();
  }

  std::unique_ptr<TestMission> m_;
  v1::StepInfo running_, idle_;
  int initial_ = -1;
};

TEST_F(HostileObservations, MalformedObservationsNameTheirField) {
  ExpectRefused(Ended(999, 0), absl::StatusCode::kNotFound, "observations[1].step");
  ExpectRefused(Ended(-3, 0), absl::StatusCode::kNotFound, "observations[1].step");
  ExpectRefused(Ended(initial_, 0), absl::StatusCode::kInvalidArgument,
                "observations[1].step: step 0 (initial state) is not an action");
  v1::Observation unknown_kind = Ended(running_.id(), 0);
  unknown_kind.set_kind(static_cast<v1::ObservationKind>(42));
  ExpectRefused(unknown_kind, absl::StatusCode::kInvalidArgument, "observations[1].kind");
  ExpectRefused(Ended(running_.id(), -1), absl::StatusCode::kInvalidArgument,
                "observations[1].at: must not be negative");
  ExpectRefused(Fact("(at auv1 atlantis)", 0), absl::StatusCode::kNotFound,
                "observations[1].fact");
  ExpectRefused(Fact("(at auv1", 0), absl::StatusCode::kInvalidArgument, "observations[1].fact");
  ExpectRefused(Fact("", 0), absl::StatusCode::kInvalidArgument, "observations[1].fact: empty");
  ExpectRefused(Fact("(" + std::string(5000, 'f') + ")", 0), absl::StatusCode::kInvalidArgument,
                "observations[1].fact: 5002 bytes");
}

TEST_F(HostileObservations, TimesBeyondTheClockOrBeforeTheStepStartAreRefused) {
  // More than one tick period (1 s) ahead of the mission time (0).
  ExpectRefused(Ended(running_.id(), kSecond + 1), absl::StatusCode::kInvalidArgument,
                "observations[1].at: +0:00:01.001 is more than one tick period (1s) ahead");
  ExpectRefused(Fact("(at auv1 waypoint3)", 500 * kSecond), absl::StatusCode::kInvalidArgument,
                "observations[1].at");
  ASSERT_TRUE((*m_)->AdvanceBy(20 * kSecond).ok());
  // The step started at 0; an end before that is a time in the past.
  const v1::PlanInfo plan = m_->Plan();
  int64_t started = -1;
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.id() == running_.id()) started = Ms(s.started_at());
  }
  ASSERT_GE(started, 0);
  v1::ReportObservationRequest r;
  // Ends can only be reported once the start is known: the next transit has not started.
  *r.add_observations() = Ended(idle_.id(), 20 * kSecond);
  std::string before = m_->Fingerprint();
  absl::StatusOr<int> n = (*m_)->Observe(r);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kFailedPrecondition) << n.status();
  EXPECT_THAT(n.status().message(), HasSubstr("has not started"));
  EXPECT_EQ(m_->Fingerprint(), before);
}

TEST_F(HostileObservations, EndBeforeTheStepsStartIsRefused) {
  // A STARTED report for the idle step at 0.5 s, then its end at 0.2 s: before its start.
  v1::ReportObservationRequest r;
  v1::Observation* start = r.add_observations();
  start->set_kind(v1::OBSERVED_STARTED);
  start->set_step(idle_.id());
  *start->mutable_at() = Ms(500);
  *r.add_observations() = Ended(idle_.id(), 200);
  const std::string before = m_->Fingerprint();
  absl::StatusOr<int> n = (*m_)->Observe(r);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kInvalidArgument) << n.status();
  EXPECT_THAT(n.status().message(), HasSubstr("observations[1].at: +0:00:00.2 is before the start +0:00:00.5"));
  EXPECT_EQ(m_->Fingerprint(), before);
}

TEST_F(HostileObservations, DuplicateEndsAndTooManyObservationsAreRefused) {
  v1::ReportObservationRequest twice;
  *twice.add_observations() = Ended(running_.id(), 500);
  *twice.add_observations() = Ended(running_.id(), 600);
  std::string before = m_->Fingerprint();
  absl::StatusOr<int> n = (*m_)->Observe(twice);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(n.status().message(), HasSubstr("observations[1]"));
  EXPECT_EQ(m_->Fingerprint(), before);

  v1::ReportObservationRequest many;
  for (int i = 0; i < 6; ++i) *many.add_observations() = Fact("(at auv1 waypoint3)", 0);
  n = (*m_)->Observe(many);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(n.status().message(), HasSubstr("max_observations_per_request"));
  EXPECT_EQ(m_->Fingerprint(), before);
}

TEST_F(HostileObservations, AnEndOneTickAheadIsAcceptedAndAppliedAtItsTime) {
  ASSERT_TRUE((*m_)->AdvanceBy(14 * kSecond).ok());  // now 14 s; the transit ends at 15 s
  v1::ReportObservationRequest r;
  *r.add_observations() = Ended(running_.id(), 15 * kSecond);  // what the vehicle sim sends
  absl::StatusOr<int> n = (*m_)->Observe(r);
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_EQ(*n, 1);
  EXPECT_EQ((*m_)->pending_observations(), 1u);
  // Queued for a later time: a second report of the same end is a duplicate (a resend after a
  // reconnect): acknowledged, said so in its event, the queue unchanged.
  n = (*m_)->Observe(r);
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_EQ((*m_)->pending_observations(), 1u);
  ASSERT_TRUE(m_->events.back().has_observation());
  EXPECT_TRUE(m_->events.back().observation().duplicate());
  // Another time for the queued end is refused, the queue unchanged.
  v1::ReportObservationRequest moved;
  *moved.add_observations() = Ended(running_.id(), 14 * kSecond + 500);
  std::string before = m_->Fingerprint();
  n = (*m_)->Observe(moved);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(m_->Fingerprint(), before);
  ASSERT_TRUE((*m_)->AdvanceBy(kSecond).ok());
  EXPECT_EQ((*m_)->pending_observations(), 0u);
  const v1::PlanInfo plan = m_->Plan();
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.id() == running_.id()) {
      ASSERT_TRUE(s.has_ended_at());
      EXPECT_EQ(Ms(s.ended_at()), 15 * kSecond);
    }
  }
  // The same end again is a confirmation (a vehicle resending after a reconnect): accepted.
  n = (*m_)->Observe(r);
  EXPECT_TRUE(n.ok()) << n.status();
  // A different end time for an end already applied is refused.
  v1::ReportObservationRequest other;
  *other.add_observations() = Ended(running_.id(), 16 * kSecond);
  before = m_->Fingerprint();
  n = (*m_)->Observe(other);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(n.status().message(), HasSubstr("already ended at +0:00:15"));
  EXPECT_EQ(m_->Fingerprint(), before);
}

TEST_F(HostileObservations, PendingQueueIsBounded) {
  // Three facts one tick ahead fill the queue (limit 3); a fourth is refused.
  v1::ReportObservationRequest r;
  for (int i = 0; i < 3; ++i) *r.add_observations() = Fact("(at auv1 waypoint3)", kSecond);
  ASSERT_TRUE((*m_)->Observe(r).ok());
  v1::ReportObservationRequest one;
  *one.add_observations() = Fact("(at auv1 waypoint3)", kSecond);
  const std::string before = m_->Fingerprint();
  absl::StatusOr<int> n = (*m_)->Observe(one);
  EXPECT_EQ(n.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(n.status().message(), HasSubstr("max_pending_observations"));
  EXPECT_EQ(m_->Fingerprint(), before);
}

}  // namespace
}  // namespace sextant::server::hostile
