// STN benchmarks on plan-shaped networks of 1k, 10k and 100k timepoints: incremental add, undo,
// remove and execute/advance, against a full recomputation with Boost.Graph's Bellman-Ford on
// the same network in the same run. Per-operation times are measured one by one (manual
// timing) so that the median and the 90th percentile are reported, not just a mean.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include "bench/stn/plan_network.h"
#include "stn/network.h"

namespace sextant::stn::bench {
namespace {

using Clock = std::chrono::steady_clock;

PlanNetwork& Plan(int32_t timepoints) {
  static auto* cache = new std::map<int32_t, std::unique_ptr<PlanNetwork>>();
  auto& slot = (*cache)[timepoints];
  if (!slot) slot = std::make_unique<PlanNetwork>(MakePlanNetwork(timepoints, 42));
  return *slot;
}

void Check(const absl::Status& status) {
  if (!status.ok()) {
    std::cerr << status << "\n";
    std::abort();
  }
}

class Samples {
 public:
  void Add(Clock::duration d) { ns_.push_back(std::chrono::duration<double, std::nano>(d).count()); }
  void Report(benchmark::State& state, const char* prefix) {
    if (ns_.empty()) return;
    std::sort(ns_.begin(), ns_.end());
    state.counters[std::string(prefix) + "median_us"] = ns_[ns_.size() / 2] / 1000;
    state.counters[std::string(prefix) + "p90_us"] = ns_[ns_.size() * 9 / 10] / 1000;
  }

