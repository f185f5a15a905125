// Goal admission latency during execution (issue 5), as the plan grows: AUV chain missions of
// 10 to 1000 waypoints with 1 to 50 sample goals, executed as early as possible up to a quarter
// of the way, then one new goal: sample a vent that no goal asked for. Split into refinement
// alone (reuse or splice; EditOptions::replan = false) and the fallback alone (replanning the
// unexecuted rest from the current state; EditOptions::refine = false), and the full pipeline.
// Dry runs, so every iteration admits into the same plan. Reported per admission: p50, p99 and
// max in ms, and the plan's size. The paper's experiment mission (12 h, 13:00 rendezvous, goal
// "sample Vent1" at 11:30) is the first case.
//
//   cmake --build build-replan-rel --target replan_bench && build-replan-rel/bench/replan_bench

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "planner/pddl/load.h"
#include "planner/pop/planner.h"
#include "planner/replan/mission.h"

namespace sextant::planner::replan {
namespace {

// A chain Ship - waypoint1 .. waypointN (Ship-wp1 15 ticks, neighbours 2), vents at the goal
// waypoints and one extra vent (the new goal's target), recovery at the ship at the horizon.
std::string ChainMission(int n, int goals) {
  std::vector<int> vents;
  for (int k = 1; k <= goals; ++k) vents.push_back(std::max(1, n * k / goals));
  const int extra = std::max(1, n / 3) == vents.front() ? 2 : std::max(1, n / 3);
  std::string objects = "auv1 - auv ship - location";
  std::string init = "(at auv1 ship) (mission-open) (recovery-point ship)";
  std::string vent_objs, loc_objs;
  for (int i = 1; i <= n; ++i) {
    const bool vent = i == extra || std::find(vents.begin(), vents.end(), i) != vents.end();
    absl::StrAppend(vent ? &vent_objs : &loc_objs, " waypoint", i);
    const std::string from = i == 1 ? "ship" : absl::StrCat("waypoint", i - 1);
    const int t = i == 1 ? 15 : 2;
    absl::StrAppend(&init, " (connected ", from, " waypoint", i, ") (connected waypoint", i, " ",
                    from, ") (= (transit ", from, " waypoint", i, ") ", t, ") (= (transit waypoint",
                    i, " ", from, ") ", t, ")");
    if (vent) absl::StrAppend(&init, " (= (sample-time waypoint", i, ") 10)");
  }
  const int length = 2 * (15 + 2 * (n - 1)) + 10 * (goals + 1);
  const int horizon = 2 * length + 50;
  absl::StrAppend(&init, " (at ", horizon, " (not (mission-open))) (at ", horizon,
                  " (recovery-open)) (= (rendezvous-time) 5) (= (recover-time) 1)");
  std::string goal_text;
  for (int v : vents) absl::StrAppend(&goal_text, " (sampled waypoint", v, ")");
  absl::StrAppend(&goal_text, " (at auv1 ship)");
  if (!loc_objs.empty()) absl::StrAppend(&objects, loc_objs, " - location");
  absl::StrAppend(&objects, vent_objs, " - vent");
  return absl::StrCat("(define (problem chain) (:domain auv) (:objects ", objects, ") (:init ",
                      init, ") (:goal (and", goal_text, ")))\n;extra ", extra);
}

void ExecuteUntil(Plan& plan, Time now) {
  for (;;) {
    stn::TimepointId best = -1;
    StepId best_step = -1;
    Time best_t = 0;
    for (const Step& s : plan.steps) {
      if (!s.active || s.kind != StepKind::kAction) continue;
      for (stn::TimepointId t : {s.start, s.end}) {
        if (plan.stn.IsExecuted(t) || (t == s.end && !plan.stn.IsExecuted(s.start))) continue;
        const Time lb = plan.stn.lb(t);
        if (lb < now && (best < 0 || lb < best_t)) best = t, best_t = lb, best_step = s.id;
      }
    }
    if (best < 0) break;
    if (!plan.stn.Execute(best, best_t).ok()) break;
    plan.steps[best_step].status =
        best == plan.steps[best_step].start ? StepStatus::kStarted : StepStatus::kFinished;
  }
  (void)plan.stn.AdvanceNow(now);
}

struct Case {
  std::unique_ptr<Mission> mission;
  GoalSpec goal;
  int64_t steps = 0;
};

Case MakeCase(int n, int goals) {
  Case c;
  const std::string dir = std::string(SEXTANT_SOURCE_DIR) + "/examples/auv/";
  absl::StatusOr<std::string> domain = pddl::ReadTextFile(dir + "domain.pddl");
  absl::StatusOr<Task> task;
  if (n == 0) {
    task = pddl::LoadTaskFromFiles(dir + "domain.pddl", dir + "mission-12h-surface1300.pddl");
    c.goal.literal = "(sampled vent1)";
  } else {
    const std::string text = ChainMission(n, goals);
    task = pddl::LoadTask(*domain, "domain.pddl", text, "chain.pddl");
    c.goal.literal =
        absl::StrCat("(sampled waypoint", text.substr(text.rfind(";extra ") + 7), ")");
  }
  if (!task.ok()) return c;
  auto shared = std::make_shared<const Task>(std::move(*task));
  pop::SolveOptions so;
  so.search.improve_expansions = 0;
  absl::StatusOr<pop::SolveResult> r = pop::Solve(shared, so);
  if (!r.ok() || r->outcome != pop::Outcome::kSolved) return c;
  Plan plan = std::move(r->plan);
  Time now = 210 * shared->resolution;  // the paper's 11:30
  if (n != 0) now = r->makespan / 4;
  ExecuteUntil(plan, now);
  for (const Step& s : plan.steps) c.steps += s.active && s.kind == StepKind::kAction;
  c.mission = std::make_unique<Mission>(std::move(plan));
  return c;
}

// mode 0: full pipeline, 1: refinement only, 2: replanning the rest only.
void BM_AdmitGoal(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int goals = static_cast<int>(state.range(1));
  const int mode = static_cast<int>(state.range(2));
  Case c = MakeCase(n, goals);
  if (!c.mission) {
    state.SkipWithError("mission not solved");
    return;
  }
  EditOptions o;
  o.dry_run = true;
  o.return_proposed = false;
  o.refine = mode != 2;
  o.replan = mode != 1;
  std::vector<double> ms;
  int64_t admitted = 0;
  Method method = Method::kNone;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    absl::StatusOr<EditResult> r = c.mission->AddGoal(c.goal, o);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (r.ok() && r->outcome != EditOutcome::kRefused) ++admitted, method = r->method;
    benchmark::DoNotOptimize(r);
  }
  {
    // What one copy of the plan costs (every transaction works on copies).
    const auto t0 = std::chrono::steady_clock::now();
    Plan copy = c.mission->plan();
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(copy);
    state.counters["copy_ms"] = std::chrono::duration<double, std::milli>(t1 - t0).count();
    state.counters["stn_kb"] = static_cast<double>(copy.stn.MemoryBytes()) / 1024.0;
  }
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double q) { return ms[static_cast<size_t>(q * static_cast<double>(ms.size() - 1))]; };
  state.counters["p50_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = ms.back();
  state.counters["steps"] = static_cast<double>(c.steps);
  state.counters["admitted"] = static_cast<double>(admitted) / static_cast<double>(ms.size());
  state.SetLabel(absl::StrCat(n == 0 ? "paper-12h-surface1300" : absl::StrCat("w", n, "-g", goals),
                              " ", mode == 0 ? "pipeline" : mode == 1 ? "refine" : "replan",
                              " via ", MethodName(method)));
}

void Args(benchmark::internal::Benchmark* b) {
  for (int mode = 0; mode < 3; ++mode) {
    b->Args({0, 0, mode});
    for (auto [n, g] : std::vector<std::pair<int, int>>{{10, 1}, {10, 5}, {100, 5}, {100, 20},
                                                          {1000, 50}}) {
      b->Args({n, g, mode});
    }
  }
}

BENCHMARK(BM_AdmitGoal)->Apply(Args)->Unit(benchmark::kMillisecond)->Iterations(100);

}  // namespace
}  // namespace sextant::planner::replan

BENCHMARK_MAIN();
