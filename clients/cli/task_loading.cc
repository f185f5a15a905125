#include "clients/cli/task_loading.h"

#include <iostream>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "clients/cli/commands.h"
#include "planner/pddl/load.h"
#include "planner/pddl/rational.h"
#include "planner/plan/ipc_plan.h"

namespace sextant::cli {

void AddTaskArgs(CLI::App& command, TaskArgs& args) {
  command.add_option("DOMAIN", args.domain, "PDDL domain file")->required();
  command.add_option("PROBLEM", args.problem, "PDDL problem file")->required();
  command.add_option("--resolution", args.resolution,
                     "ticks per PDDL time unit; auto: the smallest multiple of 1000 at which every "
                     "duration and timed-literal time is exact (else 1e6, rounded). A number: "
                     "durations must then be whole ticks (or --round-durations)")
      ->capture_default_str();
  command.add_option("--epsilon", args.epsilon,
                     "minimum separation of interfering happenings, in time units")
      ->capture_default_str();
  command.add_flag("--round-durations", args.round_durations,
                   "with --resolution N: round durations that are not whole ticks instead of "
                   "refusing them");
}

absl::StatusOr<planner::Task> LoadTaskForCli(
    const TaskArgs& args, planner::pddl::GroundStats* stats,
    std::optional<std::chrono::steady_clock::time_point> deadline, planner::pddl::Pddl3Spec* pddl3) {
  planner::pddl::LoadOptions options;
  options.deadline = deadline;
  if (args.resolution != "auto") {
    absl::StatusOr<planner::Time> resolution = planner::ParseTime(args.resolution, 1);
    if (!resolution.ok() || *resolution <= 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--resolution ", args.resolution, " is not a positive whole number (or auto)"));
    }
    options.resolution = *resolution;
  }
  options.inexact_durations = args.round_durations ? planner::pddl::InexactDuration::kRound
                                                   : planner::pddl::InexactDuration::kRefuse;
  // The epsilon must be whole ticks at the task's resolution: known before loading when it is
  // given, after when the front end chooses it.
  auto parse_epsilon = [&args](planner::Time resolution) -> absl::StatusOr<planner::Time> {
    absl::StatusOr<planner::Time> epsilon = planner::ParseTime(args.epsilon, resolution);
    if (!epsilon.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--epsilon: ", std::string(epsilon.status().message())));
    }
    // ParseTime takes a decimal to the nearest tick at a resolution without exact decimals
    // (3000): the epsilon must still be exact.
    const std::optional<planner::pddl::Rational> exact =
        planner::pddl::Rational::FromDecimal(args.epsilon);
    if (exact && resolution % exact->den() != 0) {
      return absl::InvalidArgumentError(absl::StrCat("--epsilon: time ", args.epsilon,
                                                     " is not a whole number of ticks at resolution 1/",
                                                     resolution));
    }
    if (*epsilon <= 0) {
      return absl::InvalidArgumentError(absl::StrCat("--epsilon ", args.epsilon,
                                                     " must be at least one tick"));
    }
    return epsilon;
  };
  if (options.resolution) {
    if (absl::StatusOr<planner::Time> e = parse_epsilon(*options.resolution); !e.ok()) return e.status();
  }
  absl::StatusOr<planner::Task> task =
      pddl3 != nullptr ? planner::pddl::LoadTaskFromFilesWithPddl3(args.domain, args.problem, pddl3, options, stats)
                       : planner::pddl::LoadTaskFromFiles(args.domain, args.problem, options, stats);
  if (!task.ok()) return task.status();
  absl::StatusOr<planner::Time> epsilon = parse_epsilon(task->resolution);
  if (!epsilon.ok()) {
    if (options.resolution) return epsilon.status();
    return absl::InvalidArgumentError(absl::StrCat(
        epsilon.status().message(), " (the resolution chosen for this task; give --resolution)"));
  }
  task->epsilon = *epsilon;
  return task;
}

void PrintTaskSummary(std::ostream& out, const TaskArgs& args, const planner::Task& task,
                      const planner::pddl::GroundStats& stats) {
  out << "domain " << task.domain_name << " (" << args.domain << "), problem "
      << task.problem_name << " (" << args.problem << ")\n";
  out << absl::StrFormat(
      "parsed in %.1f ms, grounded in %.1f ms: %d schemas, %d ground actions, %d facts, "
      "%d static facts, %d timed literals, %d goals\n",
      stats.parse_seconds * 1e3, stats.ground_seconds * 1e3, stats.lifted_actions,
      stats.ground_actions, stats.facts, stats.static_facts, task.timed_literals.size(),
      task.goal_pos.size() + task.goal_neg.size());
  const int64_t dropped = stats.dropped_missing_function + stats.dropped_negative_duration +
                          stats.dropped_invalid_duration;
  if (dropped > 0) {
    out << absl::StrFormat(
        "dropped %d ground actions: %d need a function value :init lacks, %d have a negative "
        "duration, %d an invalid one\n",
        dropped, stats.dropped_missing_function, stats.dropped_negative_duration,
        stats.dropped_invalid_duration);
  }
  if (!task.fluents.empty() || !task.goal_numeric.empty()) {
    out << absl::StrFormat("numeric: %d fluents, %d numeric goals", task.fluents.size(), task.goal_numeric.size());
    if (stats.dropped_numeric > 0) {
      out << absl::StrFormat(", %d ground actions dropped by numeric conditions on static functions",
                             stats.dropped_numeric);
    }
    out << "\n";
  }
  if (!stats.resolution_note.empty()) out << "note: " << stats.resolution_note << "\n";
  if (stats.rounded_durations > 0) {
    out << "rounded " << stats.rounded_durations << " durations to whole ticks\n";
  }
  if (stats.unreachable_goals > 0) {
    out << "warning: " << stats.unreachable_goals
        << " goal facts are unreachable from the initial state\n";
  }
}

void FailBadInput(const absl::Status& status) {
  std::cerr << "sextant: " << status.message() << "\n";
  ExitWith(kExitBadInput);
}

void ExitWith(int code) { throw CLI::RuntimeError(code); }

}  // namespace sextant::cli
