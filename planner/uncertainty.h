#ifndef SEXTANT_PLANNER_UNCERTAINTY_H_
#define SEXTANT_PLANNER_UNCERTAINTY_H_

// Contingent durations: which actions' durations nature picks, and in what range. A mission
// declares them (MissionConfig.contingent_durations, `--contingent go:90:130` on the
// simulators); the ground task then carries them (GroundAction::contingent with the range in
// [min_duration, max_duration]) and every plan of it is kept dynamically controllable
// (stn/stnu.h) over the contingent links of its steps (ContingentLinks).

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "planner/plan.h"
#include "planner/task.h"
#include "stn/stnu.h"

namespace sextant::planner {

struct ContingentRule {
  std::string action;      // an action schema ("go"), or "*" for every action
  // The range as percentages of the domain's duration: [min_percent% of its shortest,
  // max_percent% of its longest], rounded outwards to whole ticks. Both 0: the domain's own
  // bounds (its duration inequalities).
  double min_percent = 0;
  double max_percent = 0;
  std::string where;       // names the rule in errors: "config.contingent_durations[0]"
};

// Marks the actions the rules name contingent and widens their durations to the rules'
// ranges (a later rule for the same action wins). INVALID_ARGUMENT naming the rule's field for
// an unknown schema or percentages outside 0 < min <= 100 <= max <= 1000 (both 0 allowed);
// the task is left unchanged then.
absl::Status ApplyContingentRules(Task& task, const std::vector<ContingentRule>& rules);

// A rule's action: a durative action schema of the task ("go", any case) or "*";
// INVALID_ARGUMENT naming `where`.action otherwise.
absl::Status CheckRuleAction(const Task& task, const std::string& action,
                             const std::string& where);

// "go", "go:90:130", "*:95:110" (the simulators' --contingent). INVALID_ARGUMENT naming the
// text otherwise.
absl::StatusOr<ContingentRule> ParseContingentRule(std::string_view text);

// The contingent links of a plan: one per active action step whose action is contingent and
// whose duration is not zero, (start, end, [min, max]), labelled with the action. Failed steps
// are left out (their end will never be observed).
// A step under way past its upper bound (plus the observation delay) ran longer than the model
// foresaw: its link says it ends now (lower = upper = how long it has run), so that the rest is
// checked from now on, as the STN follows a late end.
std::vector<stn::ContingentLink> ContingentLinks(const Plan& plan);

// Empty when the plan has no contingent steps or is dynamically controllable from where it
// stands (executions and now in its STN, Plan::observation_delay as the reaction delay); else
// why not, naming the contingent steps and the constraints they can break.
std::string DynamicControlProblem(const Plan& plan);

}  // namespace sextant::planner

#endif  // SEXTANT_PLANNER_UNCERTAINTY_H_
