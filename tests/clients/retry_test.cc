// clients/common/retry.h: the retry loop on its own (attempts, backoff, what is retried), and
// against an in-process sextantd the property it exists for: a call whose answer is lost and
// that is retried with the same request id is applied once.

#include "clients/common/retry.h"

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/support/loopback.h"

namespace sextant::clients {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ms = std::chrono::milliseconds;

// Runs the loop with `answers` as the successive attempts' statuses; records the waits.
struct Scripted {
  explicit Scripted(std::vector<grpc::Status> a) : answers(std::move(a)) {}

  std::vector<grpc::Status> answers;
  std::vector<ms> waits;
  int calls = 0;

  CallResult Run(const RetryPolicy& policy, const std::string& id = "id-1") {
    return CallWithRetry(
        policy, id,
        [this](grpc::ClientContext*) {
          const size_t i = static_cast<size_t>(calls++);
          return i < answers.size() ? answers[i] : answers.back();
        },
        nullptr, [this](ms wait) { waits.push_back(wait); });
  }
};

const grpc::Status kUnavailable(grpc::StatusCode::UNAVAILABLE, "connection refused");
const grpc::Status kDeadline(grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded");

TEST(CallWithRetryTest, RetriesUnavailableWithDoublingBackoffUntilAnAnswer) {
  Scripted s{{kUnavailable, kDeadline, kUnavailable, grpc::Status::OK}};
  const CallResult r = s.Run(RetryPolicy{});
  EXPECT_TRUE(r.status.ok());
  EXPECT_EQ(r.attempts, 4);
  EXPECT_FALSE(r.already_applied);
  EXPECT_THAT(s.waits, ElementsAre(ms(500), ms(1000), ms(2000)));
}

TEST(CallWithRetryTest, GivesUpAfterTheAttemptsWithTheBackoffCapped) {
  Scripted s{{kDeadline}};
  RetryPolicy policy;
  policy.attempts = 7;
  const CallResult r = s.Run(policy);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_EQ(r.attempts, 7);
  EXPECT_THAT(s.waits, ElementsAre(ms(500), ms(1000), ms(2000), ms(4000), ms(4000), ms(4000)));
}

TEST(CallWithRetryTest, AVerdictOfTheServerIsNotRetried) {
  for (grpc::StatusCode code : {grpc::StatusCode::INVALID_ARGUMENT, grpc::StatusCode::NOT_FOUND,
                                grpc::StatusCode::FAILED_PRECONDITION,
                                grpc::StatusCode::PERMISSION_DENIED}) {
    Scripted s{{grpc::Status(code, "no"), grpc::Status::OK}};
    const CallResult r = s.Run(RetryPolicy{});
    EXPECT_EQ(r.status.error_code(), code);
    EXPECT_EQ(r.attempts, 1) << code;
    EXPECT_TRUE(s.waits.empty());
  }
  Scripted once{{kUnavailable, grpc::Status::OK}};
  RetryPolicy no_retry;
  no_retry.attempts = 1;
  EXPECT_EQ(once.Run(no_retry).attempts, 1);
}

TEST(CallWithRetryTest, AlreadyAppliedOnlyForTheServersAnswerNamingThisId) {
  const grpc::Status retry_answer(
      grpc::StatusCode::ALREADY_EXISTS,
      "request id 'id-1' was already applied to mission m (a retry: not applied again)");
  EXPECT_TRUE(IsAlreadyApplied(retry_answer, "id-1"));
  EXPECT_FALSE(IsAlreadyApplied(retry_answer, "id-2"));
  EXPECT_FALSE(IsAlreadyApplied(retry_answer, ""));
  EXPECT_FALSE(IsAlreadyApplied(
      grpc::Status(grpc::StatusCode::ALREADY_EXISTS, "config.id: mission 'm' already exists"),
      "id-1"));
  Scripted s{{kUnavailable, retry_answer}};
  const CallResult r = s.Run(RetryPolicy{});
  EXPECT_TRUE(r.already_applied);
  EXPECT_EQ(r.attempts, 2);
}

TEST(RequestIdTest, FreshIdsAreDistinctAndValid) {
  const std::string a = NewRequestId("cli-");
  const std::string b = NewRequestId("cli-");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.size(), 4u + 32u);
  EXPECT_EQ(a.rfind("cli-", 0), 0u);
  EXPECT_TRUE(CheckRequestId(a).ok());
  EXPECT_TRUE(CheckRequestId(std::string(kMaxRequestIdBytes, 'x')).ok());
  EXPECT_THAT(std::string(CheckRequestId(std::string(kMaxRequestIdBytes + 1, 'x')).message()),
              HasSubstr("at most 128"));
  EXPECT_FALSE(CheckRequestId("").ok());
  EXPECT_THAT(std::string(CheckRequestId("a\nb").message()), HasSubstr("character 2"));
}

// ---- against sextantd -----------------------------------------------------------------------

class RetryAgainstServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto server = server::SextantServer::Start(test_support::ListenOn());
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    stub_ = test_support::NewStub(test_support::LoopbackAddress(server_->port()));
    absl::StatusOr<v1::CreateMissionRequest> create =
        test_support::SimulatedMission("experiment-200.textproto", "m");
    ASSERT_TRUE(create.ok()) << create.status();
    grpc::ClientContext ctx;
    test_support::SetDeadline(&ctx);
    v1::CreateMissionResponse created;
    ASSERT_TRUE(stub_->CreateMission(&ctx, *create, &created).ok());
  }
  void TearDown() override { server_->Shutdown(); }

  // The link losing the first answer: the server applied the call, the client hears
  // UNAVAILABLE and retries. `fresh_id_per_attempt` is what a client without request ids
  // amounts to (each attempt a new input).
  template <typename Req, typename Resp>
  CallResult WithLostFirstAnswer(
      grpc::Status (v1::Sextant::Stub::*method)(grpc::ClientContext*, const Req&, Resp*),
      const Req& request, Resp* response, bool fresh_id_per_attempt = false) {
    int attempt = 0;
    RetryPolicy policy;
    policy.first_backoff = ms(1);
    policy.timeout = ms(20000);
    auto call = [&](grpc::ClientContext* ctx) {
      grpc::ClientContext own;
      own.set_deadline(ctx->deadline());
      own.AddMetadata(kRequestIdKey, NewRequestId());
      grpc::Status st = (stub_.get()->*method)(fresh_id_per_attempt ? &own : ctx, request,
                                               response);
      if (++attempt == 1) {
        EXPECT_TRUE(st.ok()) << st.error_message();
        return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the answer was lost on the link");
      }
      return st;
    };
    return CallWithRetry(policy, fresh_id_per_attempt ? "" : NewRequestId("test-"), call);
  }

  int GoalsWithLiteral(const std::string& literal) {
    grpc::ClientContext ctx;
    v1::ListGoalsRequest req;
    req.set_mission_id("m");
    v1::ListGoalsResponse goals;
    EXPECT_TRUE(stub_->ListGoals(&ctx, req, &goals).ok());
    int n = 0;
    for (const v1::GoalInfo& g : goals.goals()) n += g.literal() == literal ? 1 : 0;
    return n;
  }

  int64_t PlanVersion() {
    grpc::ClientContext ctx;
    v1::GetPlanRequest req;
    req.set_mission_id("m");
    v1::GetPlanResponse plan;
    EXPECT_TRUE(stub_->GetPlan(&ctx, req, &plan).ok());
    return plan.plan().version();
  }

  std::unique_ptr<server::SextantServer> server_;
  std::unique_ptr<v1::Sextant::Stub> stub_;
};

