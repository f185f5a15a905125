#ifndef SEXTANT_CLIENTS_CLI_TASK_LOADING_H_
#define SEXTANT_CLIENTS_CLI_TASK_LOADING_H_

// What the offline subcommands share: the DOMAIN PROBLEM arguments and front-end options,
// loading and grounding with statistics, and leaving with an exit status.

#include <chrono>
#include <iosfwd>
#include <optional>
#include <string>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "planner/pddl/options.h"
#include "planner/pddl/pddl3_spec.h"
#include "planner/task.h"

namespace sextant::cli {

struct TaskArgs {
  std::string domain;
  std::string problem;
  std::string resolution = "auto";  // ticks per PDDL time unit, or "auto": chosen per task
  std::string epsilon = "0.001";    // in PDDL time units
  bool round_durations = false;
};

// Adds the DOMAIN and PROBLEM positionals and --resolution, --epsilon, --round-durations.
void AddTaskArgs(CLI::App& command, TaskArgs& args);

// Parses and grounds; the Task's epsilon is set from --epsilon. Errors keep the front end's
// "file:line:col: ..." text.
// `deadline`: grounding stops there (DEADLINE_EXCEEDED). `pddl3`: PDDL3 preferences and
// constraints are read into it (planner/pddl3); without it they are refused.
absl::StatusOr<planner::Task> LoadTaskForCli(
    const TaskArgs& args, planner::pddl::GroundStats* stats,
    std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt,
    planner::pddl::Pddl3Spec* pddl3 = nullptr);

// Two lines: names and what the front end did ("parsed and grounded in ...: N schemas, ...").
void PrintTaskSummary(std::ostream& out, const TaskArgs& args, const planner::Task& task,
                      const planner::pddl::GroundStats& stats);

// Prints "sextant: <status message>" on stderr and leaves with kExitBadInput.
[[noreturn]] void FailBadInput(const absl::Status& status);

// Leaves the command with `code` (main returns it). Never returns.
[[noreturn]] void ExitWith(int code);

}  // namespace sextant::cli

#endif  // SEXTANT_CLIENTS_CLI_TASK_LOADING_H_
