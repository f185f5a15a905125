// Restart time with and without mission snapshots (issue 16): 100 missions of 1000 journaled
// inputs each (the paper's 12-hour AUV mission on a SIMULATED clock: goal adds, changes and
// cancels, the vehicle's end reports, clock advances), in an SQLite journal; then the time
// from SextantServer::Start to every mission served (Start returns once every mission is
// back), on a journal with a snapshot every N records and on the same journal without them (a
// full replay, as before snapshots), alternately in the same run. Also: the live cost of an
// input, with and without the snapshot it triggers every N-th time, and a snapshot's size.
//
//   restart_bench [--missions 100] [--inputs 1000] [--every 100] [--runs 3] [--verbose 1]
//
// The 100 missions are copies of one driven mission (its records appended under 100 ids):
// driving 100 x 1000 inputs through the journal would take minutes of fsyncs and measure
// nothing more about restarts. Each copy replays as a mission of its own.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "google/protobuf/duration.pb.h"
#include "sextant/v1/sextant.pb.h"
#include "server/journal/journal.h"
#include "server/mission_host.h"
#include "server/plan_reviser.h"
#include "server/server.h"
#include "server/snapshot.h"
#include "spdlog/spdlog.h"

namespace sextant::server {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int64_t kNsPerMinute = 60'000'000'000;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int64_t Ns(const google::protobuf::Duration& d) {
  return d.seconds() * 1'000'000'000 + d.nanos();
}
google::protobuf::Duration Dur(int64_t ns) {
  google::protobuf::Duration d;
  d.set_seconds(ns / 1'000'000'000);
  d.set_nanos(static_cast<int32_t>(ns % 1'000'000'000));
  return d;
}

v1::CreateMissionRequest AuvRequest(const std::string& id) {
  const std::string dir = SEXTANT_EXAMPLES_DIR "/auv/";
  v1::CreateMissionRequest r;
  r.set_domain_pddl(ReadFile(dir + "domain.pddl"));
  r.set_problem_pddl(ReadFile(dir + "mission-12h.pddl"));
  r.set_domain_name("domain.pddl");
  r.set_problem_name("mission-12h.pddl");
  v1::MissionConfig* c = r.mutable_config();
  c->set_id(id);
  c->mutable_tick_period()->set_seconds(30);  // 1000 half-minute steps fit the 12 hours
  c->mutable_clock()->set_mode(v1::SIMULATED);
  c->set_time_unit(v1::MINUTE);
  c->set_start_clock_time("08:00");
  c->set_default_goal_policy(v1::LATEST_START);
  v1::GoalPolicy* p = c->add_goal_policies();
  p->set_literal("(sampled vent2)");
  p->set_policy(v1::EARLIEST_START);
  return r;
}

void OnThread(MissionHost& host, const std::function<void(Mission*)>& fn) {
  std::promise<void> ran;
  host.Run([&](Mission* m) { fn(m); });
  host.Run([&](Mission*) { ran.set_value(); });
  ran.get_future().wait();
}

// Input k of the workload, decided from the mission's plan and goals: every 25 inputs a goal
// is added, changed 10 inputs later and cancelled 10 after that, and one that cannot be met
// in time is refused (a refusal is planned again on replay too); the vehicle reports the ends
// that are due; otherwise the clock advances half a minute.
std::pair<std::string, std::unique_ptr<google::protobuf::Message>> NextInput(MissionHost& host,
                                                                             int k) {
  v1::PlanInfo plan;
  v1::ListGoalsResponse goals;
  OnThread(host, [&](Mission* m) {
    m->FillPlan(&plan);
    m->ListGoals(&goals);
  });
  const int phase = k % 25;
  int32_t last_added = -1;
  for (const v1::GoalInfo& g : goals.goals()) {
    if (g.name().rfind("extra-", 0) == 0) last_added = g.id();
  }
  if (phase == 0) {
    auto r = std::make_unique<v1::AddGoalRequest>();
    r->set_mission_id(host.id());
    r->set_literal(k % 50 == 0 ? "(sampled vent1)" : "(at auv1 vent1)");
    r->set_name(absl::StrCat("extra-", k));
    r->set_policy(v1::EARLIEST_START);
    return {"AddGoal", std::move(r)};
  }
  if (phase == 5) {  // a goal that cannot be met in time: refused after a full search
    auto r = std::make_unique<v1::AddGoalRequest>();
    r->set_mission_id(host.id());
    r->set_literal("(sampled vent1)");
    r->set_name(absl::StrCat("late-", k));
    *r->mutable_window()->mutable_latest() = Dur(Ns(plan.now()) + kNsPerMinute);
    return {"AddGoal", std::move(r)};
  }
  if (phase == 10 && last_added >= 0) {
    auto r = std::make_unique<v1::ChangeGoalRequest>();
    r->set_mission_id(host.id());
    r->set_goal_id(last_added);
    r->set_priority(2);
    *r->mutable_window()->mutable_latest() = Dur(Ns(plan.now()) + 240 * kNsPerMinute);
    return {"ChangeGoal", std::move(r)};
  }
  if (phase == 20 && last_added >= 0) {
    auto r = std::make_unique<v1::CancelGoalRequest>();
    r->set_mission_id(host.id());
    r->set_goal_id(last_added);
    return {"CancelGoal", std::move(r)};
  }
  auto obs = std::make_unique<v1::ReportObservationRequest>();
  obs->set_mission_id(host.id());
  for (const v1::StepInfo& s : plan.steps()) {
    if (s.kind() == v1::ACTION && s.has_started_at() && !s.has_ended_at() &&
        Ns(s.started_at()) + Ns(s.min_duration()) <= Ns(plan.now())) {
      v1::Observation* o = obs->add_observations();
      o->set_kind(v1::OBSERVED_ENDED);
      o->set_step(s.id());
      *o->mutable_at() = Dur(Ns(s.started_at()) + Ns(s.min_duration()));
    }
  }
  if (obs->observations_size() > 0) return {"ReportObservation", std::move(obs)};
  auto r = std::make_unique<v1::AdvanceClockRequest>();
  r->set_mission_id(host.id());
  *r->mutable_duration() = Dur(kNsPerMinute / 2);
  return {"AdvanceClock", std::move(r)};
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

struct Driven {
  std::vector<journal::Record> records;
  std::vector<double> plain_ms, snapshot_ms;  // input latency, without / with its snapshot
  std::vector<size_t> snapshot_bytes;
  std::string final_state;
  std::map<std::string, std::vector<double>> by_method;  // input latency per method
};

// One mission driven live (journal in `dir`, a snapshot every `every` records).
Driven Drive(const std::string& dir, int inputs, int64_t every) {
  Driven out;
  std::shared_ptr<journal::Journal> journal = std::move(*journal::Journal::Open(dir));
  MissionLimits limits;
  limits.snapshot_every_records = every;
  auto host = std::make_shared<MissionHost>("m", 4096, 1024, journal);
  std::promise<absl::Status> started;
  host->Start(AuvRequest("m"), MakeDefaultPlanReviser(),
              [&](const absl::Status& st) { started.set_value(st); }, limits);
  if (absl::Status st = started.get_future().get(); !st.ok()) {
    std::fprintf(stderr, "creation failed: %s\n", st.ToString().c_str());
    std::exit(1);
  }
  int64_t records = 1;        // the last journaled record's seq
  int64_t last_snapshot = 1;  // the last snapshot's (1: the creation)
  for (int k = 0; k < inputs; ++k) {
    auto [method, request] = NextInput(*host, k);
    const auto t0 = Clock::now();
    OnThread(*host, [&](Mission* m) {
      if (!host->BeforeInput(method, request->SerializeAsString(), absl::StrCat("r", k)).ok()) {
        return;
      }
      std::unique_ptr<google::protobuf::Message> response = NewInputResponse(method);
      (void)ApplyInput(*m, method, *request, response.get(), absl::StrCat("r", k));
      host->RefreshInfo();
    });  // waits for the snapshot too (written after the operation, on the mission's thread)
    const double ms = Seconds(Clock::now() - t0) * 1e3;
    out.by_method[method].push_back(ms);
    // MissionHost's rule (every input here is journaled: its request id is new).
    ++records;
    if (every > 0 && records - last_snapshot >= every) {
      out.snapshot_ms.push_back(ms);
      last_snapshot = ++records;
    } else {
      out.plain_ms.push_back(ms);
    }
  }
  v1::MissionInfo info;
  info.ParseFromString(host->InfoSnapshot());
  out.final_state = v1::MissionState_Name(info.state());
  host->Stop(absl::CancelledError("done"));
  host.reset();
  out.records = *journal->ReadAll();
  for (const journal::Record& r : out.records) {
    if (r.method == kSnapshotMethod) out.snapshot_bytes.push_back(r.payload.size());
  }
  return out;
}

// A data dir holding `copies` copies of `records` (missions m000, m001, ...).
void WriteCopies(const std::string& dir, const std::vector<journal::Record>& records,
                 int copies) {
  std::filesystem::remove_all(dir);
  std::unique_ptr<journal::Journal> journal = std::move(*journal::Journal::Open(dir));
  for (int c = 0; c < copies; ++c) {
    char id[16];
    std::snprintf(id, sizeof(id), "m%03d", c);
    for (journal::Record r : records) {
      r.mission = id;
      if (r.method == "CreateMission") {
        v1::CreateMissionRequest create;
        create.ParseFromString(r.payload);
        create.mutable_config()->set_id(id);
        r.payload = create.SerializeAsString();
      }
      if (absl::Status st = journal->Append(r); !st.ok()) {
        std::fprintf(stderr, "append: %s\n", st.ToString().c_str());
        std::exit(1);
      }
    }
  }
}

// `every` <= 0: a server that neither uses nor writes snapshots (a recovered mission would
// otherwise journal one at the end of its replay, and the next run would not replay whole).
double TimeStart(const std::string& dir, int64_t every) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.data_dir = dir;
  options.mission_limits.snapshot_every_records = every;
  const auto t0 = Clock::now();
  absl::StatusOr<std::unique_ptr<SextantServer>> server = SextantServer::Start(options);
  const double s = Seconds(Clock::now() - t0);
  if (!server.ok()) {
    std::fprintf(stderr, "start: %s\n", server.status().ToString().c_str());
    std::exit(1);
  }
  (*server)->Shutdown();
  return s;
}

int Main(int argc, char** argv) {
  int missions = 100, inputs = 1000, runs = 3;
  int64_t every = MissionLimits{}.snapshot_every_records;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int64_t v = std::atoll(argv[i + 1]);
    if (flag == "--missions") missions = static_cast<int>(v);
    else if (flag == "--inputs") inputs = static_cast<int>(v);
    else if (flag == "--every") every = v;
    else if (flag == "--runs") runs = static_cast<int>(v);
  }
  // --verbose 1: the server's own log (each mission's "recovered: N inputs replayed in S s").
  bool verbose = false;
  for (int i = 1; i + 1 < argc; i += 2) verbose = verbose || std::string(argv[i]) == "--verbose";
  spdlog::set_level(verbose ? spdlog::level::info : spdlog::level::warn);
  const std::string base =
      (std::filesystem::temp_directory_path() / absl::StrCat("sextant_restart_bench_", getpid()))
          .string();
  const auto t0 = Clock::now();
  Driven d = Drive(base + "/live", inputs, every);
  std::vector<journal::Record> full;
  for (const journal::Record& r : d.records) {
    if (r.method == kSnapshotMethod) continue;
    full.push_back(r);
    full.back().seq = static_cast<int64_t>(full.size());
  }
  std::printf("one mission driven: %d inputs in %.1f s, %zu records (%zu snapshots), final "
              "state %s\n",
              inputs, Seconds(Clock::now() - t0), d.records.size(), d.snapshot_bytes.size(),
              d.final_state.c_str());
  std::printf("input latency (live, journaled): p50 %.2f ms without a snapshot, %.2f ms with "
              "one (every %lld records; %zu samples)\n",
              Percentile(d.plain_ms, 0.5), Percentile(d.snapshot_ms, 0.5),
              static_cast<long long>(every), d.snapshot_ms.size());
  if (!d.snapshot_bytes.empty()) {
    std::printf("snapshot size: first %zu bytes, last %zu bytes, p50 %.0f bytes\n",
                d.snapshot_bytes.front(), d.snapshot_bytes.back(),
                Percentile(std::vector<double>(d.snapshot_bytes.begin(), d.snapshot_bytes.end()),
                           0.5));
  }
  for (const auto& [method, ms] : d.by_method) {
    std::printf("  %s: %zu inputs, p50 %.2f ms, max %.2f ms (live, with its fsync)\n",
                method.c_str(), ms.size(), Percentile(ms, 0.5), Percentile(ms, 1.0));
  }
  std::fflush(stdout);
  WriteCopies(base + "/with", d.records, missions);
  WriteCopies(base + "/without", full, missions);
  std::printf("journals written: %zu and %zu rows\n", d.records.size() * missions,
              full.size() * missions);
  std::fflush(stdout);
  std::vector<double> with, without;
  for (int r = 0; r < runs; ++r) {
    with.push_back(TimeStart(base + "/with", every));
    without.push_back(TimeStart(base + "/without", 0));
    std::printf("run %d: restart of %d missions x %d inputs: %.2f s with snapshots, %.2f s "
                "full replay\n",
                r + 1, missions, inputs, with.back(), without.back());
    std::fflush(stdout);
  }
  std::printf("restart p50: %.2f s with snapshots (every %lld records), %.2f s full replay; "
              "full replay per input %.3f ms (x%d missions on %u cores)\n",
              Percentile(with, 0.5), static_cast<long long>(every), Percentile(without, 0.5),
              Percentile(without, 0.5) * 1e3 / (static_cast<double>(missions) * inputs),
              missions, std::thread::hardware_concurrency());
  std::filesystem::remove_all(base);
  return 0;
}

}  // namespace
}  // namespace sextant::server

int main(int argc, char** argv) { return sextant::server::Main(argc, argv); }
