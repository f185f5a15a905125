// load_test: a bounded load test of sextantd on loopback (issue 8, "Load").
//
// An in-process server hosts several copies of the paper's experiment mission on accelerated
// clocks (they tick by themselves, paced so that none completes during the run). For the
// duration of the run:
//   - 50 clients: one vehicle per mission (it follows its mission's dispatch stream, executes
//     what is dispatched and reports every end, as sextant-vehicle-sim does) and operators that
//     add goals (real and dry run), cancel the ones they added and read plans;
//   - 100 dispatch subscribers spread over the missions, each reading its mission's stream from
//     sequence 1 (resuming with from_sequence when dropped).
// Then every mission is ended and every stream must end. Checked: each subscriber's sequence
// numbers are contiguous (nothing lost, nothing twice) and every subscriber of a mission got
// exactly the same events as every other (count and content hash) up to the mission's last
// sequence number; no call failed other than goals refused; nothing deadlocked (every call has
// a deadline, the whole run a watchdog). Reported: RPC latencies (p50/p99/max) per method,
// and the lag of clock ticks at the subscribers (p50/p99) relative to the missions' clocks.
//
//   load_test [--seconds N] [--missions M] [--clients C] [--subscribers S] [--think-ms T]
//   SEXTANT_LOAD_SECONDS=10 load_test      # the default duration is 60 s
// Exit status: 0 all checks passed, 1 a check failed, 2 bad usage, 3 watchdog (hang).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "bench/server/loopback.h"
#include "server/server.h"
#include "tests/support/proto_time.h"

namespace sextant::bench {
namespace {

struct Options {
  double seconds = 60;
  int missions = 5;
  int clients = 50;  // vehicles (one per mission) + operators
  int subscribers = 100;
  int think_ms = 10;  // an operator's pause between calls
};

// RPC latencies by method, from every client thread.
class Latencies {
 public:
  void Add(const std::string& method, double seconds) {
    std::lock_guard<std::mutex> l(mu_);
    by_method_[method].push_back(seconds);
  }
  std::map<std::string, std::vector<double>> Take() {
    std::lock_guard<std::mutex> l(mu_);
    return by_method_;
  }

