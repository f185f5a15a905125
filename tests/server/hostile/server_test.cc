// The limits and the planning budget through the gRPC service: an in-process sextantd on
// 127.0.0.1 with an ephemeral port and the generated stubs.

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

using ::testing::HasSubstr;

class HostileServer : public ::testing::Test {
 protected:
  void Start(const ServerOptions& options) {
    auto server = SextantServer::Start(options);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    grpc::ChannelArguments args;
    args.SetMaxSendMessageSize(64 << 20);  // the server, not the client, must refuse
    channel_ = grpc::CreateCustomChannel(absl::StrCat("127.0.0.1:", server_->port()),
                                         grpc::InsecureChannelCredentials(), args);
    stub_ = v1::Sextant::NewStub(channel_);
  }
  static ServerOptions Options() {
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    return options;
  }
  void TearDown() override {
    if (server_) server_->Shutdown();
  }

  grpc::Status Create(v1::CreateMissionRequest r, const std::string& id) {
    r.mutable_config()->set_id(id);
    grpc::ClientContext ctx;
    v1::CreateMissionResponse resp;
    return stub_->CreateMission(&ctx, r, &resp);
  }
  v1::ListMissionsResponse List() {
    grpc::ClientContext ctx;
    v1::ListMissionsResponse list;
    EXPECT_TRUE(stub_->ListMissions(&ctx, v1::ListMissionsRequest(), &list).ok());
    return list;
  }
  v1::MissionInfo Get(const std::string& id) {
    grpc::ClientContext ctx;
    v1::GetMissionRequest r;
    r.set_mission_id(id);
    v1::GetMissionResponse resp;
    EXPECT_TRUE(stub_->GetMission(&ctx, r, &resp).ok());
    return resp.mission();
  }
  v1::PlanInfo Plan(const std::string& id) {
    grpc::ClientContext ctx;
    v1::GetPlanRequest r;
    r.set_mission_id(id);
    v1::GetPlanResponse resp;
    EXPECT_TRUE(stub_->GetPlan(&ctx, r, &resp).ok());
    return resp.plan();
  }

  std::unique_ptr<SextantServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Sextant::Stub> stub_;
};

TEST_F(HostileServer, MissionsBeyondTheLimitAreResourceExhausted) {
  ServerOptions options = Options();
  options.max_missions = 2;
  Start(options);
  ASSERT_TRUE(Create(Experiment(), "a").ok());
  ASSERT_TRUE(Create(Experiment(), "b").ok());
  const grpc::Status st = Create(Experiment(), "c");
  EXPECT_EQ(st.error_code(), grpc::RESOURCE_EXHAUSTED);
  EXPECT_THAT(st.error_message(), HasSubstr("2 missions"));
  EXPECT_EQ(List().missions_size(), 2);
}

TEST_F(HostileServer, MessagesAndPddlBeyondTheLimitsAreRefused) {
  ServerOptions options = Options();
  options.max_message_bytes = 64 << 10;
  options.mission_limits.max_pddl_bytes = 2500;  // the domain has 3020 bytes
  Start(options);
  v1::CreateMissionRequest big = Experiment();
  big.set_problem_pddl(big.problem_pddl() + "\n;" + std::string(100 << 10, 'x') + "\n");
  grpc::Status st = Create(big, "big");
  EXPECT_EQ(st.error_code(), grpc::RESOURCE_EXHAUSTED);
  // Under the message limit but over the PDDL limit: the mission's limit names the field.
  st = Create(Experiment(), "over");
  EXPECT_EQ(st.error_code(), grpc::RESOURCE_EXHAUSTED);
  EXPECT_THAT(st.error_message(), HasSubstr("domain_pddl"));
  EXPECT_EQ(List().missions_size(), 0);
}

TEST_F(HostileServer, FactObservationsOverRpcChangeThePlan) {
  Start(Options());
  ASSERT_TRUE(Create(Experiment(/*proactive=*/false), "f").ok());
  {
    grpc::ClientContext ctx;
    v1::AdvanceClockRequest r;
    r.set_mission_id("f");
    *r.mutable_duration() = Ms(5000);
    v1::AdvanceClockResponse resp;
    ASSERT_TRUE(stub_->AdvanceClock(&ctx, r, &resp).ok());
  }
  const int64_t version = Plan("f").version();
  grpc::ClientContext ctx;
  v1::ReportObservationRequest r;
  r.set_mission_id("f");
  v1::Observation* o = r.add_observations();
  o->set_kind(v1::OBSERVED_FACT);
  o->set_fact("(not (mission-open))");
  v1::ReportObservationResponse resp;
  ASSERT_TRUE(stub_->ReportObservation(&ctx, r, &resp).ok());
  EXPECT_EQ(resp.accepted(), 1);
  const v1::PlanInfo plan = Plan("f");
  EXPECT_EQ(plan.version(), version + 1);
  bool failed = false;
  for (const v1::GoalInfo& g : plan.goals()) {
    failed |= g.literal() == "(sampled waypoint10)" && g.status() == v1::FAILED;
  }
  EXPECT_TRUE(failed);

  // A bad one over RPC: code and field, nothing changed.
  grpc::ClientContext bad_ctx;
  o->set_fact("(at auv1 atlantis)");
  const grpc::Status st = stub_->ReportObservation(&bad_ctx, r, &resp);
  EXPECT_EQ(st.error_code(), grpc::NOT_FOUND);
  EXPECT_THAT(st.error_message(), HasSubstr("observations[0].fact"));
  EXPECT_EQ(Plan("f").version(), version + 1);
}

