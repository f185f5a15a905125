// The gRPC service end to end: generated stubs against an in-process sextantd on 127.0.0.1 with
// an ephemeral port.

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"

namespace sextant::server {
namespace {

// Options with only the address set (designated initializers would have to name every field).
server::ServerOptions ListenOn(const std::string& address) {
  server::ServerOptions options;
  options.listen = address;
  return options;
}


using ::testing::HasSubstr;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kAuv = SEXTANT_EXAMPLES_DIR "/auv/";

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto server = SextantServer::Start(ListenOn("127.0.0.1:0"));
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    channel_ = grpc::CreateChannel(absl::StrCat("127.0.0.1:", server_->port()),
                                   grpc::InsecureChannelCredentials());
    stub_ = v1::Sextant::NewStub(channel_);
  }
  void TearDown() override {
    if (server_) server_->Shutdown();
  }

  // The experiment model (200 ticks, simulated clock): sample Waypoint10 proactively.
  static v1::CreateMissionRequest Experiment(const std::string& id) {
    v1::CreateMissionRequest r;
    r.set_domain_pddl(ReadFile(kAuv + "domain.pddl"));
    r.set_problem_pddl(ReadFile(kAuv + "experiment-200.pddl"));
    r.set_domain_name("domain.pddl");
    r.set_problem_name("experiment-200.pddl");
    r.mutable_config()->set_id(id);
    r.mutable_config()->mutable_clock()->set_mode(v1::SIMULATED);
    v1::GoalPolicy* p = r.mutable_config()->add_goal_policies();
    p->set_literal("(sampled waypoint10)");
    p->set_policy(v1::EARLIEST_START);
    r.mutable_config()->set_default_goal_policy(v1::LATEST_START);
    return r;
  }