 private:
  std::mutex mu_;
  std::map<std::string, std::vector<double>> by_method_;
};

struct Failures {
  std::mutex mu;
  std::vector<std::string> messages;
  void Add(const std::string& m) {
    std::lock_guard<std::mutex> l(mu);
    if (messages.size() < 50) messages.push_back(m);
  }
  size_t count() {
    std::lock_guard<std::mutex> l(mu);
    return messages.size();
  }
};

uint64_t Fnv1a(uint64_t h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// One subscriber's view of its mission's stream.
struct StreamResult {
  int mission = 0;
  int64_t events = 0;
  int64_t last_sequence = 0;
  uint64_t hash = 1469598103934665603ull;
  int drops = 0;
  int resumes = 0;
  int gaps = 0;  // a sequence number that was not last + 1
  grpc::Status final_status;
  std::vector<double> tick_lag;  // arrival - mission time / ticks per second (relative)
  int64_t overdue = 0;
  int64_t refused_observations = 0;
};

// Reads `mission`'s stream from 1 until it ends, resuming after drops. `on_event` (may be
// null) sees each event once, in order.
void Subscribe(int port, const std::string& mission, double ticks_per_second, StreamResult* out,
               const std::function<void(const v1::MissionEvent&)>& on_event = nullptr) {
  std::unique_ptr<v1::Sextant::Stub> stub = NewStub(port);
  int64_t next = 1;
  double lag_base = 1e300;
  std::vector<double> raw_lag;
  for (int attempt = 0; attempt < 100; ++attempt) {
    grpc::ClientContext ctx;
    v1::WatchRequest req;
    req.set_mission_id(mission);
    req.set_from_sequence(next);
    auto reader = stub->Watch(&ctx, req);
    v1::MissionEvent e;
    while (reader->Read(&e)) {
      const double arrival =
          std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
      if (e.sequence() != next) ++out->gaps;
      next = e.sequence() + 1;
      ++out->events;
      out->last_sequence = e.sequence();
      out->hash = Fnv1a(out->hash, e.SerializeAsString());
      if (e.has_clock() && ticks_per_second > 0) {
        const double offset = arrival - static_cast<double>(Ns(e.clock().now())) / ticks_per_second;
        lag_base = std::min(lag_base, offset);
        raw_lag.push_back(offset);
      }
      if (e.has_overdue()) ++out->overdue;
      if (e.has_observation() && !e.observation().ok()) ++out->refused_observations;
      if (on_event) on_event(e);
    }
    grpc::Status st = reader->Finish();
    out->final_status = st;
    if (st.error_code() == grpc::RESOURCE_EXHAUSTED) {
      ++out->drops;
      ++out->resumes;
      continue;  // resume from next: the events queued before the drop were all delivered
    }
    break;
  }
  for (double v : raw_lag) out->tick_lag.push_back(v - lag_base);
}

template <typename Req, typename Resp>
grpc::Status Timed(Latencies& lat, const std::string& method,
                   grpc::Status (v1::Sextant::Stub::*call)(grpc::ClientContext*, const Req&, Resp*),
                   v1::Sextant::Stub* stub, const Req& req, Resp* resp) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 10);  // a hang, not a slow call
  const Clock::time_point t0 = Clock::now();
  grpc::Status st = (stub->*call)(&ctx, req, resp);
  lat.Add(method, std::chrono::duration<double>(Clock::now() - t0).count());
  return st;
}

int Run(const Options& o) {
  server::ServerOptions so;
  so.listen = "127.0.0.1:0";
  so.mission_limits.max_goals = 1 << 20;  // operators add and cancel goals all along
  auto server = server::SextantServer::Start(so);
  if (!server.ok()) {
    std::fprintf(stderr, "load_test: %s\n", std::string(server.status().message()).c_str());
    return 1;
  }
  const int port = (*server)->port();
  // Paced so that the 12-hour missions cover about 11 hours in the run: none completes.
  const double minutes_per_second = 660.0 / o.seconds;
  std::unique_ptr<v1::Sextant::Stub> admin = NewStub(port);
  double ticks_per_second = 0;
  for (int m = 0; m < o.missions; ++m) {
    absl::StatusOr<v1::CreateMissionRequest> request =
        MissionRequest("mission-12h-surface1300.textproto", absl::StrCat("auv", m));
    if (!request.ok()) {
      std::fprintf(stderr, "load_test: %s\n", std::string(request.status().message()).c_str());
      return 1;
    }
    request->mutable_config()->mutable_clock()->set_mode(v1::ACCELERATED);
    request->mutable_config()->mutable_clock()->set_time_scale(minutes_per_second);
    grpc::ClientContext ctx;
    SetDeadline(&ctx, 60);
    v1::CreateMissionResponse resp;
    grpc::Status st = admin->CreateMission(&ctx, *request, &resp);
    if (!st.ok()) {
      std::fprintf(stderr, "load_test: CreateMission: %s\n", st.error_message().c_str());
      return 1;
    }
    // Mission nanoseconds per wall second.
    ticks_per_second = minutes_per_second * 60e9;
  }

  Latencies lat;
  Failures failures;
  std::atomic<bool> stop{false};
  std::atomic<int64_t> goals_added{0}, goals_refused{0}, dry_runs{0}, cancels{0}, reports{0};
  std::vector<StreamResult> subs(o.subscribers), vehicle_streams(o.missions);
  std::vector<std::thread> threads;

  // Watchdog: a run that does not finish well after its time is a hang.
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    const Clock::time_point limit =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(o.seconds + 120));
    while (!finished && Clock::now() < limit) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!finished) {
      std::fprintf(stderr, "load_test: WATCHDOG: not finished %g s after the end of the run\n", 120.0);
      std::fflush(stderr);
      std::_Exit(3);
    }
  });

  for (int s = 0; s < o.subscribers; ++s) {
    subs[s].mission = s % o.missions;
    threads.emplace_back([&, s] {
      Subscribe(port, absl::StrCat("auv", subs[s].mission), ticks_per_second, &subs[s]);
    });
  }
  // Vehicles: one per mission, driven by its own dispatch stream.
  for (int m = 0; m < o.missions; ++m) {
    vehicle_streams[m].mission = m;
    threads.emplace_back([&, m] {
      const std::string id = absl::StrCat("auv", m);
      std::unique_ptr<v1::Sextant::Stub> stub = NewStub(port);
      std::map<int32_t, int64_t> running;  // step -> end
      std::map<int32_t, bool> started;
      int64_t now = 0;
      const int64_t tick = static_cast<int64_t>(ticks_per_second / minutes_per_second);  // 1 min
      Subscribe(port, id, ticks_per_second, &vehicle_streams[m], [&](const v1::MissionEvent& e) {
        now = std::max(now, Ns(e.now()));
        if (e.has_decision() && e.decision().action() == v1::DISPATCH &&
            e.decision().happening() == v1::START && e.decision().has_min_duration() &&
            !started[e.decision().step()]) {
          started[e.decision().step()] = true;
          running[e.decision().step()] = Ns(e.decision().at()) + Ns(e.decision().min_duration());
        }
        std::vector<std::pair<int64_t, int32_t>> due;
        for (auto it = running.begin(); it != running.end();) {
          if (it->second < now + tick) {
            due.emplace_back(it->second, it->first);
            it = running.erase(it);
          } else {
            ++it;
          }
        }
        std::sort(due.begin(), due.end());
        for (const auto& [end, step] : due) {
          v1::ReportObservationRequest req;
          req.set_mission_id(id);
          v1::Observation* ob = req.add_observations();
          ob->set_kind(v1::OBSERVED_ENDED);
          ob->set_step(step);
          *ob->mutable_at() = Nanos(end);
          v1::ReportObservationResponse resp;
          grpc::Status st = Timed(lat, "ReportObservation", &v1::Sextant::Stub::ReportObservation,
                                  stub.get(), req, &resp);
          ++reports;
          // After the missions are ended, a report is rightly refused.
          if (!st.ok() && !stop) {
            failures.Add(absl::StrCat(id, ": ReportObservation step ", step, ": ",
                                      st.error_message()));
          }
        }
      });
    });
  }
  // Operators.
  const int operators = std::max(0, o.clients - o.missions);
  for (int c = 0; c < operators; ++c) {
    threads.emplace_back([&, c] {
      const std::string id = absl::StrCat("auv", c % o.missions);
      std::unique_ptr<v1::Sextant::Stub> stub = NewStub(port);
      std::mt19937 rng(1000 + c);  // fixed seeds: the same mix of calls every run
      static const char* kLiterals[] = {"(sampled vent1)", "(sampled vent2)", "(at auv1 vent1)"};
      std::vector<int32_t> mine;
      while (!stop) {
        const int op = static_cast<int>(rng() % 10);
        if (op < 4 || (op < 7 && mine.empty())) {
          v1::AddGoalRequest req;
          req.set_mission_id(id);
          req.set_literal(kLiterals[rng() % 3]);
          req.set_policy(rng() % 2 ? v1::EARLIEST_START : v1::LATEST_START);
          req.set_dry_run(op % 2 == 1);
          v1::AddGoalResponse resp;
          grpc::Status st = Timed(lat, req.dry_run() ? "AddGoal(dry run)" : "AddGoal",
                                  &v1::Sextant::Stub::AddGoal, stub.get(), req, &resp);
          if (st.ok()) {
            if (req.dry_run()) {
              ++dry_runs;
            } else {
              ++goals_added;
              mine.push_back(resp.goal().id());
            }
          } else if (st.error_code() == grpc::FAILED_PRECONDITION) {
            ++goals_refused;
          } else {
            failures.Add(absl::StrCat(id, ": AddGoal ", req.literal(), ": code ",
                                      st.error_code(), ": ", st.error_message()));
          }
        } else if (op < 7) {
          v1::CancelGoalRequest req;
          req.set_mission_id(id);
          req.set_goal_id(mine.back());
          mine.pop_back();
          v1::CancelGoalResponse resp;
          grpc::Status st =
              Timed(lat, "CancelGoal", &v1::Sextant::Stub::CancelGoal, stub.get(), req, &resp);
          if (st.ok()) {
            ++cancels;
          } else if (st.error_code() != grpc::FAILED_PRECONDITION) {  // e.g. already achieved
            failures.Add(absl::StrCat(id, ": CancelGoal: code ", st.error_code(), ": ",
                                      st.error_message()));
          }
        } else {
          v1::GetPlanRequest req;
          req.set_mission_id(id);
          v1::GetPlanResponse resp;
          grpc::Status st = Timed(lat, "GetPlan", &v1::Sextant::Stub::GetPlan, stub.get(), req, &resp);
          if (!st.ok()) failures.Add(absl::StrCat(id, ": GetPlan: ", st.error_message()));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(o.think_ms));
      }
    });
  }

  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  stop = true;
  // End every mission: its streams drain and end with OK.
  std::vector<int64_t> last_sequence(o.missions, 0);
  for (int m = 0; m < o.missions; ++m) {
    v1::EndMissionRequest req;
    req.set_mission_id(absl::StrCat("auv", m));
    v1::EndMissionResponse resp;
    grpc::Status st = Timed(lat, "EndMission", &v1::Sextant::Stub::EndMission, admin.get(), req, &resp);
    if (!st.ok()) failures.Add(absl::StrCat("EndMission auv", m, ": ", st.error_message()));
  }
  for (std::thread& t : threads) t.join();
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::ListMissionsResponse list;
    if (admin->ListMissions(&ctx, v1::ListMissionsRequest(), &list).ok()) {
      for (const v1::MissionInfo& info : list.missions()) {
        int m = -1;
        if (absl::SimpleAtoi(info.id().substr(3), &m) && m >= 0 && m < o.missions) {
          last_sequence[m] = info.last_sequence();
        }
      }
    }
  }
  (*server)->Shutdown();
  finished = true;
  watchdog.join();

  // ---- checks -------------------------------------------------------------------------
  int64_t total_events = 0, drops = 0, overdue = 0, refused_obs = 0;
  std::vector<double> lag;
  std::vector<const StreamResult*> all;
  for (const StreamResult& s : subs) all.push_back(&s);
  for (const StreamResult& s : vehicle_streams) all.push_back(&s);
  std::vector<uint64_t> mission_hash(o.missions, 0);
  std::vector<bool> hash_set(o.missions, false);
  for (size_t i = 0; i < all.size(); ++i) {
    const StreamResult& s = *all[i];
    const std::string who = i < subs.size() ? absl::StrCat("subscriber ", i)
                                            : absl::StrCat("vehicle ", i - subs.size());
    total_events += s.events;
    drops += s.drops;
    lag.insert(lag.end(), s.tick_lag.begin(), s.tick_lag.end());
    if (s.gaps > 0) failures.Add(absl::StrCat(who, ": ", s.gaps, " sequence gaps or repeats"));
    if (!s.final_status.ok()) {
      failures.Add(absl::StrCat(who, ": stream ended with code ", s.final_status.error_code(),
                                ": ", s.final_status.error_message()));
    }
    if (s.last_sequence != last_sequence[s.mission] || s.events != last_sequence[s.mission]) {
      failures.Add(absl::StrCat(who, " (auv", s.mission, "): got ", s.events,
                                " events up to #", s.last_sequence, "; the mission published ",
                                last_sequence[s.mission]));
    }
    if (!hash_set[s.mission]) {
      hash_set[s.mission] = true;
      mission_hash[s.mission] = s.hash;
    } else if (mission_hash[s.mission] != s.hash) {
      failures.Add(absl::StrCat(who, " (auv", s.mission, "): events differ from another subscriber's"));
    }
  }
  for (const StreamResult& s : vehicle_streams) {
    overdue += s.overdue;
    refused_obs += s.refused_observations;
  }

  std::printf("load_test: %g s, %d missions (accelerated, %.1f mission min/s), %d clients "
              "(%d vehicles, %d operators, think %d ms), %d subscribers\n",
              o.seconds, o.missions, minutes_per_second, o.clients, o.missions, operators,
              o.think_ms, o.subscribers);
  int64_t published = 0;
  for (int64_t s : last_sequence) published += s;
  std::printf("  events published %" PRId64 ", delivered %" PRId64
              " (all streams), subscriber drops %" PRId64 " (resumed)\n",
              published, total_events, drops);
  std::printf("  goals added %" PRId64 ", refused %" PRId64 ", dry runs %" PRId64
              ", cancelled %" PRId64 "; observations reported %" PRId64
              " (refused when applied %" PRId64 "); overdue events %" PRId64 "\n",
              goals_added.load(), goals_refused.load(), dry_runs.load(), cancels.load(),
              reports.load(), refused_obs, overdue);
  std::printf("  %-20s %8s %10s %10s %10s\n", "latency (ms)", "calls", "p50", "p99", "max");
  for (const auto& [method, v] : lat.Take()) {
    std::printf("  %-20s %8zu %10.3f %10.3f %10.3f\n", method.c_str(), v.size(),
                Quantile(v, 0.5) * 1e3, Quantile(v, 0.99) * 1e3, Quantile(v, 1.0) * 1e3);
  }
  std::printf("  %-20s %8zu %10.3f %10.3f %10.3f\n", "tick lag at subscr.", lag.size(),
              Quantile(lag, 0.5) * 1e3, Quantile(lag, 0.99) * 1e3, Quantile(lag, 1.0) * 1e3);
  std::printf("  resident size %.1f MB\n", static_cast<double>(ResidentBytes()) / (1 << 20));
  if (failures.count() > 0) {
    std::printf("FAILED: %zu problem(s):\n", failures.count());
    for (const std::string& m : failures.messages) std::printf("  %s\n", m.c_str());
    return 1;
  }
  std::printf("PASSED: every subscriber got every event once, in order; nothing hung\n");
  return 0;
}

