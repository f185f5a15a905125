// Per-decision and per-tick cost of each policy search on AUV-shaped chain plans, from the
// paper's size (the experiment model: 10 waypoints, 26 steps) to 10,000 steps.
//
//   PolicyFor/<search>/<steps>   one policy question, averaged over every action step
//   Bind/<search>/<steps>        what a new plan version costs (graph + caches); bytes/step
//   BeginTick/temporal/<steps>   the temporal search's per-tick refresh when nothing changed (it
//                                reuses its last walk); BeginTick/temporal-walk: the walk itself
//   Tick/<search>/<steps>/<explain>  one executive tick while the return waits (deferred) at the
//                                far vent: AdvanceNow + refresh + decision (+ explanation)
//   Round/<search>/<steps>/<explain>  one decision round of the chain run on time from 08:00
//       (tick 0): 60 rounds after the first two (the vehicle on its way out, one step
//       ready at a time, every end reported at its time), so the steps ready stay the same
//       while the plan grows: issue 28's "dispatch per round stays O(steps ready)".
//       temporal-walk: the temporal search walking its tight supports every round (what it did
//       before it reused them), for the side-by-side figure. Counter walks: full walks a round.
//       deferred: every step waits for its latest start, so each round a step waits and every
//       later lower bound follows now (kept relative to now by the STN: no round moves them).

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "executive/executive.h"
#include "executive/temporal_search.h"
#include "executive/sim/auv_plans.h"

