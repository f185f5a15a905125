// The gRPC service end to end: generated stubs against an in-process sextantd on 127.0.0.1 with
// an ephemeral port.

#include <atomic>
#include <chrono>
#include <fstream>
#include <future>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/grpcpp.h"
#include "gtest/gtest.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/support/proto_time.h"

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

  grpc::Status Advance(const std::string& id, int64_t duration,
                       v1::AdvanceClockResponse* response = nullptr) {
    grpc::ClientContext ctx;
    v1::AdvanceClockRequest r;
    r.set_mission_id(id);
    *r.mutable_duration() = Ms(duration);
    v1::AdvanceClockResponse resp;
    grpc::Status st = stub_->AdvanceClock(&ctx, r, &resp);
    if (response != nullptr) *response = resp;
    return st;
  }

  // grpc.health.v1.Health/Check for `service` through a generic stub (the health proto's two
  // messages encoded by hand: HealthCheckRequest{string service = 1},
  // HealthCheckResponse{ServingStatus status = 1}). The serving status (1: SERVING,
  // 2: NOT_SERVING), or -1 when the call failed (*st says why).
  int HealthCheck(const std::string& service, grpc::Status* st) {
    std::string request;
    if (!service.empty()) {
      request.push_back('\x0a');
      request.push_back(static_cast<char>(service.size()));  // short names only
      request += service;
    }
    grpc::Slice slice(request);
    grpc::ByteBuffer request_buffer(&slice, 1);
    grpc::ByteBuffer response_buffer;
    grpc::GenericStub generic(channel_);
    grpc::ClientContext ctx;
    std::promise<grpc::Status> done;
    generic.UnaryCall(&ctx, "/grpc.health.v1.Health/Check", grpc::StubOptions(),
                      &request_buffer, &response_buffer,
                      [&done](grpc::Status s) { done.set_value(std::move(s)); });
    *st = done.get_future().get();
    if (!st->ok()) return -1;
    std::vector<grpc::Slice> slices;
    if (!response_buffer.Dump(&slices).ok()) return -1;
    std::string bytes;
    for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
    if (bytes.empty()) return 0;  // UNKNOWN (the default value is not sent)
    if (bytes.size() != 2 || bytes[0] != '\x08') return -1;
    return bytes[1];
  }

  // Plays the vehicle: one tick at a time, reports each started action's end once its planned
  // duration has passed. Returns the ticks run.
  int DriveToCompletion(const std::string& id, int max_ticks) {
    const v1::MissionInfo info = Get(id);
    int ticks = 0;
    for (; ticks < max_ticks; ++ticks) {
      if (Get(id).state() == v1::COMPLETED) break;
      EXPECT_TRUE(Advance(id, Ms(info.tick_period())).ok());
      const v1::PlanInfo plan = Plan(id);
      v1::ReportObservationRequest obs;
      obs.set_mission_id(id);
      for (const v1::StepInfo& s : plan.steps()) {
        if (s.kind() == v1::ACTION && s.has_started_at() && !s.has_ended_at() &&
            Ms(s.started_at()) + Ms(s.min_duration()) <= Ms(plan.now())) {
          v1::Observation* o = obs.add_observations();
          o->set_kind(v1::OBSERVED_ENDED);
          o->set_step(s.id());
          *o->mutable_at() = Ms(Ms(s.started_at()) + Ms(s.min_duration()));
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
  bad_tick.mutable_config()->mutable_tick_period()->set_nanos(100'000);  // below the resolution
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

// Issue 14, defect 4: every response that carries a MissionInfo carries all of it, the same as
// GetMission's (AdvanceClock and EndMission used to leave last_sequence at 0).
TEST_F(ServiceTest, EveryResponseCarriesTheWholeMissionInfo) {
  using google::protobuf::util::MessageDifferencer;
  v1::MissionInfo created;
  ASSERT_TRUE(Create(Experiment("exp"), &created).ok());
  EXPECT_GT(created.last_sequence(), 0);
  EXPECT_TRUE(MessageDifferencer::Equals(created, Get("exp")))
      << created.DebugString() << "\nGetMission: " << Get("exp").DebugString();

  v1::AdvanceClockResponse advanced;
  ASSERT_TRUE(Advance("exp", 30000, &advanced).ok());
  const v1::MissionInfo after_advance = Get("exp");
  EXPECT_GT(after_advance.last_sequence(), created.last_sequence());
  EXPECT_EQ(advanced.mission().last_sequence(), after_advance.last_sequence());
  EXPECT_TRUE(MessageDifferencer::Equals(advanced.mission(), after_advance))
      << advanced.mission().DebugString() << "\nGetMission: " << after_advance.DebugString();

  grpc::ClientContext ctx;
  v1::EndMissionRequest end;
  end.set_mission_id("exp");
  v1::EndMissionResponse ended;
  ASSERT_TRUE(stub_->EndMission(&ctx, end, &ended).ok());
  const v1::MissionInfo after_end = Get("exp");
  EXPECT_EQ(after_end.state(), v1::ENDED);
  EXPECT_GT(after_end.last_sequence(), after_advance.last_sequence());  // the state event
  EXPECT_EQ(ended.mission().last_sequence(), after_end.last_sequence());
  EXPECT_TRUE(MessageDifferencer::Equals(ended.mission(), after_end))
      << ended.mission().DebugString() << "\nGetMission: " << after_end.DebugString();

  grpc::ClientContext list_ctx;
  v1::ListMissionsResponse list;
  ASSERT_TRUE(stub_->ListMissions(&list_ctx, v1::ListMissionsRequest(), &list).ok());
  ASSERT_EQ(list.missions_size(), 1);
  EXPECT_TRUE(MessageDifferencer::Equals(list.missions(0), after_end));
}

// One way to write time: the MissionInfo's times are Durations in the world's time (the
// experiment runs in seconds), every default is filled in, goals are counted per status, and a
// mission id no mission can have is the client's mistake, not NOT_FOUND echoing it.
TEST_F(ServiceTest, MissionInfoSpeaksDurationsAndCountsGoalsByStatus) {
  v1::MissionInfo created;
  ASSERT_TRUE(Create(Experiment("exp"), &created).ok());
  EXPECT_EQ(created.tick_period().seconds(), 1);  // absent in the request: one time unit
  EXPECT_EQ(created.config().tick_period().seconds(), 1);
  EXPECT_EQ(created.config().plan_time_limit().seconds(), 30);
  EXPECT_EQ(created.time_resolution().nanos(), 1'000'000);  // 1/1000 of a second
  EXPECT_FALSE(created.has_origin_wall_time()) << "a SIMULATED mission has no wall-clock origin";
  EXPECT_EQ(created.goals().admitted(), 3);
  v1::AdvanceClockResponse advanced;
  ASSERT_TRUE(Advance("exp", 2500, &advanced).ok());  // rounded up to whole rounds of 1 s
  EXPECT_EQ(advanced.mission().now().seconds(), 3);
  EXPECT_EQ(advanced.mission().tick(), 3);

  grpc::ClientContext ctx;
  v1::GetMissionRequest r;
  r.set_mission_id(std::string(5000, 'm'));
  v1::GetMissionResponse resp;
  const grpc::Status st = stub_->GetMission(&ctx, r, &resp);
  EXPECT_EQ(st.error_code(), grpc::INVALID_ARGUMENT);
  EXPECT_THAT(st.error_message(), HasSubstr("mission_id: 5000 bytes"));
  EXPECT_LT(st.error_message().size(), 200u) << "the id is not echoed";
}

// The labels of a plan's active steps and its goals' literals and statuses, for comparing plans.
std::vector<std::string> Outline(const v1::PlanInfo& plan) {
  std::vector<std::string> out;
  for (const v1::StepInfo& s : plan.steps()) out.push_back(absl::StrCat("step ", s.id(), " ", s.label()));
  for (const v1::GoalInfo& g : plan.goals()) {
    out.push_back(absl::StrCat("goal ", g.id(), " ", g.literal(), " ", v1::GoalStatus_Name(g.status()),
                               " priority ", g.priority()));
  }
  return out;
}

// Issue 14, defect 5: a dry run answers with the plan it would be (AddGoal, and ChangeGoal /
// CancelGoal alike), and changes nothing; committing the same edit gives that plan.
TEST_F(ServiceTest, ADryRunAnswersWithThePlanItWouldBe) {
  ASSERT_TRUE(Create(Experiment("exp")).ok());
  ASSERT_TRUE(Advance("exp", 1000).ok());
  const v1::PlanInfo before = Plan("exp");
  const v1::MissionInfo info_before = Get("exp");

  v1::AddGoalRequest add;
  add.set_mission_id("exp");
  add.set_literal("(sampled waypoint8)");
  add.set_dry_run(true);
  v1::AddGoalResponse would;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub_->AddGoal(&ctx, add, &would).ok());
  }
  ASSERT_EQ(would.goal().status(), v1::ADMITTED) << would.goal().reason();
  EXPECT_GT(would.plan_version(), before.version());
  EXPECT_EQ(would.plan().version(), would.plan_version());
  EXPECT_EQ(would.plan().now(), before.now());
  EXPECT_EQ(would.plan().policy_search(), before.policy_search());
  EXPECT_GT(would.plan().steps_size(), before.steps_size());
  EXPECT_GT(would.plan().links_size(), before.links_size());
  ASSERT_EQ(would.plan().goals_size(), before.goals_size() + 1);
  const v1::GoalInfo& new_goal = would.plan().goals(would.goal().id());
  EXPECT_EQ(new_goal.literal(), "(sampled waypoint8)");
  ASSERT_GE(new_goal.step(), 0);
  bool goal_step = false;
  for (const v1::StepInfo& s : would.plan().steps()) {
    if (s.id() == new_goal.step()) {
      goal_step = true;
      EXPECT_EQ(s.kind(), v1::GOAL);
      EXPECT_NE(s.policy().source(), v1::POLICY_SOURCE_UNSPECIFIED);  // converted as GetPlan does
      if (s.has_start_ub()) {
        EXPECT_LE(s.start_lb(), s.start_ub());
      }
    }
  }
  EXPECT_TRUE(goal_step) << "no goal step " << new_goal.step() << " in the dry run's plan";
  // Nothing changed.
  EXPECT_EQ(Plan("exp").SerializeAsString(), before.SerializeAsString());
  EXPECT_EQ(Get("exp").last_sequence(), info_before.last_sequence());

  // Committed: the plan the dry run showed.
  add.set_dry_run(false);
  v1::AddGoalResponse added;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub_->AddGoal(&ctx, add, &added).ok());
  }
  EXPECT_EQ(added.plan_version(), would.plan_version());
  const v1::PlanInfo committed = Plan("exp");
  EXPECT_EQ(committed.version(), would.plan().version());
  EXPECT_EQ(Outline(committed), Outline(would.plan()));

  // ChangeGoal's dry run: the plan with the goal changed; nothing changed.
  v1::ChangeGoalRequest change;
  change.set_mission_id("exp");
  change.set_goal_id(added.goal().id());
  change.set_priority(7);
  change.set_dry_run(true);
  v1::ChangeGoalResponse would_change;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub_->ChangeGoal(&ctx, change, &would_change).ok());
  }
  EXPECT_EQ(would_change.plan().version(), would_change.plan_version());
  EXPECT_GT(would_change.plan().version(), committed.version());
  ASSERT_GT(would_change.plan().goals_size(), added.goal().id());
  EXPECT_EQ(would_change.plan().goals(added.goal().id()).priority(), 7);
  EXPECT_GT(would_change.plan().steps_size(), 0);
  EXPECT_EQ(Plan("exp").version(), committed.version());

  // CancelGoal's dry run: the plan without the goal; nothing changed.
  v1::CancelGoalRequest cancel;
  cancel.set_mission_id("exp");
  cancel.set_goal_id(added.goal().id());
  cancel.set_dry_run(true);
  v1::CancelGoalResponse would_cancel;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub_->CancelGoal(&ctx, cancel, &would_cancel).ok());
  }
  EXPECT_EQ(would_cancel.plan().version(), would_cancel.plan_version());
  ASSERT_GT(would_cancel.plan().goals_size(), added.goal().id());
  EXPECT_EQ(would_cancel.plan().goals(added.goal().id()).status(), would_cancel.goal().status());
  EXPECT_LT(would_cancel.plan().steps_size(), committed.steps_size());
  EXPECT_EQ(Plan("exp").version(), committed.version());

  // A committed edit answers without a plan (GetPlan has it).
  EXPECT_EQ(added.plan().steps_size(), 0);
}

// Issue 14, defect 6: the health service answers for the service by its name as for "", and
// NOT_FOUND only for names it does not serve.
TEST_F(ServiceTest, HealthAnswersForTheServiceByName) {
  grpc::Status st;
  EXPECT_EQ(HealthCheck("", &st), 1) << st.error_message();
  EXPECT_EQ(HealthCheck("sextant.v1.Sextant", &st), 1)
      << grpc::StatusCode(st.error_code()) << " " << st.error_message();
  EXPECT_EQ(HealthCheck("no.such.Service", &st), -1);
  EXPECT_EQ(st.error_code(), grpc::NOT_FOUND);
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