  grpc::Status Create(const v1::CreateMissionRequest& r, v1::MissionInfo* info = nullptr) {
    grpc::ClientContext ctx;
    v1::CreateMissionResponse resp;
    grpc::Status st = stub_->CreateMission(&ctx, r, &resp);
    if (info != nullptr) *info = resp.mission();
    return st;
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

  grpc::Status Advance(const std::string& id, int64_t duration) {
    grpc::ClientContext ctx;
    v1::AdvanceClockRequest r;
    r.set_mission_id(id);
    r.set_duration(duration);
    v1::AdvanceClockResponse resp;
    return stub_->AdvanceClock(&ctx, r, &resp);
  }

  // Plays the vehicle: one tick at a time, reports each started action's end once its planned
  // duration has passed. Returns the ticks run.
  int DriveToCompletion(const std::string& id, int max_ticks) {
    const v1::MissionInfo info = Get(id);
    int ticks = 0;
    for (; ticks < max_ticks; ++ticks) {
      if (Get(id).state() == v1::COMPLETED) break;
      EXPECT_TRUE(Advance(id, info.tick_period()).ok());
      const v1::PlanInfo plan = Plan(id);
      v1::ReportObservationRequest obs;
      obs.set_mission_id(id);
      for (const v1::StepInfo& s : plan.steps()) {
        if (s.kind() == v1::ACTION && s.has_started_at() && !s.has_ended_at() &&
            s.started_at() + s.min_duration() <= plan.now()) {
          v1::Observation* o = obs.add_observations();
          o->set_kind(v1::OBSERVED_ENDED);
          o->set_step(s.id());
          o->set_at(s.started_at() + s.min_duration());
        }
      }
      if (obs.observations_size() > 0) {
        grpc::ClientContext ctx;
        v1::ReportObservationResponse resp;
        EXPECT_TRUE(stub_->ReportObservation(&ctx, obs, &resp).ok());
      }
    }
    return ticks;
  }

  std::vector<v1::MissionEvent> ReadAll(const std::string& id, int64_t from, grpc::Status* st,
                                        size_t limit = SIZE_MAX) {
    grpc::ClientContext ctx;
    v1::WatchRequest r;
    r.set_mission_id(id);
    r.set_from_sequence(from);
    auto reader = stub_->Watch(&ctx, r);
    std::vector<v1::MissionEvent> events;
    v1::MissionEvent e;
    while (events.size() < limit && reader->Read(&e)) events.push_back(e);
    if (events.size() >= limit) ctx.TryCancel();
    while (reader->Read(&e)) {
    }
    *st = reader->Finish();
    return events;
  }

  std::unique_ptr<SextantServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Sextant::Stub> stub_;
};

TEST_F(ServiceTest, StreamResumesFromASequenceNumber) {
  ASSERT_TRUE(Create(Experiment("exp")).ok());
  ASSERT_TRUE(Advance("exp", 30000).ok());
  grpc::Status st;
  std::vector<v1::MissionEvent> first = ReadAll("exp", 1, &st, 20);
  ASSERT_EQ(first.size(), 20u);
  std::vector<v1::MissionEvent> resumed = ReadAll("exp", 11, &st, 10);
  ASSERT_EQ(resumed.size(), 10u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(resumed[i].SerializeAsString(), first[10 + i].SerializeAsString());
  }
  // Beyond the next event: OUT_OF_RANGE.
  ReadAll("exp", 1000000, &st);
  EXPECT_EQ(st.error_code(), grpc::OUT_OF_RANGE);
}

TEST_F(ServiceTest, BadRequestsGetTheRightCodeAndChangeNothing) {
  ASSERT_TRUE(Create(Experiment("exp")).ok());
  const v1::MissionInfo before = Get("exp");

  v1::CreateMissionRequest broken = Experiment("broken");
  broken.set_domain_pddl("(define (domain auv)\n  (:requirements :durative-actions)\n  (:predicates (at ?x)\n");
  grpc::Status st = Create(broken);
  EXPECT_EQ(st.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("domain.pddl:"));

  v1::CreateMissionRequest bad_search = Experiment("bad");
  bad_search.mutable_config()->set_policy_search("fastest");
  st = Create(bad_search);
  EXPECT_EQ(st.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("config.policy_search"));

  v1::CreateMissionRequest bad_goal_policy = Experiment("bad");
  bad_goal_policy.mutable_config()->mutable_goal_policies(0)->set_literal("(sampled waypoint3)");
  st = Create(bad_goal_policy);
  EXPECT_EQ(st.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("config.goal_policies[0].literal"));

  v1::CreateMissionRequest bad_tick = Experiment("bad");
  bad_tick.mutable_config()->set_tick_period("0.0001");
  st = Create(bad_tick);
  EXPECT_EQ(st.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("config.tick_period"));

  EXPECT_EQ(Create(Experiment("exp")).error_code(), grpc::ALREADY_EXISTS);
  EXPECT_EQ(Create(Experiment("no spaces")).error_code(), grpc::INVALID_ARGUMENT);

  EXPECT_EQ(Advance("nope", 1000).error_code(), grpc::NOT_FOUND);
  st = Advance("exp", 0);
  EXPECT_EQ(st.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("duration"));

  {
    grpc::ClientContext ctx;
    v1::ReportObservationRequest r;
    r.set_mission_id("exp");
    v1::Observation* ok = r.add_observations();
    ok->set_kind(v1::OBSERVED_ENDED);
    ok->set_step(Plan("exp").steps(3).id());
    v1::Observation* bad = r.add_observations();
    bad->set_kind(v1::OBSERVED_ENDED);
    bad->set_step(999);
    v1::ReportObservationResponse resp;
    st = stub_->ReportObservation(&ctx, r, &resp);
    EXPECT_EQ(st.error_code(), grpc::NOT_FOUND);
    EXPECT_THAT(st.error_message(), HasSubstr("observations[1].step"));
  }
  {
    grpc::ClientContext ctx;
    v1::AddGoalRequest r;
    r.set_mission_id("exp");
    r.set_literal("(sampled atlantis)");
    v1::AddGoalResponse resp;
    st = stub_->AddGoal(&ctx, r, &resp);
    EXPECT_EQ(st.error_code(), grpc::NOT_FOUND);
    EXPECT_THAT(st.error_message(), HasSubstr("atlantis"));
  }
  {
    grpc::ClientContext ctx;
    v1::AddGoalRequest r;
    r.set_mission_id("exp");
    r.set_literal("(sampled waypoint8");
    v1::AddGoalResponse resp;
    EXPECT_EQ(stub_->AddGoal(&ctx, r, &resp).error_code(), grpc::INVALID_ARGUMENT);
  }
  {
    grpc::ClientContext ctx;
    v1::CancelGoalRequest r;
    r.set_mission_id("exp");
    r.set_goal_id(42);
    v1::CancelGoalResponse resp;
    EXPECT_EQ(stub_->CancelGoal(&ctx, r, &resp).error_code(), grpc::NOT_FOUND);
  }
  grpc::Status watch_status;
  ReadAll("nope", 0, &watch_status);
  EXPECT_EQ(watch_status.error_code(), grpc::NOT_FOUND);

  // Nothing changed: same time, same plan version, one mission.
  const v1::MissionInfo after = Get("exp");
  EXPECT_EQ(after.now(), before.now());
  EXPECT_EQ(after.plan_version(), before.plan_version());
  EXPECT_EQ(after.last_sequence(), before.last_sequence());
  grpc::ClientContext ctx;
  v1::ListMissionsResponse list;
  ASSERT_TRUE(stub_->ListMissions(&ctx, v1::ListMissionsRequest(), &list).ok());
  EXPECT_EQ(list.missions_size(), 1);
}

TEST_F(ServiceTest, SecondServerOnTheSamePortFails) {
  auto second = SextantServer::Start(ListenOn(absl::StrCat("127.0.0.1:", server_->port())));
  EXPECT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
}

TEST_F(ServiceTest, ShutdownEndsOpenStreams) {
  ASSERT_TRUE(Create(Experiment("exp")).ok());
  grpc::Status st;
  std::thread reader([&] { ReadAll("exp", 1, &st); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t0 = std::chrono::steady_clock::now();
  server_->Shutdown();
  reader.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
  EXPECT_EQ(st.error_code(), grpc::UNAVAILABLE);
  server_.reset();
}

}  // namespace
}  // namespace sextant::server
