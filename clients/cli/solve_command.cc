// sextant solve DOMAIN PROBLEM: the offline planner. The plan (IPC format, exact times, the
// earliest schedule of the partial-order plan) goes to stdout, after comment lines (PDDL3's
// violated preferences, the metric's value); statistics go to stderr.

#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "absl/strings/str_format.h"
#include "clients/cli/commands.h"
#include "clients/cli/task_loading.h"
#include "planner/pddl3/pddl3.h"
#include "planner/plan/ipc_plan.h"
#include "planner/plan/validator.h"
#include "planner/pop/planner.h"
#include "planner/pop/schedule.h"

namespace sextant::cli {
namespace {

// Exit statuses of `sextant solve` (besides kExitOk and kExitBadInput).
constexpr int kExitUnsolvable = 3;
constexpr int kExitBudgetExhausted = 4;

struct SolveArgs {
  TaskArgs task;
  double time_limit = 60;
  int64_t max_expansions = -1;
  int64_t improve_expansions = -1;
  bool quiet = false;
};

void RunSolve(const SolveArgs& args) {
  // --time-limit bounds the whole run: the search gets what parsing and grounding left.
  const auto begin = std::chrono::steady_clock::now();
  const auto deadline = begin + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(args.time_limit));
  planner::pddl::GroundStats ground_stats;
  planner::pddl::Pddl3Spec pddl3;
  absl::StatusOr<planner::Task> task = LoadTaskForCli(args.task, &ground_stats, deadline, &pddl3);
  if (!task.ok() && absl::IsDeadlineExceeded(task.status())) {
    std::cerr << "sextant: gave up: " << task.status().message() << "\n";
    ExitWith(kExitBudgetExhausted);
    return;
  }
  if (!task.ok()) FailBadInput(task.status());
  if (!args.quiet) PrintTaskSummary(std::cerr, args.task, *task, ground_stats);
  auto shared = std::make_shared<const planner::Task>(std::move(*task));
  planner::pop::SolveOptions options;
  options.search.time_limit_seconds = args.time_limit;
  options.search.deadline = deadline;
  options.search.max_expansions = args.max_expansions;
  options.search.improve_expansions = args.improve_expansions;
  // PDDL3: constraints compiled into the task, preferences as weighted soft goals
  // (planner/pddl3/README.md); the plan's comment lines name the preferences it violates.
  std::string plan_comments;
  absl::StatusOr<planner::pop::SolveResult> result = absl::UnknownError("not run");
  if (!pddl3.empty()) {
    absl::StatusOr<planner::pddl3::SoftSolveResult> soft =
        planner::pddl3::SolveWithPreferences(*shared, pddl3, options);
    if (!soft.ok()) FailBadInput(soft.status());
    int32_t hard = 0;
    int32_t prefs = 0;
    for (const auto& c : pddl3.constraints) (c.hard() ? hard : prefs) += 1;
    if (!args.quiet) {
      std::cerr << "pddl3: " << hard << " constraints, " << prefs << " preferences; " << soft->attempts
                << (soft->attempts == 1 ? " search\n" : " searches\n");
      for (const std::string& note : soft->notes) std::cerr << "pddl3: " << note << "\n";
    }
    if (soft->result.outcome == planner::pop::Outcome::kSolved && prefs > 0) {
      double total = 0;
      for (const auto& c : pddl3.constraints) total += c.hard() ? 0 : c.weight;
      std::string line = absl::StrFormat("; preferences: %d of %d violated, weight %g of %g", soft->violated.size(),
                                         prefs, soft->violated_weight, total);
      plan_comments += line + "\n";
      for (int i : soft->violated) {
        const auto& c = pddl3.constraints[i];
        plan_comments += absl::StrFormat("; violated: %s (weight %g) %s at %s\n", c.preference, c.weight, c.text,
                                         c.where);
      }
      if (!args.quiet) std::cerr << plan_comments;
    }
    result = std::move(soft->result);
  } else {
    result = planner::pop::Solve(shared, options);
  }
  if (!result.ok()) FailBadInput(result.status());
  const planner::pop::SearchStats& s = result->stats;
  if (!args.quiet) {
    std::cerr << absl::StrFormat(
        "search: %s in %.1f ms; %d expanded, %d generated, %d evaluated, %d duplicates, %d "
        "temporally inconsistent, %d dead ends (%d too late for a deadline, %d in no goal order); "
        "initial h %d; "
        "first plan after %d expansions (%.1f ms), %d plans\n",
        planner::pop::OutcomeName(result->outcome), s.seconds * 1e3, s.expanded, s.generated,
        s.evaluated, s.duplicates, s.temporally_inconsistent, s.dead_ends, s.too_late, s.trapped,
        s.initial_h,
        s.first_solution_expanded, s.first_solution_seconds * 1e3, s.solutions);
  }
  switch (result->outcome) {
    case planner::pop::Outcome::kSolved: {
      const planner::Plan& plan = result->plan;
      int32_t actions = 0;
      for (const planner::Step& step : plan.steps) {
        actions += step.kind == planner::StepKind::kAction ? 1 : 0;
      }
      if (!args.quiet) {
        std::cerr << absl::StrFormat(
            "plan: %d actions, %d causal links, %d orderings, makespan %s\n", actions,
            plan.links.size(), plan.orderings.size(),
            planner::FormatTimeCompact(result->makespan, shared->resolution));
      }
      // The metric's value, as VAL computes it on the printed plan (planner/plan/validator.h).
      if (shared->metric) {
        absl::StatusOr<planner::ValidationReport> report =
            planner::ValidatePlan(*shared, planner::pop::ToIpcPlan(plan));
        const std::optional<double> value =
            report.ok() ? planner::MetricValue(*shared, *report) : std::nullopt;
        const std::string text =
            value ? planner::MetricValueText(*shared->metric, *value)
                  : shared->metric->text + " = ? (the plan does not validate: a bug, please report it)";
        if (!args.quiet) std::cerr << "metric: " << text << "\n";
        if (!shared->metric->IsMakespan()) plan_comments += "; metric: " + text + "\n";
      }
      std::cout << plan_comments << planner::pop::FormatIpcPlan(plan);
      return;
    }
    case planner::pop::Outcome::kUnsolvable:
      std::cerr << "sextant: no plan: " << result->reason << "\n";
      ExitWith(kExitUnsolvable);
      return;
    case planner::pop::Outcome::kBudgetExhausted:
    case planner::pop::Outcome::kCancelled:
      std::cerr << "sextant: gave up: " << result->reason << "\n";
      ExitWith(kExitBudgetExhausted);
      return;
  }
}

}  // namespace

