// Weighted soft goals (PDDL3 preferences) by greedy oversubscription over compiled tasks
// (planner/pddl3/README.md, "Weights").

#include <algorithm>
#include <chrono>
#include <memory>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "planner/pddl/names.h"
#include "planner/pddl3/pddl3.h"
#include "planner/pop/schedule.h"

namespace sextant::planner::pddl3 {
namespace {

using Clock = std::chrono::steady_clock;

// The plan with the original task's action ids (variants share names: the first is named, as
// a plan read from text would be).
IpcPlan ToOriginal(const Task& original, const Task& compiled, const IpcPlan& plan) {
  pddl::NameIndex names(original);
  IpcPlan out = plan;
  for (TimedAction& a : out.actions) {
    const GroundAction& g = compiled.actions[a.action];
    std::optional<ActionId> id = names.FindAction(g.schema, g.args);
    a.action = id ? *id : -1;
  }
  return out;
}

}  // namespace

absl::StatusOr<SoftSolveResult> SolveWithPreferences(const Task& task, const pddl::Pddl3Spec& spec,
                                                     const pop::SolveOptions& options) {
  const Clock::time_point begin = Clock::now();
  Clock::time_point deadline = options.search.deadline;
  if (options.search.time_limit_seconds >= 0) {
    deadline = std::min(deadline, begin + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(options.search.time_limit_seconds)));
  }
  const bool timed = deadline != Clock::time_point::max();
  int64_t expansions_left = options.search.max_expansions;

  std::vector<int> prefs;
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    if (!spec.constraints[i].hard()) prefs.push_back(static_cast<int>(i));
  }
  std::stable_sort(prefs.begin(), prefs.end(),
                   [&](int a, int b) { return spec.constraints[a].weight > spec.constraints[b].weight; });

  SoftSolveResult out;
  // One search of the task with `enabled` compiled in, with `share` of the budget left.
  auto attempt = [&](const std::vector<bool>& enabled, double share, const std::string& what,
                     SoftSolveResult* into) -> absl::Status {
    absl::StatusOr<CompiledPddl3> compiled = CompilePddl3(task, spec, enabled);
    if (!compiled.ok()) return compiled.status();
    ++into->attempts;
    into->compiled = std::make_shared<const Task>(std::move(compiled->task));
    if (!compiled->impossible.empty()) {
      into->result = pop::SolveResult();
      into->result.outcome = pop::Outcome::kUnsolvable;
      into->result.reason = compiled->impossible;
      into->notes.push_back(absl::StrCat(what, ": unsolvable: ", compiled->impossible));
      return absl::OkStatus();
    }
    pop::SolveOptions o = options;
    if (timed) {
      const auto left = deadline - Clock::now();
      o.search.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(left * share);
      o.search.time_limit_seconds = -1;
    }
    if (expansions_left >= 0) o.search.max_expansions = std::max<int64_t>(1, static_cast<int64_t>(expansions_left * share));
    absl::StatusOr<pop::SolveResult> r = pop::Solve(into->compiled, o);
    if (!r.ok()) return r.status();
    if (expansions_left >= 0) expansions_left = std::max<int64_t>(0, expansions_left - r->stats.expanded);
    into->notes.push_back(absl::StrCat(what, ": ", pop::OutcomeName(r->outcome),
                                       r->outcome == pop::Outcome::kSolved
                                           ? absl::StrCat(", makespan ", FormatTimeCompact(r->makespan, task.resolution))
                                           : absl::StrCat(": ", r->reason)));
    into->result = std::move(*r);
    if (into->result.outcome == pop::Outcome::kSolved) {
      into->plan = ToOriginal(task, *into->compiled, pop::ToIpcPlan(into->result.plan));
    }
    return absl::OkStatus();
  };
  auto finish = [&](SoftSolveResult* r) {
    if (r->result.outcome != pop::Outcome::kSolved) return;
    r->violated.clear();
    r->violated_weight = 0;
    for (int i : ViolatedConstraints(task, spec, r->plan)) {
      if (spec.constraints[i].hard()) {
        r->notes.push_back(absl::StrCat("internal error: the plan violates the hard constraint ",
                                        spec.constraints[i].text, " (", spec.constraints[i].where, ")"));
        continue;
      }
      r->violated.push_back(i);
      r->violated_weight += spec.constraints[i].weight;
    }
  };

  std::vector<bool> enabled(spec.constraints.size(), false);
  for (int p : prefs) enabled[p] = true;
  absl::Status s = attempt(enabled, prefs.empty() ? 1.0 : 0.5,
                           prefs.empty() ? "hard constraints" : "every preference", &out);
  if (!s.ok()) return s;
  if (prefs.empty() || out.result.outcome == pop::Outcome::kSolved || out.result.outcome == pop::Outcome::kCancelled) {
    finish(&out);
    return out;
  }
  // Greedy: the hard part alone, then each preference from the heaviest down, kept while a
  // plan is still found with it.
  std::fill(enabled.begin(), enabled.end(), false);
  SoftSolveResult best;
  best.attempts = out.attempts;
  best.notes = out.notes;
  s = attempt(enabled, 1.0 / static_cast<double>(prefs.size() + 1), "hard constraints only", &best);
  if (!s.ok()) return s;
  if (best.result.outcome != pop::Outcome::kSolved) return best;
  finish(&best);
  for (size_t k = 0; k < prefs.size(); ++k) {
    const int p = prefs[k];
    const pddl::Pddl3Constraint& c = spec.constraints[p];
    if (std::find(best.violated.begin(), best.violated.end(), p) == best.violated.end()) {
      enabled[p] = true;  // the plan in hand meets it already
      continue;
    }
    if (timed && Clock::now() >= deadline) break;
    if (expansions_left == 0) break;
    std::vector<bool> with = enabled;
    with[p] = true;
    SoftSolveResult trial;
    s = attempt(with, 1.0 / static_cast<double>(prefs.size() - k),
                absl::StrFormat("with preference %s (weight %g)", c.preference, c.weight), &trial);
    if (!s.ok()) return s;
    best.attempts += trial.attempts;
    best.notes.insert(best.notes.end(), trial.notes.begin(), trial.notes.end());
    if (trial.result.outcome == pop::Outcome::kSolved) {
      enabled = with;
      trial.attempts = best.attempts;
      trial.notes = best.notes;
      best = std::move(trial);
      finish(&best);
    }
  }
  return best;
}

}  // namespace sextant::planner::pddl3
