#ifndef SEXTANT_PLANNER_PDDL_LOAD_H_
#define SEXTANT_PLANNER_PDDL_LOAD_H_

// The PDDL front end: domain + problem text to a grounded Task.
//
//   pddl::GroundStats stats;
//   absl::StatusOr<Task> task = pddl::LoadTaskFromFiles("domain.pddl", "p01.pddl", {}, &stats);
//
// The subset read: PDDL 2.1 durative actions (:durative-action with (= ?duration e) or
// <= / >= bounds, at start / over all / at end conditions, at start / at end effects), negative
// conditions, equality, typing with `either`, :constants, static numeric functions (with values
// in :init, used in durations, "- number" declarations accepted), PDDL 2.2 timed initial
// literals, conjunctive goals with negative literals, (:metric minimize (total-time)). Names are
// case-insensitive (lower-cased). Durations and timed-literal times may be any rational value
// (1/3, 86/9, 0.5297): the Task's resolution is chosen so that they are whole ticks
// (LoadOptions, planner/pddl/options.h).
//
// Refused, with "file:line:col: unsupported feature: ..." (absl::StatusCode::kUnimplemented):
// instantaneous :action (write it as a durative action), numeric effects (increase, decrease,
// assign, ...), numeric conditions, conditional effects (when), quantifiers (forall, exists),
// disjunctions (or, imply), :derived, PDDL3 :constraints and preferences (at their place; read
// by LoadTaskWithPddl3 below), other metrics.
// Every other error is kInvalidArgument "file:line:col: what is wrong". Grounding blow-ups past
// the limits in LoadOptions are kResourceExhausted.

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "planner/pddl/options.h"
#include "planner/pddl/pddl3_spec.h"
#include "planner/task.h"

namespace sextant::planner::pddl {

// `domain_file` / `problem_file` only name the texts in error messages.
absl::StatusOr<Task> LoadTask(std::string_view domain_text, std::string_view domain_file,
                              std::string_view problem_text, std::string_view problem_file,
                              const LoadOptions& options = {}, GroundStats* stats = nullptr);

absl::StatusOr<Task> LoadTaskFromFiles(const std::string& domain_path, const std::string& problem_path,
                                       const LoadOptions& options = {}, GroundStats* stats = nullptr);

// As LoadTask, and a problem's PDDL3 goal preferences and :constraints (which LoadTask refuses
// at their place, kUnimplemented) resolved against the Task into `pddl3` (planner/pddl3 compiles
// them). The Task itself is the problem without them.
absl::StatusOr<Task> LoadTaskWithPddl3(std::string_view domain_text, std::string_view domain_file,
                                       std::string_view problem_text, std::string_view problem_file,
                                       Pddl3Spec* pddl3, const LoadOptions& options = {},
                                       GroundStats* stats = nullptr);
absl::StatusOr<Task> LoadTaskFromFilesWithPddl3(const std::string& domain_path, const std::string& problem_path,
                                                Pddl3Spec* pddl3, const LoadOptions& options = {},
                                                GroundStats* stats = nullptr);

// The whole file, or NotFound / Unavailable naming the path.
absl::StatusOr<std::string> ReadTextFile(const std::string& path);

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_LOAD_H_
