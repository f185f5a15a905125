// Executive tick cost on plans with contingent steps (issue 13) against the same missions
// under today's model, in the same run: a plan with contingent steps is dispatched by the
// dynamic-control limits (executive/dispatch_limits.h), recomputed by a DC check (stn/stnu.h)
// on the first tick after every execution (a dispatch or an observed end).
//
//   RunToEnd/<mission>/<model>/<policy>   one whole mission, tick by tick, from 08:00 (tick 0)
//       until the executive is done: every end reported by the vehicle at its nominal
//       duration (within the bounds of every model: no repair in any), one tick a minute.
//       Every decision round is timed (wall and thread CPU); counters per round, over every
//       iteration:
//         tick_us / tick_cpu_us, tick_p50_us, tick_p99_us, tick_cpu_p99_us, tick_max_us
//         first_tick_us / _cpu_us   the mission's first tick (binds the plan; the first DC
//                                   check of the whole plan)
//         event_tick_us / _cpu_us   the other rounds that follow an execution (a dispatch or
//                                   an observed end: those recompute the limits)
//         quiet_tick_us / _cpu_us   the rest
//         ticks, event_ticks, reactions, dc_checks (per run); clock_cpu_us: what the timing
//         itself adds to each CPU figure (the clock reads), not subtracted
//     model today: the domain's fixed durations, ends between two ticks applied at their own
//       time in a reaction round (without them today's plan loses the 13:00 rendezvous: an end
//       learnt a minute late leaves its latest start behind); contingent: the same rounds, a
//       DC strategy with observation delay 0; contingent_late: no reaction rounds, an end
//       learnt at the next tick, observation delay one tick (1000 ticks).
//     mission paper: examples/auv/mission-12h-surface1300.pddl planned by the planner;
//       contingent: every `go` 90%-110%, every `sample` 90%-130%
//       (examples/auv/mission-12h-surface1300-contingent.textproto), 1000 ticks a minute.
//     mission chain1000: executive/sim/auv_plans.h's chain of about 1000 steps (ScaledSpec, 496
//       waypoints, 2 vents), built by hand; contingent: every action within +-10%
//       (ChainSpec::contingent_spread); one tick per time unit (reaction rounds never happen).
//   Fold/chain<steps>/<model>/temporal   the same chain of 100, 1000 or 10000 steps, the
//       temporal policy, side by side: today's model; contingent_late with the limits' DC check
//       run on the whole plan every time (contingent_late/whole: stn::DcOptions::fold_executed
//       false, as before issue 26's fold), and with the executed past folded into the origin
//       (contingent_late/folded, the default). The 10000-step mission only runs its first 8000
//       ticks (about a fifth of it; `unfinished` 1). contingent_late/folded runs a full (folded)
//       check every time; contingent_late/incremental (the default) re-runs only the
//       back-propagations an execution or the clock reaches (stn::DcMemo; counters reused and
//       rerun: back-propagations per run taken as they were / run again).
//
//   Goal/chain<steps>/contingent_late/<full|incremental>/temporal   the first tick after a goal
//       arrives (a new plan version: a goal step, held by the arrival at a waypoint halfway
//       along what is left, Executive::ReplacePlan), on the same chains: four goals, one every
//       fifth of the ticks run (10000 steps: of the first 8000), each timed with the new
//       version's first check, which it forces (the limits are checked when first read)
//       (goal_tick_us / goal_tick_cpu_us, mean over the four and every iteration;
//       goal_check_cpu_us: the check alone); the run
//       stops after the fourth. full: the limits' check of the new version is a full (folded)
//       one; incremental (the default): it starts from what the last check of the old version
//       left (stn::DcMemo survives ReplacePlan; goal_reused / goal_rerun: back-propagations
//       taken / run again in those checks).
//
//   cmake --build build-release-dc --target dispatch_dc_bench && build-release-dc/bench/dispatch_dc_bench

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "executive/executive.h"
#include "executive/sim/auv_plans.h"
#include "executive/sim/pddl_mission.h"
#include "executive/sim/plan_builder.h"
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