// A transit reported failed over RPC (the vehicle left the ship and never arrived): the
// replanner finds no repair, so every goal is FAILED with the failure as its reason; a
// subscriber sees the new plan version with its cause and each goal's failure.
TEST_F(HostileServer, AStepFailureOverRpcFailsTheGoalsWithWhy) {
  Start(Options());
  ASSERT_TRUE(Create(Experiment(/*proactive=*/true), "s").ok());
  {
    grpc::ClientContext ctx;
    v1::AdvanceClockRequest r;
    r.set_mission_id("s");
    *r.mutable_duration() = Ms(5000);
    v1::AdvanceClockResponse resp;
    ASSERT_TRUE(stub_->AdvanceClock(&ctx, r, &resp).ok());
  }
  const v1::PlanInfo before = Plan("s");
  int32_t transit = -1;
  for (const v1::StepInfo& s : before.steps()) {
    if (s.label() == "(go auv1 ship waypoint1)" && s.has_started_at()) transit = s.id();
  }
  ASSERT_GE(transit, 0);
  const int64_t from = Get("s").last_sequence() + 1;
  {
    grpc::ClientContext ctx;
    v1::ReportObservationRequest r;
    r.set_mission_id("s");
    v1::Observation* o = r.add_observations();
    o->set_kind(v1::OBSERVED_FAILED);
    o->set_step(transit);
    v1::ReportObservationResponse resp;
    ASSERT_TRUE(stub_->ReportObservation(&ctx, r, &resp).ok());
  }
  const v1::PlanInfo after = Plan("s");
  EXPECT_EQ(after.version(), before.version() + 1);
  for (const v1::GoalInfo& g : after.goals()) {
    EXPECT_EQ(g.status(), v1::FAILED) << g.literal();
    EXPECT_THAT(g.reason(), HasSubstr("(go auv1 ship waypoint1) failed at +0:00:05;")) << g.literal();
  }
  // The events since the report, up to the last one published.
  const int64_t last = Get("s").last_sequence();
  ASSERT_GE(last, from);
  grpc::ClientContext ctx;
  v1::WatchRequest w;
  w.set_mission_id("s");
  w.set_from_sequence(from);
  auto reader = stub_->Watch(&ctx, w);
  bool plan_changed = false;
  int goals_failed = 0;
  v1::MissionEvent e;
  while (reader->Read(&e)) {
    if (e.has_plan_changed()) {
      plan_changed = true;
      EXPECT_EQ(e.plan_changed().version(), after.version());
      EXPECT_THAT(e.plan_changed().cause(), HasSubstr("failed at +0:00:05: repaired"));
    }
    goals_failed += e.has_goal_status() && e.goal_status().goal().status() == v1::FAILED;
    if (e.sequence() >= last) break;
  }
  ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  (void)reader->Finish();
  EXPECT_TRUE(plan_changed);
  EXPECT_EQ(goals_failed, after.goals_size());
}

// A goal that cannot be met together with the others ("be at Waypoint50 at the end" while "be
// at the ship at the end" is admitted) over a 100-waypoint mission: the planner searches a
// large state space until its budget runs out. Meanwhile the server answers, and another
// mission's clock advances; the goal is then refused with a reason, the plan unchanged.
TEST_F(HostileServer, AHardGoalDoesNotFreezeTheServer) {
  Start(Options());
  v1::CreateMissionRequest big = Experiment(/*proactive=*/false);
  big.set_problem_pddl(ReadExample("generated/auv-w100-g5.pddl"));
  big.set_problem_name("auv-w100-g5.pddl");
  big.mutable_config()->clear_goal_policies();
  big.mutable_config()->mutable_plan_time_limit()->set_seconds(1);  // per sub-search
  ASSERT_TRUE(Create(big, "big").ok());
  ASSERT_TRUE(Create(Experiment(), "other").ok());
  const v1::PlanInfo before = Plan("big");

  std::atomic<bool> done{false};
  grpc::Status add_status;
  std::thread adder([&] {
    grpc::ClientContext ctx;
    v1::AddGoalRequest r;
    r.set_mission_id("big");
    r.set_literal("(at auv1 waypoint50)");
    v1::AddGoalResponse resp;
    add_status = stub_->AddGoal(&ctx, r, &resp);
    done = true;
  });
  // Let the AddGoal reach the mission's thread.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const int64_t other_now = Ms(Get("other").now());
  int advanced = 0;
  for (; advanced < 5 && !done; ++advanced) {
    grpc::ClientContext ctx;
    v1::AdvanceClockRequest r;
    r.set_mission_id("other");
    *r.mutable_duration() = Ms(1000);
    v1::AdvanceClockResponse resp;
    ASSERT_TRUE(stub_->AdvanceClock(&ctx, r, &resp).ok());
  }
  const v1::ListMissionsResponse list = List();  // answered from the missions' snapshots
  // GetMission too: the replanning mission answers at once, with its plan before the goal.
  const v1::MissionInfo big_info = Get("big");
  const bool replanning_meanwhile = !done;
  adder.join();
  EXPECT_EQ(big_info.id(), "big");
  EXPECT_EQ(big_info.plan_version(), before.version());
  EXPECT_EQ(big_info.state(), v1::EXECUTING);
  EXPECT_TRUE(replanning_meanwhile) << "the goal was decided before the other mission moved";
  EXPECT_EQ(advanced, 5);
  EXPECT_EQ(Ms(Get("other").now()), other_now + 5 * 1000);
  EXPECT_EQ(list.missions_size(), 2);
  EXPECT_EQ(add_status.error_code(), grpc::FAILED_PRECONDITION) << add_status.error_message();
  const v1::PlanInfo after = Plan("big");
  EXPECT_EQ(after.version(), before.version());
  EXPECT_EQ(after.steps_size(), before.steps_size());
}

}  // namespace
}  // namespace sextant::server::hostile