bool ParseArgs(int argc, char** argv, Options* o) {
  if (const char* env = std::getenv("SEXTANT_LOAD_SECONDS"); env != nullptr && *env != '\0') {
    if (!absl::SimpleAtod(env, &o->seconds) || o->seconds <= 0) {
      std::fprintf(stderr, "load_test: SEXTANT_LOAD_SECONDS: '%s' is not a positive number\n", env);
      return false;
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: load_test [--seconds N] [--missions M] [--clients C] [--subscribers S] "
                  "[--think-ms T]\n(SEXTANT_LOAD_SECONDS sets the default duration, else 60)\n");
      std::exit(0);
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "load_test: %s needs a value\n", a.c_str());
      return false;
    }
    const std::string v = argv[++i];
    bool ok = false;
    if (a == "--seconds") ok = absl::SimpleAtod(v, &o->seconds) && o->seconds > 0;
    else if (a == "--missions") ok = absl::SimpleAtoi(v, &o->missions) && o->missions > 0;
    else if (a == "--clients") ok = absl::SimpleAtoi(v, &o->clients) && o->clients > 0;
    else if (a == "--subscribers") ok = absl::SimpleAtoi(v, &o->subscribers) && o->subscribers >= 0;
    else if (a == "--think-ms") ok = absl::SimpleAtoi(v, &o->think_ms) && o->think_ms >= 0;
    if (!ok) {
      std::fprintf(stderr, "load_test: bad option %s %s\n", a.c_str(), v.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace
}  // namespace sextant::bench

int main(int argc, char** argv) {
  sextant::bench::Options o;
  if (!sextant::bench::ParseArgs(argc, argv, &o)) return 2;
  return sextant::bench::Run(o);
}
