#include "planner/replan/partial_admission.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "stn/stnu.h"
#include "planner/uncertainty.h"

namespace sextant::planner::replan {

namespace {

// Why a goal the admission refused is at risk, in the most telling words there are: when
// durations that nature picks are involved and the goal would fit were they the plan's
// choice, the contingent steps and the deadline they can break (the dynamic-controllability
// conflict of that plan); otherwise the admission's own reason.
// `plan` with `spec` added, planned with the durations chosen and pointing at the real task
// again; nothing when the task has no contingent duration or not even that plan holds it.
std::optional<Plan> PlannedWithDurationsChosen(const Plan& plan, const GoalSpec& spec,
                                               const EditOptions& options) {
  const Task& task = *plan.task;
  if (std::none_of(task.actions.begin(), task.actions.end(),
                   [](const GroundAction& a) { return a.contingent; })) {
    return std::nullopt;
  }
  Plan trial = plan;
  trial.task = DurationsChosen(task);
  PlanEditor editor(std::move(trial));
  absl::StatusOr<EditResult> r = editor.AddGoal(spec, options);
  if (!r.ok() || (r->outcome != EditOutcome::kAdmitted &&
                  r->outcome != EditOutcome::kAdmittedWithDrops)) {
    return std::nullopt;
  }
  Plan nominal = std::move(editor).TakePlan();
  nominal.task = plan.task;  // nature picks the durations again
  return nominal;
}

// How far the contingent durations of `nominal`, all at their longest, overrun its other
// constraints, in total: each link still open is pinned at its longest (widened by the
// observation delay, as the plan's controllability check widens it: the executive learns an
// end up to a round late) in turn, in place of its own duration constraint. Where the rest
// allows it at most D < longest (the pin would close a negative cycle of weight D - longest),
// the overrun is longest - D and the link is pinned at D before the next one. 0 when they all
// fit at their longest (the plan fails only on what the executive can observe in time).
// D is asked of the network (a capped distance), not learnt from a refused pin: on a tight
// plan nearly every link overruns, and each refusal cost a propagation and a conflict
// explanation that nobody read. A link that the rest holds below its own upper bound keeps
// its constraint: its duration is D in every schedule already, the pin only raises its lower
// bound to D.
Time OverrunAtLongest(Plan nominal) {
  Time total = 0;
  for (const stn::ContingentLink& link : ContingentLinks(nominal)) {
    if (nominal.stn.IsExecuted(link.contingent)) continue;
    const Time longest = link.upper + nominal.observation_delay;
    const bool own = link.constraint >= 0 && nominal.stn.IsActive(link.constraint);
    if (own) {
      // With its own constraint [lower, upper], the distance is min(D, upper): below upper it
      // is D (>= lower: the plan is consistent).
      const Time d = nominal.stn.DistanceCapped(link.activation, link.contingent, link.upper);
      if (d < link.upper && d < longest) {
        total += longest - d;
        if (d > link.lower) {
          (void)nominal.stn.AddConstraint(link.activation, link.contingent, d, stn::kInfinity);
        }
        continue;
      }
      // The step's own duration constraint gives way to the pin.
      if (!nominal.stn.RemoveConstraint(link.constraint).ok()) continue;
    }
    const Time d = nominal.stn.DistanceCapped(link.activation, link.contingent, longest);
    if (d < link.lower) {
      // Not even its shortest fits: counted in full, and the link left without a pin (the
      // rest is measured without it).
      total += longest - d;
      continue;
    }
    total += longest - d;
    (void)nominal.stn.AddConstraint(link.activation, link.contingent, d, longest);
  }
  return total;
}

std::string WhyAtRisk(const Plan& plan, const GoalSpec& spec, const EditOptions& options,
                      const std::string& refusal, Time* deficit) {
  *deficit = 0;
  std::optional<Plan> chosen = PlannedWithDurationsChosen(plan, spec, options);
  // Not even with every duration chosen: the refusal says why.
  if (!chosen.has_value()) return refusal;
  Plan& nominal = *chosen;
  *deficit = OverrunAtLongest(nominal);
  const std::vector<stn::ContingentLink> links = ContingentLinks(nominal);
  stn::DcOptions dc;
  dc.reaction_delay = nominal.observation_delay;
  absl::StatusOr<stn::DcResult> check = stn::CheckDynamicControllability(nominal.stn, links, dc);
  if (!check.ok() || check->controllable) return refusal;
  // In the operator's words: the steps whose longest durations break it, and the deadlines
  // (bounds from the origin) on the conflict, in the mission's time texts.
  const TimeText& text = nominal.time_text;
  std::vector<std::string> steps, deadlines;
  for (int32_t i : check->links) {
    steps.push_back(absl::StrCat(links[i].label, " up to ", text.Duration(links[i].upper)));
  }
  for (const stn::ConstraintSide& side : check->constraints) {
    if (side.id < 0 || side.side != stn::Side::kMax) continue;
    const stn::Constraint& k = nominal.stn.constraint(side.id);
    if (k.from == stn::kOrigin && stn::IsFinite(k.max)) deadlines.push_back(text.Time(k.max));
  }
  return absl::StrCat(
      spec.literal, " fits only if the durations nature picks are kind: if ",
      absl::StrJoin(steps, ", "), " (their longest)",
      deadlines.empty() ? std::string(", the plan's orderings cannot all hold")
                        : absl::StrCat(", it cannot be met by ", absl::StrJoin(deadlines, ", ")));
}

std::string Percent(double p) {
  return absl::StrCat(static_cast<int64_t>(std::floor(100 * p + 1e-9)), "%");
}

}  // namespace

Time WorstCaseDeficit(const Plan& plan, const GoalSpec& spec, const EditOptions& options) {
  std::optional<Plan> chosen = PlannedWithDurationsChosen(plan, spec, options);
  return chosen.has_value() ? OverrunAtLongest(std::move(*chosen)) : 0;
}

absl::StatusOr<RiskyAdmission> AdmitNominally(
    const Plan& plan, const GoalSpec& spec, const EditOptions& options,
    const std::function<std::vector<double>(const Plan&)>& met_probability) {
  Plan trial = plan;
  trial.task = DurationsChosen(*plan.task);
  PlanEditor editor(std::move(trial));
  absl::StatusOr<EditResult> r = editor.AddGoal(spec, options);
  if (!r.ok()) return r.status();
  if (r->outcome != EditOutcome::kAdmitted && r->outcome != EditOutcome::kAdmittedWithDrops) {
    return absl::FailedPreconditionError(r->reason);
  }
  RiskyAdmission a;
  a.goal = r->goal;
  a.plan = std::move(editor).TakePlan();
  a.plan.task = plan.task;  // nature picks the durations again
  a.plan.admitted_on_risk = true;
  a.met = met_probability(a.plan);
  return a;
}

std::string BelowRiskBound(const Plan& plan, GoalId goal, const std::vector<double>& met,
                           double bound) {
  GoalId worst = -1;
  for (const Goal& g : plan.goals) {
    if (g.status != GoalStatus::kAdmitted || g.id >= static_cast<GoalId>(met.size())) continue;
    // The lowest; on a tie the new goal (the one the operator is asking about).
    const bool tie_for_new = g.id == goal && worst >= 0 && met[g.id] == met[worst];
    if (worst < 0 || met[g.id] < met[worst] || tie_for_new) worst = g.id;
  }
  if (worst < 0 || met[worst] >= bound) return "";
  const std::string who =
      worst == goal ? std::string("it") : absl::StrCat("goal ", plan.goals[worst].name);
  return absl::StrCat("planned with the durations chosen nominally, ", who, " would be met with ",
                      Percent(met[worst]), ", below the mission's ", Percent(bound));
}

absl::StatusOr<Plan> AdmitWhatFits(std::shared_ptr<const Task> task,
                                   const std::vector<ProblemGoal>& goals,
                                   const PartialAdmissionOptions& options,
                                   std::map<GoalId, Time>* deficits) {
  // The plan of nothing: the initial state and the timed literals. Planned on a copy of the
  // task without goals; the plan then points at the real task (the same facts and actions:
  // only the goal lists differ, and a plan's goals are its own).
  auto empty = std::make_shared<Task>(*task);
  empty->goal_pos.clear();
  empty->goal_neg.clear();
  pop::SolveOptions solve = options.solve;
  solve.time_text = options.time_text;
  absl::StatusOr<pop::SolveResult> solved = pop::Solve(empty, solve);
  if (!solved.ok()) return solved.status();
  if (solved->outcome != pop::Outcome::kSolved) {
    return absl::FailedPreconditionError(
        absl::StrCat("not even the plan without goals: ", solved->reason));
  }
  Plan plan = std::move(solved->plan);
  plan.task = task;
  plan.observation_delay = options.observation_delay;
  SetTimeText(plan, options.time_text);

  std::vector<ProblemGoal> order = goals;
  std::stable_sort(order.begin(), order.end(),
                   [](const ProblemGoal& a, const ProblemGoal& b) { return a.safety > b.safety; });
  // Nothing has run yet: replan first (EditOptions::replan_first).
  EditOptions edit = options.edit;
  edit.replan_first = true;
  int admitted = 0;
  std::vector<std::string> left_out;  // "goal: why", for a refusal of the whole mission
  for (const ProblemGoal& g : order) {
    const std::string text = FactToString(task->facts[g.fact]);
    GoalSpec spec;
    spec.literal = g.positive ? text : absl::StrCat("(not ", text, ")");
    spec.policy = g.policy;
    spec.safety = g.safety;
    PlanEditor editor(plan);
    absl::StatusOr<EditResult> r = editor.AddGoal(spec, edit);
    if (!r.ok()) return r.status();
    std::string odds;
    if (r->outcome == EditOutcome::kAdmitted || r->outcome == EditOutcome::kAdmittedWithDrops) {
      // In a plan admitted on its odds, the odds must still hold with this goal.
      if (editor.plan().admitted_on_risk && options.met_probability) {
        odds = BelowRiskBound(editor.plan(), r->goal, options.met_probability(editor.plan()),
                              options.min_met_probability);
      }
      if (odds.empty()) {
        plan = std::move(editor).TakePlan();
        ++admitted;
        continue;
      }
      r->reason = absl::StrCat("goal ", spec.literal, " was not admitted");
    }
    // Under a risk bound: admitted all the same when the odds are good enough.
    if (odds.empty() && options.min_met_probability > 0 && options.met_probability) {
      absl::StatusOr<RiskyAdmission> risky =
          AdmitNominally(plan, spec, edit, options.met_probability);
      if (risky.ok()) {
        odds = BelowRiskBound(risky->plan, risky->goal, risky->met, options.min_met_probability);
        if (odds.empty()) {
          plan = std::move(risky->plan);
          ++admitted;
          continue;
        }
      }
    }
    Goal at_risk;
    at_risk.id = static_cast<GoalId>(plan.goals.size());
    at_risk.name = spec.literal;
    at_risk.fact = g.fact;
    at_risk.positive = g.positive;
    at_risk.policy = g.policy;
    at_risk.safety = g.safety;
    at_risk.status = GoalStatus::kAtRisk;
    Time deficit = 0;
    const std::string why = WhyAtRisk(plan, spec, edit, r->reason, &deficit);
    at_risk.reason = absl::StrCat(
        "at risk: at creation, no plan could guarantee it together with the goals kept "
        "before it (safety goals first) for every declared duration; ",
        why, odds.empty() ? "" : "; ", odds);
    if (deficits != nullptr) (*deficits)[at_risk.id] = deficit;
    left_out.push_back(
        absl::StrCat(spec.literal, ": ", r->reason, odds.empty() ? "" : "; ", odds));
    plan.goals.push_back(std::move(at_risk));
  }
  // A mission of only the goals that already hold (back at the surface, where it starts)
  // would do nothing: that is a refusal, not a mission.
  const bool acts = std::any_of(plan.steps.begin(), plan.steps.end(), [](const Step& s) {
    return s.active && s.kind == StepKind::kAction;
  });
  if (admitted == 0 || !acts) {
    // Each goal left out with its own reason (a deadline, a duration, the battery): the
    // operator learns what to change, not only that nothing fits.
    return absl::FailedPreconditionError(absl::StrCat(
        admitted == 0 ? "not one goal can be guaranteed on its own"
                      : "not one goal that needs an action can be guaranteed (those that can "
                        "hold already)",
        left_out.empty() ? "" : ": ", absl::StrJoin(left_out, "; ")));
  }
  return plan;
}

}  // namespace sextant::planner::replan