MissionPlan ChainMission(bool contingent, int32_t steps) {
  MissionPlan m;
  sim::ChainSpec spec = sim::ScaledSpec(steps);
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

// What the timing itself adds to a tick's CPU figure (the thread CPU clock and the two wall
// clock reads inside it): the median of empty measurements.
double ClockOverheadMicros() {
  std::vector<double> v;
  for (int i = 0; i < 1001; ++i) {
    const double c0 = ThreadMicros();
    const auto t0 = std::chrono::steady_clock::now();
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = ThreadMicros();
    benchmark::DoNotOptimize(t1 - t0);
    v.push_back(c1 - c0);
  }
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct TickTimes {
  std::vector<double> wall_us, cpu_us;
  std::vector<bool> event;  // the tick followed an execution
  std::vector<bool> first;  // the mission's first tick (binds the plan, first DC check)
  std::vector<bool> goal;   // the first tick after a goal arrived (a new plan version)
  int64_t goal_reused = 0, goal_rerun = 0;  // back-propagations of those ticks' checks
  std::vector<double> goal_check_cpu_us;    // the check alone
  int64_t runs = 0, dc_checks = 0, unfinished = 0, errors = 0, reactions = 0;
  int64_t reused = 0, rerun = 0;
};

// A new plan version of `current`: a goal step held by the arrival (a causal link's fact)
// of the step halfway along the steps not yet started.
absl::StatusOr<planner::Plan> WithGoalHalfwayAlong(const planner::Plan& current, int serial) {
  std::vector<const planner::CausalLink*> open;
  for (const planner::CausalLink& l : current.links) {
    if (!l.active || current.steps[l.producer].kind != planner::StepKind::kAction) continue;
    if (!current.stn.IsExecuted(current.steps[l.producer].start)) open.push_back(&l);
  }
  if (open.empty()) return absl::NotFoundError("no step left to start");
  const planner::CausalLink& l = *open[open.size() / 2];
  sim::PlanBuilder b(current);
  absl::StatusOr<planner::GoalId> goal =
      b.Goal(absl::StrCat("arrival", serial), l.fact, planner::Policy::kEarliestStart, {});
  if (!goal.ok()) return goal.status();
  if (absl::Status st = b.Link(l.producer, l.produced_at, l.fact, b.plan().goals[*goal].step,
                               planner::ConditionKind::kGoal);
      !st.ok()) {
    return st;
  }
  return b.Build();
}

// One mission from tick 0 until the executive is done (or `limit` ticks). `reaction_rounds`:
// an end that falls between two ticks is applied at its own time, in a decision round of its
// own (timed like a tick), and the plan's observation delay is 0; else it is learnt at the next
// tick, and the delay is one tick.
// `goal_every` > 0: a goal arrives (WithGoalHalfwayAlong) before ticks goal_every, 2
// goal_every, ..., and the run stops after the fourth.
absl::Status RunOnce(const MissionPlan& m, const char* policy, bool reaction_rounds, bool fold,
                     bool incremental, int64_t limit, TickTimes* out, int64_t goal_every = 0) {
  const Time delay = reaction_rounds ? 0 : m.period;
  ExecutiveOptions options;
  options.tick_period = m.period;
  options.observation_delay = delay;
  options.fold_executed = fold;
  options.incremental_dc = incremental;
  planner::Plan plan = m.plan;
  plan.observation_delay = delay;
  auto search = MakePolicySearch(policy);
  if (!search.ok()) return search.status();
  auto exec = Executive::Create(std::move(plan), *std::move(search), options);
  if (!exec.ok()) return exec.status();
  SimulatedClock clock(m.period);
  const size_t first_index = out->wall_us.size();
  std::vector<std::pair<Time, StepId>> running;  // (end, step)
  bool executed = true;                          // the first tick binds the limits
  // Reports every end due by `now`; true if there was one.
  auto observe_due = [&](Time now) {
    bool any = false;
    for (auto it = running.begin(); it != running.end();) {
      if (it->first <= now) {
        if (!(*exec)->Observe({it->second, ObservationKind::kEnded, it->first}).ok()) {
          ++out->errors;
        }
        any = true;
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    return any;
  };
  // One decision round, timed; starts the vehicle on what it dispatched.
  bool goal_arrived = false;
  auto round = [&](const executive::Tick& tick) -> absl::Status {
    const int64_t reused0 = (*exec)->limits().reused_backprops();
    const int64_t rerun0 = (*exec)->limits().rerun_backprops();
    const double c0 = ThreadMicros();
    const auto t0 = std::chrono::steady_clock::now();
    // The limits are checked when first read: after a goal, in this round, whatever it
    // dispatches.
    if (goal_arrived) {
      (*exec)->limits().Active((*exec)->plan());
      out->goal_check_cpu_us.push_back(ThreadMicros() - c0);
    }
    absl::StatusOr<TickResult> r = (*exec)->Tick(tick);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = ThreadMicros();
    if (!r.ok()) return r.status();
    out->wall_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    out->cpu_us.push_back(c1 - c0);
    out->event.push_back(executed);
    out->first.push_back(out->first.size() == first_index);
    out->goal.push_back(goal_arrived);
    if (goal_arrived) {
      out->goal_reused += (*exec)->limits().reused_backprops() - reused0;
      out->goal_rerun += (*exec)->limits().rerun_backprops() - rerun0;
    }
    goal_arrived = false;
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
    return absl::OkStatus();
  };
  executive::Tick last;
  int goals = 0;
  for (int64_t ticks = 0; ticks < limit && !(*exec)->Done(); ++ticks) {
    if (goal_every > 0 && ticks > 0 && ticks % goal_every == 0) {
      if (goals == 4) break;
      absl::StatusOr<planner::Plan> next = WithGoalHalfwayAlong((*exec)->plan(), goals);
      if (!next.ok()) return next.status();
      if (absl::Status st = (*exec)->ReplacePlan(*std::move(next)); !st.ok()) return st;
      goal_arrived = true;
      ++goals;
    }
    const executive::Tick tick = clock.Next();
    while (reaction_rounds && ticks > 0) {
      Time next = stn::kInfinity;
      for (const auto& [end, step] : running) next = std::min(next, end);
      if (next >= tick.now) break;
      executed = observe_due(next) || executed;
      if (absl::Status st = round({last.index, std::max(next, last.now)}); !st.ok()) return st;
      ++out->reactions;
    }
    executed = observe_due(tick.now) || executed;
    if (absl::Status st = round(tick); !st.ok()) return st;
    last = tick;
  }
  ++out->runs;
  out->dc_checks += (*exec)->limits().checks();
  out->reused += (*exec)->limits().reused_backprops();
  out->rerun += (*exec)->limits().rerun_backprops();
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

void BM_RunToEnd(benchmark::State& state, int32_t chain_steps, int model, const char* policy,
                 bool fold, bool incremental, int64_t limit, int64_t goal_every) {
  const bool contingent = model != 0;
  const MissionPlan m =
      chain_steps > 0 ? ChainMission(contingent, chain_steps) : PaperMission(contingent);
  if (!m.error.empty()) {
    state.SkipWithError(m.error.c_str());
    return;
  }
  TickTimes times;
  for (auto _ : state) {
    const bool reaction_rounds = model != 2;
    if (absl::Status st =
            RunOnce(m, policy, reaction_rounds, fold, incremental, limit, &times, goal_every);
        !st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      return;
    }
  }
  std::vector<double> event_wall, event_cpu, quiet_wall, quiet_cpu, first_wall, first_cpu;
  std::vector<double> goal_wall, goal_cpu;
  for (size_t i = 0; i < times.wall_us.size(); ++i) {
    if (times.goal[i]) {
      goal_wall.push_back(times.wall_us[i]);
      goal_cpu.push_back(times.cpu_us[i]);
    }
    if (times.first[i]) {
      first_wall.push_back(times.wall_us[i]);
      first_cpu.push_back(times.cpu_us[i]);
      continue;
    }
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
  state.counters["first_tick_us"] = Mean(first_wall);
  state.counters["first_tick_cpu_us"] = Mean(first_cpu);
  if (goal_every > 0) {
    state.counters["goal_tick_us"] = Mean(goal_wall);
    state.counters["goal_tick_cpu_us"] = Mean(goal_cpu);
    state.counters["goal_check_cpu_us"] = Mean(times.goal_check_cpu_us);
    state.counters["goals"] = static_cast<double>(goal_wall.size()) / runs;
    state.counters["goal_reused"] = static_cast<double>(times.goal_reused) / runs;
    state.counters["goal_rerun"] = static_cast<double>(times.goal_rerun) / runs;
  }
  state.counters["clock_cpu_us"] = ClockOverheadMicros();
  state.counters["event_tick_us"] = Mean(event_wall);
  state.counters["event_tick_cpu_us"] = Mean(event_cpu);
  state.counters["quiet_tick_us"] = Mean(quiet_wall);
  state.counters["quiet_tick_cpu_us"] = Mean(quiet_cpu);
  state.counters["ticks"] = static_cast<double>(times.wall_us.size()) / runs;
  state.counters["event_ticks"] = static_cast<double>(event_wall.size()) / runs;
  state.counters["dc_checks"] = static_cast<double>(times.dc_checks) / runs;
  state.counters["reused"] = static_cast<double>(times.reused) / runs;
  state.counters["rerun"] = static_cast<double>(times.rerun) / runs;
  state.counters["unfinished"] = static_cast<double>(times.unfinished);
  state.counters["errors"] = static_cast<double>(times.errors);
  state.counters["reactions"] = static_cast<double>(times.reactions) / runs;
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
  // today: fixed durations; contingent: with reaction rounds (delay 0); contingent_late: ends
  // learnt at the next tick (delay one tick).
  const char* const models[] = {"today", "contingent", "contingent_late"};
  for (const char* policy : {"paper", "temporal", "deferred"}) {
    for (int model = 0; model < 3; ++model) {
      benchmark::RegisterBenchmark(
          absl::StrCat("RunToEnd/paper/", models[model], "/", policy).c_str(), BM_RunToEnd,
          0, model, policy, true, true, 100000, 0)
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const char* policy : {"paper", "temporal"}) {
    for (int model : {0, 2}) {
      benchmark::RegisterBenchmark(
          absl::StrCat("RunToEnd/chain1000/", models[model], "/", policy).c_str(), BM_RunToEnd,
          1000, model, policy, true, true, 100000, 0)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
  }
  // The DC check incremental (the default), full with the executed past folded into the origin,
  // and full on the whole plan every time, and today's model, side by side, on chains of 100,
  // 1000 and 10000 steps (10000: the first 8000 ticks, about a fifth of the mission).
  for (int32_t steps : {100, 1000, 10000}) {
    for (int variant = 0; variant < 4; ++variant) {
      const char* const names[] = {"today", "contingent_late/whole", "contingent_late/folded",
                                   "contingent_late/incremental"};
      benchmark::RegisterBenchmark(
          absl::StrCat("Fold/chain", steps, "/", names[variant], "/temporal").c_str(),
          BM_RunToEnd, steps, variant == 0 ? 0 : 2, "temporal", variant >= 2, variant == 3,
          steps >= 10000 ? 8000 : 100000, 0)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(steps >= 1000 ? 1 : 20);
    }
  }
  // The first tick after a goal arrives, the new version's check full or incremental.
  for (int32_t steps : {100, 1000, 10000}) {
    const int64_t ticks = steps == 100 ? 420 : steps == 1000 ? 4160 : 8000;
    for (const bool incremental : {false, true}) {
      benchmark::RegisterBenchmark(
          absl::StrCat("Goal/chain", steps, "/contingent_late/",
                       incremental ? "incremental" : "full", "/temporal")
              .c_str(),
          BM_RunToEnd, steps, 2, "temporal", true, incremental, 100000, ticks / 5)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(steps >= 10000 ? 1 : steps >= 1000 ? 3 : 20);
    }
  }
  return 0;
}
const int registered = Register();

}  // namespace
}  // namespace sextant::executive

BENCHMARK_MAIN();