TEST_F(RetryAgainstServerTest, AGoalWhoseAnswerWasLostIsAddedOnce) {
  v1::AddGoalRequest add;
  add.set_mission_id("m");
  add.set_literal("(sampled waypoint8)");
  v1::AddGoalResponse added;
  const CallResult r = WithLostFirstAnswer(&v1::Sextant::Stub::AddGoal, add, &added);
  EXPECT_EQ(r.attempts, 2);
  EXPECT_TRUE(r.already_applied) << r.status.error_message();
  EXPECT_THAT(r.status.error_message(), HasSubstr("(a retry: not applied again)"));
  EXPECT_EQ(GoalsWithLiteral("(sampled waypoint8)"), 1);

  // Without the id, the same retry adds the goal twice more (what the clients did before).
  const CallResult twice = WithLostFirstAnswer(&v1::Sextant::Stub::AddGoal, add, &added, true);
  EXPECT_TRUE(twice.status.ok()) << twice.status.error_message();
  EXPECT_EQ(GoalsWithLiteral("(sampled waypoint8)"), 3);
}

TEST_F(RetryAgainstServerTest, AnObservationWhoseAnswerWasLostIsAppliedOnce) {
  // A fact observation revises the plan: each application is one more plan version.
  v1::ReportObservationRequest report;
  report.set_mission_id("m");
  v1::Observation* o = report.add_observations();
  o->set_kind(v1::OBSERVED_FACT);
  o->set_fact("(at auv1 ship)");
  v1::ReportObservationResponse accepted;
  const int64_t before = PlanVersion();
  const CallResult r =
      WithLostFirstAnswer(&v1::Sextant::Stub::ReportObservation, report, &accepted);
  EXPECT_TRUE(r.already_applied) << r.status.error_message();
  const int64_t once = PlanVersion();
  EXPECT_EQ(once, before + 1);

  const CallResult twice =
      WithLostFirstAnswer(&v1::Sextant::Stub::ReportObservation, report, &accepted, true);
  EXPECT_TRUE(twice.status.ok()) << twice.status.error_message();
  EXPECT_EQ(PlanVersion(), once + 2);
}

}  // namespace
}  // namespace sextant::clients
