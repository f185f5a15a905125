// Executive tick cost on plans with contingent steps (issue 13) against the same missions
// under today's model, in the same run: a plan with contingent steps is dispatched by the
// dynamic-control limits (executive/dispatch_limits.h), recomputed by a DC check (stn/stnu.h)
// on the first tick after every execution (a dispatch or an observed end).
//
//   RunToEnd/<mission>/<model>/<policy>   one whole mission, tick by tick, from 08:00 (tick 0)
//       until the executive is done: every end reported by the vehicle at its nominal
//       duration (within the bounds of both models: no repair in either), one tick a minute,
//       an end learnt at the next tick (observation delay one tick). Each tick is timed (wall
//       and thread CPU); counters per tick, over every iteration:
//         tick_us / tick_cpu_us           mean
//         tick_p50_us, tick_p99_us, tick_max_us, tick_cpu_p99_us
//         event_tick_us / event_tick_cpu_us   mean over the ticks after an execution (those
//                                      that recompute the limits); quiet_tick_us the others
//         ticks, event_ticks, dc_checks (per run)
//     mission paper: examples/auv/mission-12h-surface1300.pddl planned by the planner; model
//       today: the domain's fixed durations; contingent: every `go` 90%-110%, every `sample`
//       90%-130% (examples/auv/mission-12h-surface1300-contingent.textproto), 1000 ticks a
//       minute.
//     mission chain1000: executive/sim/auv_plans.h's chain of about 1000 steps (ScaledSpec, 496
//       waypoints, 2 vents), built by hand; contingent: every action within +-10%
//       (ChainSpec::contingent_spread); one tick per time unit.
//
//   cmake --build build-release-dc --target dispatch_dc_bench && build-release-dc/bench/dispatch_dc_bench

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "executive/executive.h"
#include "executive/sim/auv_plans.h"
#include "executive/sim/pddl_mission.h"
#include "planner/uncertainty.h"

