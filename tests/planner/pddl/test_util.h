#ifndef SEXTANT_TESTS_PLANNER_PDDL_TEST_UTIL_H_
#define SEXTANT_TESTS_PLANNER_PDDL_TEST_UTIL_H_

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "planner/pddl/load.h"
#include "planner/task.h"

namespace sextant::planner::pddl {

// The folder of the test PDDL files.
inline const std::string kData = SEXTANT_PDDL_TEST_DATA;

inline absl::StatusOr<Task> Load(std::string_view domain, std::string_view problem,
                                 const LoadOptions& options = {}, GroundStats* stats = nullptr) {
  return LoadTask(domain, "domain.pddl", problem, "problem.pddl", options, stats);
}

// The error message of a load that must fail ("" if it did not fail).
inline std::string LoadError(std::string_view domain, std::string_view problem,
                             const LoadOptions& options = {}) {
  absl::StatusOr<Task> task = Load(domain, problem, options);
  if (task.ok()) return "";
  return std::string(task.status().message());
}

// "line:col" of the first occurrence of `needle` in `text`.
inline std::string LineColOf(std::string_view text, std::string_view needle) {
  const size_t pos = text.find(needle);
  EXPECT_NE(pos, std::string_view::npos) << needle;
  int line = 1, col = 1;
  for (size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return absl::StrCat(line, ":", col);
}

// A small transit domain: an AUV moves along a static graph with function-valued transit times
// and samples vents.
inline constexpr std::string_view kTransitDomain = R"(
(define (domain transit)
  (:requirements :typing :durative-actions :negative-preconditions :equality)
  (:types auv location - object vent - location)
  (:constants surface - location)
  (:predicates (at ?a - auv ?l - location) (connected ?x ?y - location) (sampled ?v - vent))
  (:functions (transit ?x ?y - location) - number)
  (:durative-action go
    :parameters (?a - auv ?from ?to - location)
    :duration (= ?duration (transit ?from ?to))
    :condition (and (at start (at ?a ?from)) (over all (connected ?from ?to))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (at ?a ?from))) (at end (at ?a ?to))))
  (:durative-action sample
    :parameters (?a - auv ?v - vent)
    :duration (= ?duration 2.5)
    :condition (over all (at ?a ?v))
    :effect (at end (sampled ?v))))
)";

inline constexpr std::string_view kTransitProblem = R"(
(define (problem transit-1)
  (:domain transit)
  (:objects auv1 - auv wp island - location vent1 vent2 vent3 - vent)
  (:init (at auv1 surface)
         (connected surface wp) (connected wp surface) (connected wp vent1) (connected vent1 wp)
         (connected vent1 vent2) (connected vent2 vent1) (connected island island)
         (= (transit surface wp) 1.5) (= (transit wp surface) 1.5) (= (transit wp vent1) 2)
         (= (transit vent1 wp) 2) (= (transit vent1 vent2) 0.25)
         (= (transit island island) 1))
  (:goal (and (sampled vent2) (at auv1 surface)))
  (:metric minimize (total-time)))
)";

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_TESTS_PLANNER_PDDL_TEST_UTIL_H_
