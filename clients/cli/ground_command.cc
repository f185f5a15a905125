// sextant ground DOMAIN PROBLEM: parse and ground, print the statistics and optionally the
// ground facts and actions.

#include <iostream>
#include <memory>

#include "absl/strings/str_cat.h"
#include "clients/cli/commands.h"
#include "clients/cli/task_loading.h"
#include "planner/plan/ipc_plan.h"

namespace sextant::cli {
namespace {

struct GroundArgs {
  TaskArgs task;
  std::string list = "none";
};

std::string DurationText(const planner::GroundAction& a, planner::Time resolution) {
  if (a.min_duration == a.max_duration) {
    return absl::StrCat("[", planner::FormatTimeCompact(a.min_duration, resolution), "]");
  }
  return absl::StrCat("[", planner::FormatTimeCompact(a.min_duration, resolution), ", ",
                      planner::FormatTimeCompact(a.max_duration, resolution), "]");
}

void RunGround(const GroundArgs& args) {
  planner::pddl::GroundStats stats;
  absl::StatusOr<planner::Task> task = LoadTaskForCli(args.task, &stats);
  if (!task.ok()) FailBadInput(task.status());
  PrintTaskSummary(std::cout, args.task, *task, stats);
  const bool facts = args.list == "facts" || args.list == "all";
  const bool actions = args.list == "actions" || args.list == "all";
  if (facts) {
    std::cout << "facts:\n";
    for (size_t i = 0; i < task->facts.size(); ++i) {
      std::cout << "  " << i << " " << planner::FactToString(task->facts[i]) << "\n";
    }
  }
  if (actions) {
    std::cout << "actions:\n";
    for (size_t i = 0; i < task->actions.size(); ++i) {
      const planner::GroundAction& a = task->actions[i];
      std::cout << "  " << i << " " << planner::ActionToString(a) << " "
                << DurationText(a, task->resolution) << "\n";
    }
  }
}

}  // namespace

void RegisterGroundCommand(CLI::App& app) {
  auto args = std::make_shared<GroundArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ground", "Parse and ground a PDDL domain and problem; print statistics");
  AddTaskArgs(*cmd, args->task);
  cmd->add_option("--list", args->list, "also list: facts, actions or all")
      ->check(CLI::IsMember({"none", "facts", "actions", "all"}))
      ->capture_default_str();
  cmd->callback([args] { RunGround(*args); });
}

}  // namespace sextant::cli
