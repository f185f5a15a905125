// Parse + ground a generated temporal logistics instance: cities of locations linked by
// trucks, airports linked by planes, packages anywhere. Durations come from static functions.
// Arguments: cities, locations per city, planes, packages. The largest instance grounds to
// ~64k actions over ~23k facts.
//
//   build/bench/pddl_bench --benchmark_counters_tabular=true

#include <sys/resource.h>

#include <string>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "planner/pddl/load.h"

namespace sextant::planner::pddl {
namespace {

constexpr std::string_view kDomain = R"(
(define (domain logistics-time)
  (:requirements :typing :durative-actions :fluents)
  (:types truck airplane - vehicle package vehicle - physobj airport location - place city place physobj - object)
  (:predicates (in-city ?loc - place ?city - city) (at ?obj - physobj ?loc - place) (in ?pkg - package ?veh - vehicle))
  (:functions (drive-time ?from ?to - place) (fly-time ?from ?to - airport) (load-time) - number)
  (:durative-action load-truck
    :parameters (?pkg - package ?truck - truck ?loc - place)
    :duration (= ?duration (load-time))
    :condition (and (over all (at ?truck ?loc)) (at start (at ?pkg ?loc)))
    :effect (and (at start (not (at ?pkg ?loc))) (at end (in ?pkg ?truck))))
  (:durative-action load-airplane
    :parameters (?pkg - package ?airplane - airplane ?loc - place)
    :duration (= ?duration (load-time))
    :condition (and (at start (at ?pkg ?loc)) (over all (at ?airplane ?loc)))
    :effect (and (at start (not (at ?pkg ?loc))) (at end (in ?pkg ?airplane))))
  (:durative-action unload-truck
    :parameters (?pkg - package ?truck - truck ?loc - place)
    :duration (= ?duration (load-time))
    :condition (and (over all (at ?truck ?loc)) (at start (in ?pkg ?truck)))
    :effect (and (at start (not (in ?pkg ?truck))) (at end (at ?pkg ?loc))))
  (:durative-action unload-airplane
    :parameters (?pkg - package ?airplane - airplane ?loc - place)
    :duration (= ?duration (load-time))
    :condition (and (at start (in ?pkg ?airplane)) (over all (at ?airplane ?loc)))
    :effect (and (at start (not (in ?pkg ?airplane))) (at end (at ?pkg ?loc))))
  (:durative-action drive-truck
    :parameters (?truck - truck ?loc-from - place ?loc-to - place ?city - city)
    :duration (= ?duration (drive-time ?loc-from ?loc-to))
    :condition (and (at start (at ?truck ?loc-from)) (over all (in-city ?loc-from ?city))
                    (over all (in-city ?loc-to ?city)))
    :effect (and (at start (not (at ?truck ?loc-from))) (at end (at ?truck ?loc-to))))
  (:durative-action fly-airplane
    :parameters (?airplane - airplane ?loc-from - airport ?loc-to - airport)
    :duration (= ?duration (fly-time ?loc-from ?loc-to))
    :condition (at start (at ?airplane ?loc-from))
    :effect (and (at start (not (at ?airplane ?loc-from))) (at end (at ?airplane ?loc-to)))))
)";

std::string Location(int c, int l) { return l == 0 ? absl::StrCat("apt", c) : absl::StrCat("loc", c, "-", l); }

std::string MakeProblem(int cities, int per_city, int planes, int packages) {
  std::string objects, init = "(= (load-time) 0.5)";
  for (int c = 0; c < cities; ++c) {
    absl::StrAppend(&objects, " city", c, " - city truck", c, " - truck apt", c, " - airport");
    absl::StrAppend(&init, " (at truck", c, " apt", c, ")");
    for (int l = 0; l < per_city; ++l) {
      if (l > 0) absl::StrAppend(&objects, " ", Location(c, l), " - location");
      absl::StrAppend(&init, " (in-city ", Location(c, l), " city", c, ")");
      for (int m = 0; m < per_city; ++m) {
        if (m != l) absl::StrAppend(&init, " (= (drive-time ", Location(c, l), " ", Location(c, m), ") ", 1 + (l + m) % 7, ".25)");
      }
    }
    for (int d = 0; d < cities; ++d) {
      if (d != c) absl::StrAppend(&init, " (= (fly-time apt", c, " apt", d, ") ", 3 + (c * d) % 11, ")");
    }
  }
  for (int a = 0; a < planes; ++a) {
    absl::StrAppend(&objects, " plane", a, " - airplane");
    absl::StrAppend(&init, " (at plane", a, " apt", a % cities, ")");
  }
  std::string goal;
  for (int p = 0; p < packages; ++p) {
    absl::StrAppend(&objects, " pkg", p, " - package");
    absl::StrAppend(&init, " (at pkg", p, " ", Location(p % cities, p % per_city), ")");
    absl::StrAppend(&goal, " (at pkg", p, " ", Location((p * 7 + 3) % cities, (p + 1) % per_city), ")");
  }
  return absl::StrCat("(define (problem logistics-gen) (:domain logistics-time) (:objects", objects, ") (:init ",
                      init, ") (:goal (and", goal, ")) (:metric minimize (total-time)))");
}

void BM_ParseAndGround(benchmark::State& state) {
  const std::string problem = MakeProblem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                                          static_cast<int>(state.range(2)), static_cast<int>(state.range(3)));
  GroundStats stats;
  for (auto _ : state) {
    absl::StatusOr<Task> task = LoadTask(kDomain, "logistics-time.pddl", problem, "logistics-gen.pddl", {}, &stats);
    if (!task.ok()) {
      state.SkipWithError(std::string(task.status().message()).c_str());
      return;
    }
    benchmark::DoNotOptimize(task->actions.data());
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["ground_actions"] = static_cast<double>(stats.ground_actions);
  state.counters["facts"] = static_cast<double>(stats.facts);
  state.counters["parse_ms"] = stats.parse_seconds * 1e3;
  state.counters["ground_ms"] = stats.ground_seconds * 1e3;
  state.counters["problem_kb"] = static_cast<double>(problem.size()) / 1024.0;
  state.counters["rounds"] = static_cast<double>(stats.relaxed_rounds);
  state.counters["binding_steps"] = static_cast<double>(stats.binding_steps);
  state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // process high-water mark
}

// A robot on an n x n grid: few actions per cell, but the reachability fixpoint needs as many
// rounds as the grid is wide, the worst case for round-based grounding.
constexpr std::string_view kGridDomain = R"(
(define (domain grid) (:requirements :typing :durative-actions)
  (:types cell robot)
  (:predicates (at ?r - robot ?c - cell) (adjacent ?a ?b - cell) (visited ?c - cell))
  (:durative-action move :parameters (?r - robot ?from ?to - cell) :duration (= ?duration 1)
    :condition (and (at start (at ?r ?from)) (over all (adjacent ?from ?to)))
    :effect (and (at start (not (at ?r ?from))) (at end (at ?r ?to)) (at end (visited ?to)))))
)";

