// Per-decision and per-tick cost of each policy search on AUV-shaped chain plans, from the
// paper's size (the experiment model: 10 waypoints, 26 steps) to 10,000 steps.
//
//   PolicyFor/<search>/<steps>   one policy question, averaged over every action step
//   Bind/<search>/<steps>        what a new plan version costs (graph + caches); bytes/step
//   BeginTick/temporal/<steps>   the temporal search's per-tick refresh
//   Tick/<search>/<steps>/<explain>  one executive tick while the return waits (deferred) at the
//                                far vent: AdvanceNow + refresh + decision (+ explanation)

#include <memory>
#include <string>
#include <vector>

#include "benchmark/benchmark.h"
#include "executive/executive.h"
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

void BM_BeginTick(benchmark::State& state) {
  const sim::ChainPlan chain = Chain(state.range(0));
  auto search = *MakePolicySearch("temporal");
  search->Bind(&chain.plan);
  for (auto _ : state) search->BeginTick();
  state.counters["steps"] = static_cast<double>(chain.plan.steps.size());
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
    for (auto it = running.begin(); it != running.end();) {
      if (it->first <= t.now) {
        (void)exec->Observe({it->second, ObservationKind::kEnded, it->first});
        it = running.erase(it);
      } else {
        ++it;
      }
    }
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
  benchmark::RegisterBenchmark("BeginTick/temporal", BM_BeginTick)->Apply(Sizes);
  // Not "proactive": it would dispatch the waiting return at once and measure something else.
  for (const char* name : {"paper", "cached", "temporal", "deferred"}) {
    benchmark::RegisterBenchmark((std::string("Tick/") + name).c_str(), BM_Tick, name)
        ->Apply(TickSizes);
  }
  return 0;
}
const int registered = Register();

}  // namespace
}  // namespace sextant::executive

BENCHMARK_MAIN();
