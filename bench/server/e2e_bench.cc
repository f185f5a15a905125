// End to end on loopback, through the generated stubs and real TCP connections to an
// in-process sextantd:
//
// - AddGoal -> revised plan seen by a subscriber: the paper's experiment at 11:30 (vehicle
//   in transit, 4 goals), an operator adds "(sampled vent1)" (proactive); the time from sending
//   the AddGoal RPC until another client's dispatch stream receives the PlanChanged event of the
//   new plan version (the first event of the revised plan). Each iteration then cancels the
//   goal (untimed). Target: p99 < 5 ms. Each mission takes 10 edits (cancelled goals stay in
//   the plan as inactive steps, so the plan grows with every edit); BM_AddGoalAfterManyEdits
//   repeats the edit 500 times on one mission and shows that growth.
// - Observation throughput of one mission: a vehicle drives a mission from start to completion
//   on simulated time as fast as the server answers, reporting every action end
//   (ReportObservation, applied in a reaction round); items = observations.
//
//   build-rel/bench/server_e2e_bench --benchmark_counters_tabular=true

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/server/loopback.h"
#include "benchmark/benchmark.h"
#include "server/server.h"

namespace sextant::bench {
namespace {

constexpr int64_t kForever = INT64_MAX / 8;

std::unique_ptr<server::SextantServer> StartServer(benchmark::State& state) {
  server::ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.mission_limits.max_goals = 1 << 20;  // every iteration adds (and cancels) a goal
  auto server = server::SextantServer::Start(options);
  if (!server.ok()) {
    state.SkipWithError(std::string(server.status().message()).c_str());
    return nullptr;
  }
  return std::move(*server);
}

absl::Status Create(v1::Sextant::Stub* stub, const v1::CreateMissionRequest& request) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 120);
  v1::CreateMissionResponse resp;
  return FromGrpc(stub->CreateMission(&ctx, request, &resp), "CreateMission");
}

int64_t PublishedLastSequence(v1::Sextant::Stub* stub, const std::string& id) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::ListMissionsResponse list;
  if (!stub->ListMissions(&ctx, v1::ListMissionsRequest(), &list).ok()) return 0;
  for (const v1::MissionInfo& m : list.missions()) {
    if (m.id() == id) return m.last_sequence();
  }
  return 0;
}

// The paper's mission at 11:30 (vehicle in transit, 4 goals) on server `port` as mission `id`,
// with a subscriber that is known to be streaming: it starts from the last event published so
// far, which it has received (index 0) when this returns.
struct PaperMissionAt1130 {
  std::unique_ptr<v1::Sextant::Stub> vehicle_stub;
  std::unique_ptr<PlanVehicle> vehicle;
  std::unique_ptr<TimedSubscriber> watcher;
};

absl::StatusOr<PaperMissionAt1130> StartPaperMission(int port, v1::Sextant::Stub* operator_stub,
                                                     const std::string& id) {
  absl::StatusOr<v1::CreateMissionRequest> request =
      MissionRequest("mission-12h-surface1300.textproto", id);
  if (!request.ok()) return request.status();
  if (absl::Status st = Create(operator_stub, *request); !st.ok()) return st;
  PaperMissionAt1130 m;
  m.vehicle_stub = NewStub(port);
  m.vehicle = std::make_unique<PlanVehicle>(m.vehicle_stub.get(), id);
  absl::Status st = m.vehicle->Init();
  if (st.ok()) st = m.vehicle->RunUntil(210 * m.vehicle->resolution());  // 11:30
  if (!st.ok()) return st;
  // GetMission ran after every operation so far: the published snapshot is complete.
  const int64_t last = PublishedLastSequence(operator_stub, id);
  m.watcher = std::make_unique<TimedSubscriber>(test_support::LoopbackAddress(port), id, last);
  if (!m.watcher->WaitFor(last)) {
    return absl::DeadlineExceededError(absl::StrCat("mission ", id, ": the subscriber never started"));
  }
  return m;
}