std::string MakeGrid(int n) {
  std::string objects, init = "(at r c0-0)";
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      absl::StrAppend(&objects, " c", i, "-", j);
      if (i + 1 < n) absl::StrAppend(&init, " (adjacent c", i, "-", j, " c", i + 1, "-", j, ") (adjacent c", i + 1, "-", j, " c", i, "-", j, ")");
      if (j + 1 < n) absl::StrAppend(&init, " (adjacent c", i, "-", j, " c", i, "-", j + 1, ") (adjacent c", i, "-", j + 1, " c", i, "-", j, ")");
    }
  }
  return absl::StrCat("(define (problem grid-gen) (:domain grid) (:objects r - robot", objects, " - cell) (:init ", init,
                      ") (:goal (visited c", n - 1, "-", n - 1, ")))");
}

void BM_GridReachability(benchmark::State& state) {
  const std::string problem = MakeGrid(static_cast<int>(state.range(0)));
  GroundStats stats;
  for (auto _ : state) {
    absl::StatusOr<Task> task = LoadTask(kGridDomain, "grid.pddl", problem, "grid-gen.pddl", {}, &stats);
    if (!task.ok()) {
      state.SkipWithError(std::string(task.status().message()).c_str());
      return;
    }
    benchmark::DoNotOptimize(task->actions.data());
  }
  state.counters["ground_actions"] = static_cast<double>(stats.ground_actions);
  state.counters["facts"] = static_cast<double>(stats.facts);
  state.counters["rounds"] = static_cast<double>(stats.relaxed_rounds);
  state.counters["binding_steps"] = static_cast<double>(stats.binding_steps);
}

BENCHMARK(BM_GridReachability)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_ParseAndGround)
    ->Args({5, 5, 2, 20})
    ->Args({10, 8, 3, 50})
    ->Args({20, 10, 5, 100})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sextant::planner::pddl

BENCHMARK_MAIN();
