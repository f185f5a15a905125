#ifndef SEXTANT_EXECUTIVE_BASELINE_SEARCH_H_
#define SEXTANT_EXECUTIVE_BASELINE_SEARCH_H_

// The paper's two strict baselines: every action proactive ("proactive") or every action
// deferred to its latest start ("deferred"). Goal steps keep their own goal's policy: they are
// bookkeeping, not vehicle actions, and a deferred goal step with no deadline would never be
// recorded as achieved.

#include "executive/policy_search.h"

namespace sextant::executive {

class BaselineSearch : public PolicySearch {
 public:
  explicit BaselineSearch(Policy policy) : policy_(policy) {}
  std::string_view name() const override {
    return policy_ == Policy::kEarliestStart ? "proactive" : "deferred";
  }
  void Bind(const planner::Plan* plan) override { plan_ = plan; }
  PolicyDecision PolicyFor(StepId step, Happening at) override;
  std::vector<StepId> ExplainPath(StepId step, Happening at) override;
  size_t MemoryBytes() const override { return sizeof(*this); }

 private:
  Policy policy_;
  const planner::Plan* plan_ = nullptr;
};

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_BASELINE_SEARCH_H_