void RegisterSolveCommand(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Plan a PDDL temporal problem: IPC-format plan on stdout, statistics on stderr.\n"
      "A (:metric ...) over fluents is optimised after the first plan; its value heads\n"
      "the plan as a comment ('; metric: minimize (total-fuel-used) = 42').\n"
      "Exit status: 0 solved, 2 bad input, 3 unsolvable (a goal is unreachable or the\n"
      "search space is exhausted), 4 budget exhausted (--time-limit, --max-expansions)");
  AddTaskArgs(*cmd, args->task);
  cmd->add_option("--time-limit", args->time_limit,
                  "time limit in seconds for the whole run (parsing, grounding, search)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-expansions", args->max_expansions,
                  "search node budget (negative: unbounded)")
      ->capture_default_str();
  cmd->add_option("--improve-expansions", args->improve_expansions,
                  "after the first plan, search this many more expansions for an earlier-finishing "
                  "one (negative: as many as the first plan took, at least 1000, and as many again "
                  "ordered by makespan so far where those found a better plan; 0: keep the first "
                  "plan as found, useless actions included); where compressed actions bring the "
                  "first plan sooner, a search without them runs after it too")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no statistics on stderr");
  cmd->callback([args] { RunSolve(*args); });
}

}  // namespace sextant::cli
