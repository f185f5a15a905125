#include "executive/sim/pddl_mission.h"

#include <algorithm>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "planner/pddl/load.h"
#include "planner/pop/planner.h"
#include "planner/replan/mission.h"

namespace sextant::executive::sim {
namespace {

namespace replan = planner::replan;

replan::EditOptions SimEditOptions() {
  replan::EditOptions options;
  // The node budgets bound every search; the wall limit only guards against a runaway, so a
  // loaded machine gives the same repairs as an idle one (planner/replan/mission.h).
  options.splice.time_limit_seconds = 60;
  return options;
}

}  // namespace

absl::StatusOr<PddlMission> PlanPddlMission(const std::string& domain_file,
                                            const std::string& problem_file,
                                            const std::vector<planner::ContingentRule>& rules) {
  absl::StatusOr<planner::Task> task = planner::pddl::LoadTaskFromFiles(domain_file, problem_file);
  if (!task.ok()) return task.status();
  PddlMission out;
  out.resolution = task->resolution;
  out.nominal_durations.reserve(task->actions.size());
  for (const planner::GroundAction& a : task->actions) {
    out.nominal_durations.push_back(a.min_duration);
  }
  if (!rules.empty()) {
    if (absl::Status st = planner::ApplyContingentRules(*task, rules); !st.ok()) return st;
  }
  auto shared = std::make_shared<const planner::Task>(*std::move(task));
  absl::StatusOr<planner::pop::SolveResult> solved = planner::pop::Solve(shared, {});
  if (!solved.ok()) return solved.status();
  if (solved->outcome != planner::pop::Outcome::kSolved) {
    return absl::FailedPreconditionError(
        absl::StrCat("the planner found no plan: ", solved->reason));
  }
  out.plan = std::move(solved->plan);
  for (planner::Goal& g : out.plan.goals) {
    const bool science = g.fact >= 0 && out.plan.task->facts[g.fact].predicate == "sampled";
    g.policy = science ? planner::Policy::kEarliestStart : planner::Policy::kLatestStart;
  }
  return out;
}

std::vector<planner::ContingentRule> SpreadRules(double spread) {
  planner::ContingentRule r;
  r.action = "*";
  r.min_percent = 100 * (1 - spread);
  r.max_percent = 100 * (1 + spread);
  r.where = absl::StrCat("--spread ", spread);
  return {r};
}

GoalInserter ReplanGoalInserter() {
  return [](const Plan& current, const GoalRequest& g, Time now) -> absl::StatusOr<Plan> {
    replan::GoalSpec spec;
    spec.name = g.name;
    spec.literal =
        absl::StrCat("(", g.predicate, g.args.empty() ? "" : " ", absl::StrJoin(g.args, " "), ")");
    spec.window = g.window;
    spec.policy = g.policy;
    return replan::InsertGoal(current, spec, now, SimEditOptions());
  };
}

EndRepairer ReplanEndRepairer() {
  return [](const Plan& current, StepId step, Time at, Time now) -> absl::StatusOr<Plan> {
    const replan::EditOptions options = SimEditOptions();
    replan::Mission editor(current);
    // The end first, at its own time (the editor only executes at or after its now), then time
    // up to now: a timepoint that became overdue meanwhile is repaired too.
    absl::StatusOr<replan::EditResult> r = editor.ObserveStep(
        step, replan::ObservationKind::kEnded, std::max(at, editor.now()), options);
    if (!r.ok()) return r.status();
    if (r->outcome == replan::EditOutcome::kRefused) {
      return absl::FailedPreconditionError(absl::StrCat("refused: ", r->reason));
    }
    if (now > editor.now()) {
      absl::StatusOr<replan::EditResult> later = editor.AdvanceTime(now, options);
      if (!later.ok()) return later.status();
    }
    Plan out = std::move(editor).TakePlan();
    out.version = current.version + 1;
    return out;
  };
}

}  // namespace sextant::executive::sim
