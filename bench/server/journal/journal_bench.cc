// The journal's costs: the latency of one durable (fsync'd) append, p50 and p99, and the time a
// restart takes to rebuild a mission from N journaled inputs (SextantServer::Start on the data
// dir: open, read, replay, listen).
//
//   build/bench/journal_bench --benchmark_counters_tabular=true
//
// The data dir is under $TMPDIR (default /tmp): its file system decides the fsync cost.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "grpcpp/grpcpp.h"
#include "server/journal/journal.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/support/proto_time.h"

namespace sextant::server {
namespace {

std::string TempDir(const std::string& name) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / absl::StrCat("sextant_", name, "_", ::getpid()))
          .string();
  std::filesystem::remove_all(dir);
  return dir;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_DurableAppend(benchmark::State& state) {
  const std::string dir = TempDir("journal_bench");
  auto journal = journal::Journal::Open(dir);
  if (!journal.ok()) {
    state.SkipWithError(std::string(journal.status().message()).c_str());
    return;
  }
  const std::string payload(static_cast<size_t>(state.range(0)), 'x');
  std::vector<double> micros;
  int64_t seq = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    absl::Status st = (*journal)->Append({"m", ++seq, "AddGoal", payload, seq, ""});
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!st.ok()) state.SkipWithError(std::string(st.message()).c_str());
  }
  std::sort(micros.begin(), micros.end());
  if (!micros.empty()) {
    state.counters["p50_us"] = micros[micros.size() / 2];
    state.counters["p99_us"] = micros[std::min(micros.size() - 1, micros.size() * 99 / 100)];
  }
  journal->reset();
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_DurableAppend)->Arg(64)->Arg(4096)->Iterations(1000)->UseRealTime();

// A SIMULATED paper mission with N journaled inputs (clock advances of one tick, a goal, and
// the vehicle's end reports), then restarts timed.
void BM_RestartReplay(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string dir = TempDir("replay_bench");
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.data_dir = dir;
  options.event_history = 1 << 20;
  {
    auto server = SextantServer::Start(options);
    if (!server.ok()) {
      state.SkipWithError(std::string(server.status().message()).c_str());
      return;
    }
    auto stub = v1::Sextant::NewStub(grpc::CreateChannel(
        absl::StrCat("127.0.0.1:", (*server)->port()), grpc::InsecureChannelCredentials()));
    v1::CreateMissionRequest create;
    const std::string auv = SEXTANT_EXAMPLES_DIR "/auv/";
    create.set_domain_pddl(ReadFile(auv + "domain.pddl"));
    create.set_problem_pddl(ReadFile(auv + "mission-12h.pddl"));
    create.mutable_config()->set_id("m");
    create.mutable_config()->mutable_clock()->set_mode(v1::SIMULATED);
    {
      grpc::ClientContext ctx;
      v1::CreateMissionResponse resp;
      grpc::Status st = stub->CreateMission(&ctx, create, &resp);
      if (!st.ok()) {
        state.SkipWithError(st.error_message().c_str());
        return;
      }
    }
    for (int i = 0; i < n; ++i) {
      grpc::ClientContext ctx;
      if (i == 5) {
        v1::AddGoalRequest goal;
        goal.set_mission_id("m");
        goal.set_literal("(sampled vent1)");
        v1::AddGoalResponse resp;
        stub->AddGoal(&ctx, goal, &resp);
        continue;
      }
      v1::GetPlanRequest get;
      get.set_mission_id("m");
      v1::GetPlanResponse plan;
      {
        grpc::ClientContext read;
        stub->GetPlan(&read, get, &plan);
      }
      v1::ReportObservationRequest obs;
      obs.set_mission_id("m");
      for (const v1::StepInfo& s : plan.plan().steps()) {
        if (s.kind() == v1::ACTION && s.has_started_at() && !s.has_ended_at() &&
            Ns(s.started_at()) + Ns(s.min_duration()) <= Ns(plan.plan().now())) {
          v1::Observation* o = obs.add_observations();
          o->set_kind(v1::OBSERVED_ENDED);
          o->set_step(s.id());
        }
      }
      if (obs.observations_size() > 0) {
        v1::ReportObservationResponse resp;
        stub->ReportObservation(&ctx, obs, &resp);
        continue;
      }
      v1::AdvanceClockRequest advance;
      advance.set_mission_id("m");
      advance.mutable_duration()->set_nanos(1);  // rounded up: one round
      v1::AdvanceClockResponse resp;
      stub->AdvanceClock(&ctx, advance, &resp);
    }
  }
  for (auto _ : state) {
    auto server = SextantServer::Start(options);
    if (!server.ok()) state.SkipWithError(std::string(server.status().message()).c_str());
    state.PauseTiming();
    server->reset();
    state.ResumeTiming();
  }
  state.counters["inputs"] = n;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RestartReplay)->Arg(10)->Arg(100)->Arg(600)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sextant::server

BENCHMARK_MAIN();
