#include "executive/baseline_search.h"

namespace sextant::executive {

PolicyDecision BaselineSearch::PolicyFor(StepId step, Happening /*at*/) {
  PolicyDecision d;
  if (plan_ == nullptr || step < 0 || step >= static_cast<StepId>(plan_->steps.size()) ||
      !plan_->steps[step].active) {
    return d;  // not a step of the plan: the default
  }
  {
    const Policy own = OwnPolicy(*plan_, step);
    if (own != Policy::kNone) {
      d.policy = own;
      d.source = PolicySource::kOwn;
      d.goal = plan_->steps[step].goal;
      d.goal_step = step;
      return d;
    }
  }
  d.policy = policy_;
  d.source = PolicySource::kBaseline;
  return d;
}

std::vector<StepId> BaselineSearch::ExplainPath(StepId step, Happening at) {
  if (PolicyFor(step, at).source == PolicySource::kOwn) return {step};
  return {};
}

}  // namespace sextant::executive
