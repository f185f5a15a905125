#include "planner/pop/planner.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "planner/pop/lift.h"
#include "planner/pop/schedule.h"

namespace sextant::planner::pop {

std::string OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSolved:
      return "solved";
    case Outcome::kUnsolvable:
      return "unsolvable";
    case Outcome::kBudgetExhausted:
      return "budget exhausted";
    case Outcome::kCancelled:
      return "cancelled";
  }
  return "?";
}

absl::StatusOr<SolveResult> Solve(std::shared_ptr<const Task> task, const SolveOptions& options) {
  // The time limit covers compiling the task and setting up the search too: on a large task
  // (hundreds of thousands of ground actions) they take a noticeable part of a second.
  SearchOptions search_options = options.search;
  if (search_options.time_limit_seconds >= 0) {
    search_options.deadline = std::min(
        search_options.deadline,
        std::chrono::steady_clock::now() +
            std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                std::chrono::duration<double>(search_options.time_limit_seconds)));
  }
  absl::StatusOr<std::shared_ptr<const CompiledTask>> ct =
      CompiledTask::Create(std::move(task), options.window_goals);
  if (!ct.ok()) return ct.status();
  absl::StatusOr<std::unique_ptr<Search>> search = Search::Create(*ct, search_options);
  if (!search.ok()) return search.status();
  const SearchStatus status = (*search)->Run();
  SolveResult result;
  result.stats = (*search)->stats();
  result.reason = (*search)->reason();
  switch (status) {
    case SearchStatus::kSolved: {
      absl::StatusOr<Plan> plan = LiftToPlan(**ct, (*search)->solution(), options.time_text);
      if (!plan.ok()) return plan.status();  // a bug: the search's sequence is executable
      result.outcome = Outcome::kSolved;
      result.plan = std::move(*plan);
      result.makespan = Makespan(result.plan);
      break;
    }
    case SearchStatus::kUnsolvable:
      result.outcome = Outcome::kUnsolvable;
      break;
    case SearchStatus::kCancelled:
      result.outcome = Outcome::kCancelled;
      break;
    case SearchStatus::kBudgetExhausted:
    case SearchStatus::kRunning:
      result.outcome = Outcome::kBudgetExhausted;
      break;
  }
  return result;
}

}  // namespace sextant::planner::pop
