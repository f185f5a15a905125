// The server's memory with 100 paper-size missions loaded (the paper's experiment mission,
// examples/auv/mission-12h-surface1300.textproto, 4 goals once Vent1 is added):
//
// - BM_ResidentWith100Missions/created: this process's resident size (VmRSS) with an in-process
//   sextantd holding 100 freshly created missions; and the increase over the empty server.
// - .../run_to_end: the same 100 missions each driven by a vehicle to completion on simulated
//   time, "(sampled vent1)" added at 11:30: every plan revised and executed, every event
//   history full (the worst case for a hosted mission). Target: under 200 MB.
// - BM_MissionMemoryBytes: Mission::MemoryBytes (the STN and the policy search) of one
//   mission, created directly (no gRPC), fresh and after the same run.
//
// Each resident-size figure in its own process (freed memory is not given back to the system):
//   build-rel/bench/server_memory_bench --benchmark_filter='Resident.*run_to_end:0'
//   build-rel/bench/server_memory_bench --benchmark_filter='Resident.*run_to_end:1'
//   build-rel/bench/server_memory_bench --benchmark_filter=MemoryBytes

#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/server/loopback.h"
#include "benchmark/benchmark.h"
#include "server/mission.h"
#include "server/plan_reviser.h"
#include "server/server.h"
#include "sextant/v1/sextant.pb.h"

namespace sextant::bench {
namespace {

constexpr int kMissions = 100;
constexpr char kPaperMission[] = "mission-12h-surface1300.textproto";

absl::Status AddVent1(v1::Sextant::Stub* stub, const std::string& id) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::AddGoalRequest r;
  r.set_mission_id(id);
  r.set_literal("(sampled vent1)");
  r.set_policy(v1::EARLIEST_START);
  v1::AddGoalResponse resp;
  return FromGrpc(stub->AddGoal(&ctx, r, &resp), "AddGoal");
}

// Creates the missions (and with `run`, drives each to completion), `threads` clients at once.
absl::Status Load(int port, bool run, int threads) {
  std::vector<absl::Status> status(threads);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      std::unique_ptr<v1::Sextant::Stub> stub = NewStub(port);
      for (int i = t; i < kMissions && status[t].ok(); i += threads) {
        const std::string id = absl::StrCat("auv", i);
        absl::StatusOr<v1::CreateMissionRequest> request = MissionRequest(kPaperMission, id);
        if (!request.ok()) {
          status[t] = request.status();
          break;
        }
        grpc::ClientContext ctx;
        SetDeadline(&ctx, 120);
        v1::CreateMissionResponse created;
        status[t] = FromGrpc(stub->CreateMission(&ctx, *request, &created), "CreateMission");
        if (!status[t].ok() || !run) continue;
        PlanVehicle vehicle(stub.get(), id);
        status[t] = vehicle.Init();
        if (status[t].ok()) status[t] = vehicle.RunUntil(210 * vehicle.resolution());
        if (status[t].ok()) status[t] = AddVent1(stub.get(), id);
        if (status[t].ok()) status[t] = vehicle.RunUntil(750 * vehicle.resolution());
      }
    });
  }
  for (std::thread& w : workers) w.join();
  for (const absl::Status& s : status) {
    if (!s.ok()) return s;
  }
  return absl::OkStatus();
}

void BM_ResidentWith100Missions(benchmark::State& state) {
  const bool run = state.range(0) != 0;
  for (auto _ : state) {
    server::ServerOptions options;
    options.listen = "127.0.0.1:0";
    auto server = server::SextantServer::Start(options);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    // The empty server after one call (gRPC's threads and buffers are up).
    {
      std::unique_ptr<v1::Sextant::Stub> stub = NewStub((*server)->port());
      grpc::ClientContext ctx;
      v1::ListMissionsResponse list;
      (void)stub->ListMissions(&ctx, v1::ListMissionsRequest(), &list);
    }
    const int64_t empty = ResidentBytes();
    absl::Status st = Load((*server)->port(), run, 2);
    if (!st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
    const int64_t loaded = ResidentBytes();
    state.counters["rss_MB"] = static_cast<double>(loaded) / (1 << 20);
    state.counters["empty_server_MB"] = static_cast<double>(empty) / (1 << 20);
    state.counters["per_mission_kB"] = static_cast<double>(loaded - empty) / kMissions / 1024;
    (*server)->Shutdown();
  }
}
BENCHMARK(BM_ResidentWith100Missions)
    ->ArgName("run_to_end")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// One mission without gRPC: its MemoryBytes, fresh and after running to the end (the vehicle
// reports each end at its planned time, Vent1 added at 11:30).
void BM_MissionMemoryBytes(benchmark::State& state) {
  absl::StatusOr<v1::CreateMissionRequest> request = MissionRequest(kPaperMission, "auv");
  if (!request.ok()) {
    state.SkipWithError(std::string(request.status().message()).c_str());
    return;
  }
  for (auto _ : state) {
    int64_t events = 0;
    absl::StatusOr<std::unique_ptr<server::Mission>> mission = server::Mission::Create(
        "auv", *request, server::MakeDefaultPlanReviser(),
        [&events](v1::MissionEvent&) { return ++events; });
    if (!mission.ok()) {
      state.SkipWithError(std::string(mission.status().message()).c_str());
      return;
    }
    server::Mission& m = **mission;
    state.counters["fresh_kB"] = static_cast<double>(m.MemoryBytes()) / 1024;
    // Execute as planned: each started action ends at start + min duration.
    const int64_t res = m.tick_period();  // one tick per minute
    bool added = false;
    std::vector<bool> reported;
    while (m.running() && m.now() < 750 * res) {
      if (!added && m.now() >= 210 * res) {
        v1::AddGoalRequest add;
        add.set_literal("(sampled vent1)");
        add.set_policy(v1::EARLIEST_START);
        v1::AddGoalResponse resp;
        (void)m.AddGoal(add, &resp);
        added = true;
      }
      v1::PlanInfo plan;
      m.FillPlan(&plan);
      v1::ReportObservationRequest obs;
      for (const v1::StepInfo& s : plan.steps()) {
        if (reported.size() <= static_cast<size_t>(s.id())) reported.resize(s.id() + 1, false);
        if (s.kind() == v1::ACTION && s.has_started_at() && !s.has_ended_at() &&
            !reported[s.id()] &&
            *m.codec().Get(s.started_at(), "") + *m.codec().Get(s.min_duration(), "") <
                m.now() + res) {
          reported[s.id()] = true;
          v1::Observation* o = obs.add_observations();
          o->set_kind(v1::OBSERVED_ENDED);
          o->set_step(s.id());
          m.codec().Put(*m.codec().Get(s.started_at(), "") + *m.codec().Get(s.min_duration(), ""),
                        o->mutable_at());
        }
      }
      if (obs.observations_size() > 0) (void)m.Observe(obs);
      m.AdvanceTo(m.now() + res);
    }
    state.counters["run_kB"] = static_cast<double>(m.MemoryBytes()) / 1024;
    state.counters["events"] = static_cast<double>(events);
    state.counters["completed"] = m.running() ? 0 : 1;
  }
}
BENCHMARK(BM_MissionMemoryBytes)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sextant::bench

BENCHMARK_MAIN();
