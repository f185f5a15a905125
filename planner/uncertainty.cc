#include "planner/uncertainty.h"

#include <cmath>
#include <cstdlib>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace sextant::planner {

namespace {

// Percent of a duration, rounded outwards: down for the shortest, up for the longest, so that
// the range always holds every duration the rule allows. The 1e-9 absorbs binary fractions
// (90% of 10 is 9, not 8.999...).
Time Scaled(Time d, double percent, bool up) {
  const double v = static_cast<double>(d) * percent / 100.0;
  return static_cast<Time>(up ? std::ceil(v - 1e-9) : std::floor(v + 1e-9));
}

}  // namespace

absl::Status CheckRuleAction(const Task& task, const std::string& action,
                             const std::string& where) {
  const std::string lower = absl::AsciiStrToLower(action);
  if (lower.empty()) return absl::InvalidArgumentError(absl::StrCat(where, ".action: empty"));
  if (lower == "*") return absl::OkStatus();
  for (const SchemaInfo& s : task.schemas) {
    if (s.name == lower) return absl::OkStatus();
  }
  return absl::InvalidArgumentError(absl::StrCat(where, ".action: no durative action '", action,
                                                 "' in domain ", task.domain_name));
}

absl::Status ApplyContingentRules(Task& task, const std::vector<ContingentRule>& rules) {
  // Check everything first: a refused rule leaves the task as it was.
  for (const ContingentRule& r : rules) {
    if (absl::Status st = CheckRuleAction(task, r.action, r.where); !st.ok()) return st;
    const bool domain_bounds = r.min_percent == 0 && r.max_percent == 0;
    if (!domain_bounds && !(r.min_percent > 0 && r.min_percent <= 100)) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".min_percent: ", r.min_percent, " is not in (0, 100]"));
    }
    if (!domain_bounds && !(r.max_percent >= 100 && r.max_percent <= 1000)) {
      return absl::InvalidArgumentError(absl::StrCat(
          r.where, ".max_percent: ", r.max_percent, " is not in [100, 1000]"));
    }
  }
  for (GroundAction& a : task.actions) {
    const ContingentRule* rule = nullptr;
    for (const ContingentRule& r : rules) {
      const std::string action = absl::AsciiStrToLower(r.action);
      if (action == "*" || action == a.schema) rule = &r;
    }
    if (rule == nullptr) continue;
    a.contingent = true;
    if (rule->min_percent == 0 && rule->max_percent == 0) continue;
    a.min_duration = Scaled(a.min_duration, rule->min_percent, /*up=*/false);
    a.max_duration = Scaled(a.max_duration, rule->max_percent, /*up=*/true);
  }
  return absl::OkStatus();
}

absl::StatusOr<ContingentRule> ParseContingentRule(std::string_view view) {
  const std::string text(view);  // Debian's Abseil takes its own string_view, not std's
  const std::vector<std::string> parts = absl::StrSplit(text, ':');
  ContingentRule r;
  r.where = absl::StrCat("--contingent ", text);
  r.action = parts[0];
  if (parts.size() != 1 && parts.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--contingent '", text, "': expected ACTION or ACTION:MIN_PERCENT:MAX_PERCENT"));
  }
  if (parts.size() == 3 && (!absl::SimpleAtod(parts[1], &r.min_percent) ||
                            !absl::SimpleAtod(parts[2], &r.max_percent))) {
    return absl::InvalidArgumentError(
        absl::StrCat("--contingent '", text, "': the percentages must be numbers"));
  }
  if (r.action.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--contingent '", text, "': no action"));
  }
  return r;
}

std::vector<stn::ContingentLink> ContingentLinks(const Plan& plan) {
  std::vector<stn::ContingentLink> links;
  if (plan.task == nullptr) return links;
  // Most tasks have no contingent action: then there is nothing to look up (Valid() asks this
  // for every plan the replanner tries).
  bool any = false;
  for (const GroundAction& a : plan.task->actions) any = any || a.contingent;
  if (!any) return links;
  // The duration constraint of each step (start -> end), found in one pass: the link stands
  // for it (nature's range, not a requirement the executive must meet).
  absl::flat_hash_map<std::pair<stn::TimepointId, stn::TimepointId>, stn::ConstraintId> duration;
  for (stn::ConstraintId c = 0; c < plan.stn.num_constraint_ids(); ++c) {
    if (!plan.stn.IsActive(c)) continue;
    const stn::Constraint& k = plan.stn.constraint(c);
    duration.try_emplace({k.from, k.to}, c);
  }
  for (const Step& s : plan.steps) {
    if (!s.active || s.kind != StepKind::kAction || s.start == s.end) continue;
    if (s.status == StepStatus::kFailed) continue;
    if (s.action < 0 || s.action >= static_cast<ActionId>(plan.task->actions.size())) continue;
    const GroundAction& a = plan.task->actions[s.action];
    if (!a.contingent) continue;
    // An executed end is a fact, not a choice of nature any more (and may lie outside the
    // bounds: an end the replanner absorbed), so its link is left out.
    if (plan.stn.IsExecuted(s.end)) continue;
    stn::ContingentLink l;
    l.activation = s.start;
    l.contingent = s.end;
    l.lower = a.min_duration;
    l.upper = a.max_duration;
    if (plan.stn.IsExecuted(s.start) && stn::IsFinite(plan.stn.now())) {
      const Time ran = plan.stn.now() - plan.stn.lb(s.start);
      // Running past its bounds: the model did not foresee it, and the end comes when it
      // comes. It is checked as ending now (within the observation delay), as the STN
      // follows a late end with now, so that what depends on it is planned from now on.
      if (ran > a.max_duration + plan.observation_delay) l.lower = l.upper = ran;
    }
    l.label = ActionToString(a);
    if (auto it = duration.find({s.start, s.end}); it != duration.end()) {
      const stn::Constraint& k = plan.stn.constraint(it->second);
      // Only the duration itself: a tighter or other constraint between the two stays a
      // requirement (and a plan that squeezes nature's range is then not controllable).
      if (k.min == a.min_duration && k.max == a.max_duration) l.constraint = it->second;
    }
    links.push_back(std::move(l));
  }
  return links;
}

std::string DynamicControlProblem(const Plan& plan) {
  const std::vector<stn::ContingentLink> links = ContingentLinks(plan);
  if (links.empty()) return "";
  stn::DcOptions options;
  options.reaction_delay = plan.observation_delay;
  absl::StatusOr<stn::DcResult> r = stn::CheckDynamicControllability(plan.stn, links, options);
  if (!r.ok()) return std::string(r.status().message());
  return r->controllable ? "" : r->message;
}

}  // namespace sextant::planner