// One edit: AddGoal "(sampled vent1)" (proactive) on mission `id`, the time until `watcher`
// receives the PlanChanged event of the new version (the first event of the revised plan),
// then a CancelGoal of it and its event (untimed). `seen`: the watcher's events already looked
// at, moved past the cancellation's event.
absl::Status TimedEdit(v1::Sextant::Stub* stub, const std::string& id, TimedSubscriber& watcher,
                       size_t& seen, double* to_event, double* rpc) {
  v1::AddGoalRequest add;
  add.set_mission_id(id);
  add.set_literal("(sampled vent1)");
  add.set_policy(v1::EARLIEST_START);
  v1::AddGoalResponse added;
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  const Clock::time_point t0 = Clock::now();
  grpc::Status rs = stub->AddGoal(&ctx, add, &added);
  const Clock::time_point t1 = Clock::now();
  if (!rs.ok() || added.goal().status() != v1::ADMITTED) {
    return absl::InternalError(absl::StrCat("AddGoal: ", rs.error_message(), added.goal().reason()));
  }
  const int64_t version = added.plan_version();
  const int64_t i = watcher.WaitFor(seen, [version](const v1::MissionEvent& e) {
    return e.has_plan_changed() && e.plan_changed().version() == version;
  });
  if (i < 0) return absl::InternalError("the subscriber never saw the revised plan");
  *to_event = std::chrono::duration<double>(watcher.received(i) - t0).count();
  *rpc = std::chrono::duration<double>(t1 - t0).count();
  // Back to the same goals for the next edit (untimed: manual time).
  v1::CancelGoalRequest cancel;
  cancel.set_mission_id(id);
  cancel.set_goal_id(added.goal().id());
  v1::CancelGoalResponse cancelled;
  grpc::ClientContext cctx;
  SetDeadline(&cctx);
  if (grpc::Status cs = stub->CancelGoal(&cctx, cancel, &cancelled); !cs.ok()) {
    return absl::InternalError(absl::StrCat("CancelGoal: ", cs.error_message()));
  }
  const int64_t back = cancelled.plan_version();
  const int64_t j = watcher.WaitFor(static_cast<size_t>(i) + 1, [back](const v1::MissionEvent& e) {
    return e.has_plan_changed() && e.plan_changed().version() == back;
  });
  if (j < 0) return absl::InternalError("the subscriber never saw the cancellation");
  seen = static_cast<size_t>(j) + 1;
  return absl::OkStatus();
}

void ReportEdits(benchmark::State& state, const std::vector<double>& to_event,
                 const std::vector<double>& rpc) {
  state.counters["p50_ms"] = Quantile(to_event, 0.5) * 1e3;
  state.counters["p99_ms"] = Quantile(to_event, 0.99) * 1e3;
  state.counters["max_ms"] = Quantile(to_event, 1.0) * 1e3;
  state.counters["rpc_p50_ms"] = Quantile(rpc, 0.5) * 1e3;
  state.counters["rpc_p99_ms"] = Quantile(rpc, 0.99) * 1e3;
}

// The measurement: edits of the paper mission's plan. A cancelled goal's steps stay in
// the plan as inactive history (4 timepoints per add/cancel), so one mission edited 500 times
// would end up measuring a plan 75 times the paper's; each mission here takes
// kEditsPerMission edits (its plan grows from 22 to 62 timepoints) before the next, driven to
// 11:30 untimed, takes over. BM_AddGoalAfterManyEdits below is the one-mission loop.
constexpr int kEditsPerMission = 10;

