// A mission is not all-or-nothing (issue 26, section 1): the creation-time search for the goals
// that can be guaranteed (planner::replan::AdmitWhatFits), on missions no plan guarantees whole.
// Every `go` takes 90%-110% of its duration and every `sample` 90%-130%, picked by nature, as
// examples/auv/mission-12h-surface1300-contingent.textproto declares; an end is learnt at the
// next one-minute round.
//
//   BM_AdmitWhatFits/<waypoints>/<goals>
//       waypoints 0: the paper's 12-hour experiment (examples/auv/mission-12h-surface1300.pddl)
//       with transits of up to 290% of nominal (as ContingentMission's test): the round trip to
//       Vent2 no longer fits before 20:00 at its longest; home and the rendezvous are kept,
//       (sampled vent2) is AT_RISK. Else an AUV chain
//       mission (bench/planner/chain_mission.h) whose close is moved to 3% past its nominal
//       length, so that the worst case of the later samples overruns it: 480 waypoints / 40
//       goals are ~1000 action steps with every goal (960 transits and 40 samples), the
//       issue's 1000-step case; the plan kept (27 of 41 goals) has 650. Counters: p50_ms, p99_ms (wall, over the repetitions),
//       cpu_ms (median), kept / at_risk (goals), steps (action steps of the plan kept).
//
//   Targets (the issue): p99 < 20 ms on the paper mission; < 1 s at 1000 steps.
//
//   build/bench/partial_admission_bench --benchmark_counters_tabular=true

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "bench/planner/partial_admission_mission.h"
#include "planner/replan/partial_admission.h"

namespace sextant::planner::replan {
namespace {

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

void BM_AdmitWhatFits(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int goal_count = static_cast<int>(state.range(1));
  absl::StatusOr<bench::PartialAdmissionMission> mission =
      bench::LoadPartialAdmissionMission(n, goal_count);
  if (!mission.ok()) {
    state.SkipWithError(std::string(mission.status().message()).c_str());
    return;
  }
  const std::shared_ptr<const Task>& task = mission->task;
  const std::vector<ProblemGoal>& goals = mission->goals;
  const PartialAdmissionOptions& options = mission->options;
  std::vector<double> ms, cpu_ms;
  int kept = 0, at_risk = 0, steps = 0;
  std::string problem;
  for (auto _ : state) {
    const double c0 = CpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    absl::StatusOr<Plan> plan = AdmitWhatFits(task, goals, options);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                     .count());
    cpu_ms.push_back((CpuSeconds() - c0) * 1e3);
    if (!plan.ok()) {
      problem = std::string(plan.status().message());
      break;
    }
    kept = at_risk = steps = 0;
    for (const Goal& g : plan->goals) {
      kept += g.status == GoalStatus::kAdmitted || g.status == GoalStatus::kAchieved;
      at_risk += g.status == GoalStatus::kAtRisk;
    }
    for (const Step& s : plan->steps) steps += s.active && s.kind == StepKind::kAction;
    benchmark::DoNotOptimize(plan);
  }
  if (!problem.empty()) {
    state.SkipWithError(problem.c_str());
    return;
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  auto pct = [](const std::vector<double>& v, double q) {
    return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
  };
  state.counters["p50_ms"] = pct(ms, 0.5);
  state.counters["p99_ms"] = pct(ms, 0.99);
  state.counters["cpu_ms"] = pct(cpu_ms, 0.5);
  state.counters["kept"] = kept;
  state.counters["at_risk"] = at_risk;
  state.counters["steps"] = steps;
  state.SetLabel(n == 0 ? "paper 12h, transits to 290%" : absl::StrCat("chain w", n, "-g", goal_count));
}

BENCHMARK(BM_AdmitWhatFits)
    ->Args({0, 0})
    ->Iterations(100)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_AdmitWhatFits)
    ->Args({10, 2})
    ->Args({100, 10})
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_AdmitWhatFits)
    ->Args({480, 40})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace sextant::planner::replan

BENCHMARK_MAIN();