 private:
  std::vector<double> ns_;
};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// One planner step: add an ordering between two steps (refused when it breaks a deadline), then
// backtrack (untimed).
void BM_Add(benchmark::State& state) {
  PlanNetwork& p = Plan(static_cast<int32_t>(state.range(0)));
  const Network::Checkpoint base = p.net.MakeCheckpoint();
  Samples samples;
  size_t i = 0;
  int64_t refused = 0;
  for (auto _ : state) {
    const RawConstraint& c = p.candidates[i++ % p.candidates.size()];
    const Clock::time_point t0 = Clock::now();
    const auto result = p.net.AddConstraint(c.from, c.to, c.min, c.max);
    const Clock::duration d = Clock::now() - t0;
    refused += result.ok() ? 0 : 1;
    state.SetIterationTime(Seconds(d));
    samples.Add(d);
    Check(p.net.Undo(base));
  }
  samples.Report(state, "");
  state.counters["refused_pct"] = 100.0 * refused / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Add)->UseManualTime()->MinTime(0.1)->Arg(1000)->Arg(10000)->Arg(100000);

// The baseline: recompute every bound from scratch (Boost.Graph Bellman-Ford, forward and
// backward) for the network plus one candidate: what any change costs without incrementality.
void BM_FullRecompute(benchmark::State& state) {
  PlanNetwork& p = Plan(static_cast<int32_t>(state.range(0)));
  std::vector<RawConstraint> constraints = p.constraints;
  constraints.push_back(p.candidates[0]);
  std::vector<Time> lb, ub;
  for (auto _ : state) {
    benchmark::DoNotOptimize(FullRecompute(p.net.num_timepoints(), constraints, &lb, &ub));
  }
  // Sanity: the baseline computes what the network holds.
  constraints.pop_back();
  if (!FullRecompute(p.net.num_timepoints(), constraints, &lb, &ub)) std::abort();
  for (TimepointId t = 0; t < p.net.num_timepoints(); ++t) {
    if (p.net.bounds(t) != Bounds{lb[t], ub[t]}) {
      std::cerr << "baseline and network disagree at " << t << "\n";
      std::abort();
    }
  }
}
BENCHMARK(BM_FullRecompute)->Unit(benchmark::kMillisecond)->MinTime(0.2)
    ->Arg(1000)->Arg(10000)->Arg(100000);

// Undo of k additions: the cost follows k, not the network's size.
void BM_Undo(benchmark::State& state) {
  PlanNetwork& p = Plan(static_cast<int32_t>(state.range(0)));
  const int64_t k = state.range(1);
  size_t i = 0;
  for (auto _ : state) {
    const Network::Checkpoint c = p.net.MakeCheckpoint();
    for (int64_t j = 0; j < k; ++j) {
      const RawConstraint& r = p.candidates[i++ % p.candidates.size()];
      (void)p.net.AddConstraint(r.from, r.to, r.min, r.max);
    }
    const Clock::time_point t0 = Clock::now();
    Check(p.net.Undo(c));
    state.SetIterationTime(Seconds(Clock::now() - t0));
  }
  state.counters["per_add_undone_us"] = benchmark::Counter(
      static_cast<double>(k) * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                         benchmark::Counter::kInvert);
}
BENCHMARK(BM_Undo)->UseManualTime()->MinTime(0.05)->ArgsProduct({{1000, 10000, 100000}, {1, 16, 256}});

// Removing an arbitrary constraint of the plan (a cancelled goal, a repaired plan), then
// putting it back (untimed).
void BM_Remove(benchmark::State& state) {
  PlanNetwork& p = Plan(static_cast<int32_t>(state.range(0)));
  const Network::Checkpoint base = p.net.MakeCheckpoint();
  const int32_t ids = static_cast<int32_t>(p.constraints.size());
  Samples samples;
  uint64_t x = 12345;
  for (auto _ : state) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    const ConstraintId id = static_cast<ConstraintId>((x >> 33) % ids);
    const Clock::time_point t0 = Clock::now();
    Check(p.net.RemoveConstraint(id));
    const Clock::duration d = Clock::now() - t0;
    state.SetIterationTime(Seconds(d));
    samples.Add(d);
    Check(p.net.Undo(base));
  }
  samples.Report(state, "");
}
BENCHMARK(BM_Remove)->UseManualTime()->MinTime(0.1)->Arg(1000)->Arg(10000)->Arg(100000);

// Running the plan: the clock advances to the next timepoint's earliest time, which is then
// executed. Both steps are timed, separately counted; the run restarts (untimed undo) when
// every timepoint is done.
void BM_ExecuteAdvance(benchmark::State& state) {
  PlanNetwork& p = Plan(static_cast<int32_t>(state.range(0)));
  Network::Checkpoint base = p.net.MakeCheckpoint();
  std::vector<TimepointId> order;
  for (TimepointId t = 1; t < p.net.num_timepoints(); ++t) order.push_back(t);
  std::stable_sort(order.begin(), order.end(),
                   [&](TimepointId a, TimepointId b) { return p.net.lb(a) < p.net.lb(b); });
  Samples advance, execute;
  size_t next = 0;
  for (auto _ : state) {
    if (next == order.size()) {
      Check(p.net.Undo(base));
      next = 0;
    }
    const TimepointId t = order[next++];
    if (p.net.IsExecuted(t)) continue;
    const Time at = std::max(p.net.now() == -kInfinity ? 0 : p.net.now(), p.net.lb(t));
    const Clock::time_point t0 = Clock::now();
    const auto overdue = p.net.AdvanceNow(at);
    const Clock::time_point t1 = Clock::now();
    Check(overdue.status());
    absl::Status executed = absl::OkStatus();
    if (at <= p.net.ub(t)) executed = p.net.Execute(t, at);
    const Clock::time_point t2 = Clock::now();
    Check(executed);
    state.SetIterationTime(Seconds(t2 - t0));
    advance.Add(t1 - t0);
    execute.Add(t2 - t1);
  }
  advance.Report(state, "advance_");
  execute.Report(state, "execute_");
  Check(p.net.Undo(base));
}
BENCHMARK(BM_ExecuteAdvance)->UseManualTime()->MinTime(0.1)->Arg(1000)->Arg(10000)->Arg(100000);

// Distance queries on demand (threat and ordering decisions): two steps of random chains, a
// few steps apart. No all-pairs matrix; a Bellman-Ford from a would cost about half of
// BM_FullRecompute.
void BM_Distance(benchmark::State& state) {
  PlanNetwork& p = Plan(static_cast<int32_t>(state.range(0)));
  Samples samples;
  uint64_t x = 777;
  auto next = [&](uint64_t mod) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int32_t>((x >> 33) % mod);
  };
  for (auto _ : state) {
    const int32_t k = next(p.steps_per_chain);
    const int32_t k2 = std::min(p.steps_per_chain - 1, k + next(10));
    const TimepointId a = p.ends[next(p.chains) * p.steps_per_chain + k];
    const TimepointId b = p.starts[next(p.chains) * p.steps_per_chain + k2];
    const Clock::time_point t0 = Clock::now();
    benchmark::DoNotOptimize(p.net.Distance(a, b));
    const Clock::duration d = Clock::now() - t0;
    state.SetIterationTime(Seconds(d));
    samples.Add(d);
  }
  samples.Report(state, "");
}
BENCHMARK(BM_Distance)->UseManualTime()->MinTime(0.1)->Arg(1000)->Arg(10000)->Arg(100000);

// Memory: linear in timepoints plus constraints, no all-pairs matrix.
void BM_Memory(benchmark::State& state) {
  // A fresh network: the cached ones hold the trails of the other benchmarks' checkpoints.
  PlanNetwork p = MakePlanNetwork(static_cast<int32_t>(state.range(0)), 42);
  for (auto _ : state) benchmark::DoNotOptimize(p.net.MemoryBytes());
  const double bytes = static_cast<double>(p.net.MemoryBytes());
  state.counters["bytes_per_constraint"] = bytes / static_cast<double>(p.constraints.size());
  state.counters["bytes_per_timepoint"] = bytes / p.net.num_timepoints();
  state.counters["constraints"] = static_cast<double>(p.constraints.size());
  state.counters["MB"] = bytes / 1e6;
}
BENCHMARK(BM_Memory)->Iterations(1)->Arg(1000)->Arg(10000)->Arg(100000);

}  // namespace
}  // namespace sextant::stn::bench

BENCHMARK_MAIN();