namespace sextant::executive {
namespace {

struct MissionPlan {
  planner::Plan plan;
  std::vector<Time> nominal;  // by ActionId
  Time period = 1;            // one tick (one minute of the mission)
  std::string error;
};

MissionPlan PaperMission(bool contingent) {
  MissionPlan m;
  const std::string dir = std::string(SEXTANT_SOURCE_DIR) + "/examples/auv/";
  std::vector<planner::ContingentRule> rules;
  if (contingent) rules = {{"go", 90, 110, "bench go"}, {"sample", 90, 130, "bench sample"}};
  auto planned =
      sim::PlanPddlMission(dir + "domain.pddl", dir + "mission-12h-surface1300.pddl", rules);
  if (!planned.ok()) {
    m.error = std::string(planned.status().message());
    return m;
  }
  m.plan = std::move(planned->plan);
  m.nominal = std::move(planned->nominal_durations);
  m.period = planned->resolution;
  return m;
}

MissionPlan ChainMission(bool contingent) {
  MissionPlan m;
  sim::ChainSpec spec = sim::ScaledSpec(1000);
  if (contingent) spec.contingent_spread = 0.1;
  auto chain = sim::BuildChainPlan(spec);
  if (!chain.ok()) {
    m.error = std::string(chain.status().message());
    return m;
  }
  m.plan = std::move(chain->plan);
  m.nominal = std::move(chain->nominal_durations);
  return m;
}

double ThreadMicros() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

struct TickTimes {
  std::vector<double> wall_us, cpu_us;
  std::vector<bool> event;  // the tick followed an execution
  int64_t runs = 0, dc_checks = 0, unfinished = 0, errors = 0;
};

// One mission from tick 0 until the executive is done (or `limit` ticks).
absl::Status RunOnce(const MissionPlan& m, const char* policy, int64_t limit, TickTimes* out) {
  ExecutiveOptions options;
  options.tick_period = m.period;
  options.observation_delay = m.period;
  planner::Plan plan = m.plan;
  plan.observation_delay = m.period;
  auto search = MakePolicySearch(policy);
  if (!search.ok()) return search.status();
  auto exec = Executive::Create(std::move(plan), *std::move(search), options);
  if (!exec.ok()) return exec.status();
  SimulatedClock clock(m.period);
  std::vector<std::pair<Time, StepId>> running;  // (end, step)
  bool executed = true;                          // the first tick binds the limits
  int64_t ticks = 0;
  for (; ticks < limit && !(*exec)->Done(); ++ticks) {
    const executive::Tick tick = clock.Next();
    for (auto it = running.begin(); it != running.end();) {
      if (it->first <= tick.now) {
        if (!(*exec)->Observe({it->second, ObservationKind::kEnded, it->first}).ok()) {
          ++out->errors;
        }
        executed = true;
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    const double c0 = ThreadMicros();
    const auto t0 = std::chrono::steady_clock::now();
    absl::StatusOr<TickResult> r = (*exec)->Tick(tick);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = ThreadMicros();
    if (!r.ok()) return r.status();
    out->wall_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    out->cpu_us.push_back(c1 - c0);
    out->event.push_back(executed);
    out->errors += static_cast<int64_t>(r->errors.size());
    executed = false;
    const planner::Plan& p = (*exec)->plan();
    for (const Decision& d : r->decisions) {
      if (d.action != DecisionAction::kDispatch) continue;
      executed = true;
      if (d.happening != Happening::kStart || d.step < 0) continue;
      const planner::Step& s = p.steps[d.step];
      if (s.kind != planner::StepKind::kAction || s.start == s.end) continue;
      if ((*exec)->role(s.end) != TimepointRole::kContingent) continue;
      const Time n = s.action < static_cast<planner::ActionId>(m.nominal.size())
                         ? m.nominal[s.action]
                         : p.task->actions[s.action].min_duration;
      running.emplace_back(d.at + n, d.step);
    }
  }
  ++out->runs;
  out->dc_checks += (*exec)->limits().checks();
  out->unfinished += (*exec)->Done() ? 0 : 1;
  return absl::OkStatus();
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double Pct(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

void BM_RunToEnd(benchmark::State& state, bool chain, bool contingent, const char* policy) {
  const MissionPlan m = chain ? ChainMission(contingent) : PaperMission(contingent);
  if (!m.error.empty()) {
    state.SkipWithError(m.error.c_str());
    return;
  }
  TickTimes times;
  for (auto _ : state) {
    if (absl::Status st = RunOnce(m, policy, 1000000, &times); !st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
  }
  std::vector<double> event_wall, event_cpu, quiet_wall, quiet_cpu;
  for (size_t i = 0; i < times.wall_us.size(); ++i) {
    (times.event[i] ? event_wall : quiet_wall).push_back(times.wall_us[i]);
    (times.event[i] ? event_cpu : quiet_cpu).push_back(times.cpu_us[i]);
  }
  const double runs = static_cast<double>(std::max<int64_t>(1, times.runs));
  state.counters["tick_us"] = Mean(times.wall_us);
  state.counters["tick_cpu_us"] = Mean(times.cpu_us);
  state.counters["tick_p50_us"] = Pct(times.wall_us, 0.5);
  state.counters["tick_p99_us"] = Pct(times.wall_us, 0.99);
  state.counters["tick_cpu_p99_us"] = Pct(times.cpu_us, 0.99);
  state.counters["tick_max_us"] = Pct(times.wall_us, 1.0);
  state.counters["event_tick_us"] = Mean(event_wall);
  state.counters["event_tick_cpu_us"] = Mean(event_cpu);
  state.counters["quiet_tick_us"] = Mean(quiet_wall);
  state.counters["quiet_tick_cpu_us"] = Mean(quiet_cpu);
  state.counters["ticks"] = static_cast<double>(times.wall_us.size()) / runs;
  state.counters["event_ticks"] = static_cast<double>(event_wall.size()) / runs;
  state.counters["dc_checks"] = static_cast<double>(times.dc_checks) / runs;
  state.counters["unfinished"] = static_cast<double>(times.unfinished);
  state.counters["errors"] = static_cast<double>(times.errors);
  int64_t steps = 0, contingent_steps = 0;
  for (const planner::Step& s : m.plan.steps) {
    if (!s.active || s.kind != planner::StepKind::kAction) continue;
    ++steps;
    contingent_steps += m.plan.task->actions[s.action].contingent ? 1 : 0;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["contingent_steps"] = static_cast<double>(contingent_steps);
}

int Register() {
  for (const char* policy : {"paper", "temporal", "deferred"}) {
    for (bool contingent : {false, true}) {
      const char* model = contingent ? "contingent" : "today";
      benchmark::RegisterBenchmark(absl::StrCat("RunToEnd/paper/", model, "/", policy).c_str(),
                                   BM_RunToEnd, false, contingent, policy)
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const char* policy : {"paper", "temporal"}) {
    for (bool contingent : {false, true}) {
      const char* model = contingent ? "contingent" : "today";
      benchmark::RegisterBenchmark(
          absl::StrCat("RunToEnd/chain1000/", model, "/", policy).c_str(), BM_RunToEnd, true,
          contingent, policy)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
  return 0;
}
const int registered = Register();

}  // namespace
}  // namespace sextant::executive

BENCHMARK_MAIN();
