#include "executive/policy_search.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "executive/baseline_search.h"
#include "executive/cached_search.h"
#include "executive/paper_search.h"
#include "executive/temporal_search.h"

namespace sextant::executive {

int PolicyRank(Policy p) {
  switch (p) {
    case Policy::kEarliestStart:
      return 2;
    case Policy::kLatestStart:
      return 1;
    case Policy::kNone:
      return 0;
  }
  return 0;
}

Policy SelectPolicy(const std::vector<Policy>& policies) {
  Policy best = Policy::kNone;
  for (Policy p : policies) {
    if (PolicyRank(p) > PolicyRank(best)) best = p;
  }
  return best == Policy::kNone ? Policy::kLatestStart : best;
}

std::string_view PolicyName(Policy p) {
  switch (p) {
    case Policy::kEarliestStart:
      return "EARLIEST_START";
    case Policy::kLatestStart:
      return "LATEST_START";
    case Policy::kNone:
      return "NONE";
  }
  return "NONE";
}

std::string_view PolicySourceName(PolicySource s) {
  switch (s) {
    case PolicySource::kOwn:
      return "own";
    case PolicySource::kGoal:
      return "goal";
    case PolicySource::kTight:
      return "tight";
    case PolicySource::kNotTight:
      return "not-tight";
    case PolicySource::kDefault:
      return "default";
    case PolicySource::kBaseline:
      return "baseline";
  }
  return "default";
}

Policy OwnPolicy(const planner::Plan& plan, StepId step) {
  if (step < 0 || step >= static_cast<StepId>(plan.steps.size())) return Policy::kNone;
  const planner::Step& s = plan.steps[step];
  if (!s.active || s.kind != planner::StepKind::kGoal) return Policy::kNone;
  if (s.goal < 0 || s.goal >= static_cast<GoalId>(plan.goals.size())) return Policy::kNone;
  return plan.goals[s.goal].policy;
}

const std::vector<std::string>& PolicySearchNames() {
  static const auto* names =
      new std::vector<std::string>{"paper", "cached", "temporal", "proactive", "deferred"};
  return *names;
}

absl::StatusOr<std::unique_ptr<PolicySearch>> MakePolicySearch(std::string_view name) {
  if (name == "paper") return std::unique_ptr<PolicySearch>(new PaperSearch());
  if (name == "cached") return std::unique_ptr<PolicySearch>(new CachedSearch());
  if (name == "temporal") return std::unique_ptr<PolicySearch>(new TemporalSearch());
  if (name == "proactive") {
    return std::unique_ptr<PolicySearch>(new BaselineSearch(Policy::kEarliestStart));
  }
  if (name == "deferred") {
    return std::unique_ptr<PolicySearch>(new BaselineSearch(Policy::kLatestStart));
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown policy search \"", std::string(name),
                                                 "\"; known: ",
                                                 absl::StrJoin(PolicySearchNames(), ", ")));
}

}  // namespace sextant::executive