namespace sextant::executive {
namespace {

const char* const kSearches[] = {"paper", "cached", "temporal", "proactive", "deferred"};

sim::ChainPlan Chain(int64_t steps) {
  auto chain = steps <= 26 ? sim::BuildChainPlan(sim::ExperimentSpec())
                           : sim::BuildChainPlan(sim::ScaledSpec(static_cast<int32_t>(steps)));
  if (!chain.ok()) std::abort();
  return *std::move(chain);
}

void BM_PolicyFor(benchmark::State& state, const char* name) {
  const sim::ChainPlan chain = Chain(state.range(0));
  auto search = *MakePolicySearch(name);
  search->Bind(&chain.plan);
  search->BeginTick();
  std::vector<StepId> steps;
  for (const planner::Step& s : chain.plan.steps) {
    if (s.kind == planner::StepKind::kAction) steps.push_back(s.id);
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(search->PolicyFor(steps[i], Happening::kStart));
    if (++i == steps.size()) i = 0;
  }
  state.counters["steps"] = static_cast<double>(chain.plan.steps.size());
  state.SetItemsProcessed(state.iterations());
}

void BM_Bind(benchmark::State& state, const char* name) {
  const sim::ChainPlan chain = Chain(state.range(0));
  auto search = *MakePolicySearch(name);
  for (auto _ : state) {
    search->Bind(&chain.plan);
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = static_cast<double>(chain.plan.steps.size());
  state.counters["bytes_per_step"] =
      static_cast<double>(search->MemoryBytes()) / static_cast<double>(chain.plan.steps.size());
}

void BM_BeginTick(benchmark::State& state, bool reuse) {
  const sim::ChainPlan chain = Chain(state.range(0));
  auto search = std::make_unique<TemporalSearch>(reuse);
  search->Bind(&chain.plan);
  for (auto _ : state) search->BeginTick();
  state.counters["steps"] = static_cast<double>(chain.plan.steps.size());
}

// The simulated vehicle: reports every end in *running (end, step) due by `now`.
void ReportEnds(Executive& exec, Time now, std::vector<std::pair<Time, StepId>>* running) {
  for (auto it = running->begin(); it != running->end();) {
    if (it->first <= now) {
      (void)exec.Observe({it->second, ObservationKind::kEnded, it->first});
      it = running->erase(it);
    } else {
      ++it;
    }
  }
}

// The plan as it stands once the vehicle has sampled the far vent and waits to come back:
// everything outbound executed, the return deferred (under the paper's policy) for a long time.
planner::Plan WaitingSnapshot(const sim::ChainPlan& chain, Time* at) {
  auto exec = *Executive::Create(chain.plan, *MakePolicySearch("paper"));
  SimulatedClock clock;
  std::vector<std::pair<Time, StepId>> running;
  const StepId last_sample = chain.samples.back();
  for (;;) {
    const executive::Tick t = clock.Next();
    ReportEnds(*exec, t.now, &running);
    auto r = exec->Tick(t);
    if (!r.ok()) std::abort();
    for (const Decision& d : r->decisions) {
      if (d.action != DecisionAction::kDispatch || d.happening != Happening::kStart) continue;
      const planner::Step& s = exec->plan().steps[d.step];
      if (s.kind != planner::StepKind::kAction) continue;
      running.emplace_back(d.at + exec->plan().task->actions[s.action].min_duration, d.step);
    }
    if (exec->plan().stn.IsExecuted(exec->plan().steps[last_sample].end)) {
      *at = t.now;
      return exec->plan();
    }
  }
}

void BM_Tick(benchmark::State& state, const char* name) {
  const sim::ChainPlan chain = Chain(state.range(0));
  const bool explain = state.range(1) != 0;
  Time start = 0;
  const planner::Plan snapshot = WaitingSnapshot(chain, &start);
  const Time latest = snapshot.stn.ub(snapshot.steps[chain.inbound.front()].start);
  ExecutiveOptions options;
  options.explain = explain;
  std::unique_ptr<Executive> exec;
  Time now = latest;  // forces a fresh executive on the first iteration
  int64_t index = 0;
  for (auto _ : state) {
    if (now + 1 >= latest) {
      state.PauseTiming();
      exec = *Executive::Create(snapshot, *MakePolicySearch(name), options);
      now = start;
      state.ResumeTiming();
    }
    ++now;
    auto r = exec->Tick({++index, now});
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] = static_cast<double>(chain.plan.steps.size());
}

std::unique_ptr<PolicySearch> RoundSearch(const std::string& name) {
  if (name == "temporal-walk") return std::make_unique<TemporalSearch>(false);
  return *MakePolicySearch(name);
}

void BM_Round(benchmark::State& state, const char* name) {
  constexpr int64_t kRounds = 60;
  const sim::ChainPlan chain = Chain(state.range(0));
  ExecutiveOptions options;
  options.explain = state.range(1) != 0;
  std::unique_ptr<Executive> exec;
  SimulatedClock clock;
  std::vector<std::pair<Time, StepId>> running;  // (end, step)
  int64_t round = kRounds;                        // forces a fresh mission first
  int64_t walks = 0, rounds = 0, dispatches = 0;
  // Reports what ended by `now`, dispatches for one round and starts the vehicle on it.
  auto step = [&](bool timed) {
    const executive::Tick t = clock.Next();
    ReportEnds(*exec, t.now, &running);
    const auto t0 = std::chrono::steady_clock::now();
    auto r = exec->Tick(t);
    const auto t1 = std::chrono::steady_clock::now();
    if (!r.ok() || !r->errors.empty()) std::abort();
    if (timed) state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    for (const Decision& d : r->decisions) {
      if (d.action != DecisionAction::kDispatch || d.happening != Happening::kStart) continue;
      ++dispatches;
      const planner::Step& s = exec->plan().steps[d.step];
      if (s.kind != planner::StepKind::kAction) continue;
      running.emplace_back(d.at + exec->plan().task->actions[s.action].min_duration, d.step);
    }
  };
  auto walks_now = [&] {
    auto* t = dynamic_cast<TemporalSearch*>(&exec->search());
    return t == nullptr ? 0 : t->walks();
  };
  for (auto _ : state) {
    if (round == kRounds) {
      if (exec != nullptr) walks += walks_now();
      exec = *Executive::Create(chain.plan, RoundSearch(name), options);
      clock = SimulatedClock();
      running.clear();
      // Not timed: the first round binds the plan, the second lifts every lower bound the
      // plan left at 08:00 to now (the origin's ties: once per mission, in proportion to it).
      step(false);
      step(false);
      walks -= walks_now();
      round = 0;
    }
    step(true);
    ++round;
    ++rounds;
  }
  walks += walks_now();
  state.counters["steps"] = static_cast<double>(chain.plan.steps.size());
  state.counters["walks"] = static_cast<double>(walks) / static_cast<double>(rounds);
  state.counters["dispatches"] = static_cast<double>(dispatches) / static_cast<double>(rounds);
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int64_t n : {26, 100, 1000, 10000}) b->Arg(n);
}
void TickSizes(benchmark::internal::Benchmark* b) {
  for (int64_t n : {26, 100, 1000, 10000}) {
    b->Args({n, 0});
    b->Args({n, 1});
  }
}

int Register() {
  for (const char* name : kSearches) {
    benchmark::RegisterBenchmark((std::string("PolicyFor/") + name).c_str(), BM_PolicyFor, name)
        ->Apply(Sizes);
  }
  for (const char* name : kSearches) {
    benchmark::RegisterBenchmark((std::string("Bind/") + name).c_str(), BM_Bind, name)
        ->Apply(Sizes);
  }
  benchmark::RegisterBenchmark("BeginTick/temporal", BM_BeginTick, true)->Apply(Sizes);
  benchmark::RegisterBenchmark("BeginTick/temporal-walk", BM_BeginTick, false)->Apply(Sizes);
  // Not "proactive": it would dispatch the waiting return at once and measure something else.
  for (const char* name : {"paper", "cached", "temporal", "deferred"}) {
    benchmark::RegisterBenchmark((std::string("Tick/") + name).c_str(), BM_Tick, name)
        ->Apply(TickSizes);
  }
  for (const char* name : {"paper", "temporal", "temporal-walk", "deferred"}) {
    for (int64_t n : {100, 1000, 10000}) {
      for (int64_t explain : {0, 1}) {
        benchmark::RegisterBenchmark((std::string("Round/") + name).c_str(), BM_Round, name)
            ->Args({n, explain})
            ->UseManualTime()
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  return 0;
}
const int registered = Register();

}  // namespace
}  // namespace sextant::executive

BENCHMARK_MAIN();