void BM_AddGoalToRevisedPlanEvent(benchmark::State& state) {
  std::unique_ptr<server::SextantServer> server = StartServer(state);
  if (server == nullptr) return;
  std::unique_ptr<v1::Sextant::Stub> operator_stub = NewStub(server->port());
  std::vector<double> to_event, rpc;
  std::unique_ptr<PaperMissionAt1130> mission;
  std::string id;
  size_t seen = 1;
  int64_t n = 0;
  for (auto _ : state) {
    if (n % kEditsPerMission == 0) {
      state.PauseTiming();
      if (mission) mission->watcher->Cancel();
      mission.reset();
      id = absl::StrCat("auv", n / kEditsPerMission);
      absl::StatusOr<PaperMissionAt1130> started =
          StartPaperMission(server->port(), operator_stub.get(), id);
      if (!started.ok()) {
        state.SkipWithError(std::string(started.status().message()).c_str());
        return;
      }
      mission = std::make_unique<PaperMissionAt1130>(std::move(*started));
      seen = 1;
      state.ResumeTiming();
    }
    ++n;
    double latency = 0, rpc_latency = 0;
    if (absl::Status st = TimedEdit(operator_stub.get(), id, *mission->watcher, seen, &latency,
                                    &rpc_latency);
        !st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
    state.SetIterationTime(latency);
    to_event.push_back(latency);
    rpc.push_back(rpc_latency);
  }
  ReportEdits(state, to_event, rpc);
  if (mission) mission->watcher->Cancel();
  mission.reset();
  server->Shutdown();
}
BENCHMARK(BM_AddGoalToRevisedPlanEvent)
    ->UseManualTime()
    ->Iterations(500)
    ->Unit(benchmark::kMillisecond);

// The same edit repeated on one mission: edit k sees the history of the k - 1 goals added and
// cancelled before it (the plan grows by 4 timepoints, 2 steps, 5 links per edit: 22 to 2022
// timepoints over 500 edits). first100/last100: p50 of the first and last 100 edits.
void BM_AddGoalAfterManyEdits(benchmark::State& state) {
  std::unique_ptr<server::SextantServer> server = StartServer(state);
  if (server == nullptr) return;
  std::unique_ptr<v1::Sextant::Stub> operator_stub = NewStub(server->port());
  absl::StatusOr<PaperMissionAt1130> mission =
      StartPaperMission(server->port(), operator_stub.get(), "auv");
  if (!mission.ok()) {
    state.SkipWithError(std::string(mission.status().message()).c_str());
    return;
  }
  std::vector<double> to_event, rpc;
  size_t seen = 1;
  for (auto _ : state) {
    double latency = 0, rpc_latency = 0;
    if (absl::Status st = TimedEdit(operator_stub.get(), "auv", *mission->watcher, seen,
                                    &latency, &rpc_latency);
        !st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
    state.SetIterationTime(latency);
    to_event.push_back(latency);
    rpc.push_back(rpc_latency);
  }
  ReportEdits(state, to_event, rpc);
  const size_t k = std::min<size_t>(100, to_event.size());
  state.counters["first100_p50_ms"] =
      Quantile(std::vector<double>(to_event.begin(), to_event.begin() + k), 0.5) * 1e3;
  state.counters["last100_p50_ms"] =
      Quantile(std::vector<double>(to_event.end() - k, to_event.end()), 0.5) * 1e3;
  mission->watcher->Cancel();
  server->Shutdown();
}
BENCHMARK(BM_AddGoalAfterManyEdits)
    ->UseManualTime()
    ->Iterations(500)
    ->Unit(benchmark::kMillisecond);

// A mission driven from start to completion; items: observations applied.
// Every goal proactive: the mission runs as fast as its actions allow.
void DriveMission(benchmark::State& state, const std::string& domain, const std::string& problem) {
  std::unique_ptr<server::SextantServer> server = StartServer(state);
  if (server == nullptr) return;
  std::unique_ptr<v1::Sextant::Stub> stub = NewStub(server->port());
  std::vector<double> report_latency;
  int64_t observations = 0, ticks = 0;
  int n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    v1::CreateMissionRequest request;
    request.set_domain_pddl(ReadFile(AuvPath(domain)));
    request.set_problem_pddl(ReadFile(AuvPath(problem)));
    const std::string id = absl::StrCat("m", n++);
    request.mutable_config()->set_id(id);
    request.mutable_config()->mutable_clock()->set_mode(v1::SIMULATED);
    request.mutable_config()->set_default_goal_policy(v1::EARLIEST_START);
    absl::Status st = Create(stub.get(), request);
    PlanVehicle vehicle(stub.get(), id);
    if (st.ok()) st = vehicle.Init();
    state.ResumeTiming();
    if (st.ok()) st = vehicle.RunUntil(kForever, &report_latency);
    if (!st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
    observations += vehicle.reported();
    ticks += vehicle.now() / std::max<int64_t>(1, vehicle.resolution());
  }
  state.SetItemsProcessed(observations);
  state.counters["obs_per_mission"] =
      benchmark::Counter(static_cast<double>(observations) / static_cast<double>(n));
  state.counters["ticks_per_mission"] =
      benchmark::Counter(static_cast<double>(ticks) / static_cast<double>(n));
  state.counters["report_p50_us"] = Quantile(report_latency, 0.5) * 1e6;
  state.counters["report_p99_us"] = Quantile(report_latency, 0.99) * 1e6;
  server->Shutdown();
}

void BM_ObservationThroughput_Experiment200(benchmark::State& state) {
  DriveMission(state, "domain.pddl", "experiment-200.pddl");
}
BENCHMARK(BM_ObservationThroughput_Experiment200)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_ObservationThroughput_W100G20(benchmark::State& state) {
  DriveMission(state, "domain.pddl", "generated/auv-w100-g20.pddl");
}
BENCHMARK(BM_ObservationThroughput_W100G20)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace sextant::bench

BENCHMARK_MAIN();
