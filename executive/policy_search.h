#ifndef SEXTANT_EXECUTIVE_POLICY_SEARCH_H_
#define SEXTANT_EXECUTIVE_POLICY_SEARCH_H_

// The execution-policy searches (the paper's Algorithm 2 and its variants) behind one interface.
// The executive binds a search to its plan, tells it when a tick begins, and asks it for the
// policy of each enabled timepoint. Every answer says where the policy came from.
//
// Names for MakePolicySearch: "paper", "cached", "temporal", "proactive", "deferred".

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/plan.h"

namespace sextant::executive {

using planner::GoalId;
using planner::Happening;
using planner::Policy;
using planner::StepId;

// Why a step has the policy it has.
enum class PolicySource {
  kOwn,        // the step itself carries a policy (a goal step of a goal with a policy)
  kGoal,       // inherited from a goal step reached along causal links
  kTight,      // temporal: inherited from a goal whose earliest time waits on this timepoint
  kNotTight,   // temporal: causally leads to an EARLIEST goal, but the goal does not wait on it
  kDefault,    // nothing found: the default (LATEST_START)
  kBaseline,   // proactive / deferred baselines: one policy for everything
};

struct PolicyDecision {
  Policy policy = Policy::kLatestStart;
  PolicySource source = PolicySource::kDefault;
  GoalId goal = -1;        // the goal the policy came from (kOwn, kGoal, kTight, kNotTight)
  StepId goal_step = -1;   // that goal's step in the plan
  int32_t distance = 0;    // causal links from the step to goal_step (kGoal, kNotTight)
  friend bool operator==(const PolicyDecision&, const PolicyDecision&) = default;
};

// The paper's SelectPolicy: the highest of a fixed priority order, EARLIEST_START above
// LATEST_START; kNone is ignored; the default when nothing is left is LATEST_START.
Policy SelectPolicy(const std::vector<Policy>& policies);
int PolicyRank(Policy p);  // higher wins; kNone ranks lowest
std::string_view PolicyName(Policy p);          // "EARLIEST_START", "LATEST_START", "NONE"
std::string_view PolicySourceName(PolicySource s);

// The policy a goal step carries: its goal's policy, or kNone (also for non-goal steps).
Policy OwnPolicy(const planner::Plan& plan, StepId step);

class PolicySearch {
 public:
  virtual ~PolicySearch() = default;
  virtual std::string_view name() const = 0;

  // Binds the search to `plan` (kept by pointer: it must outlive the binding, and its causal
  // structure must not change without a new Bind). Called for every new plan version; drops
  // everything computed for an earlier one.
  virtual void Bind(const planner::Plan* plan) = 0;

  // Called at the start of every tick, after now advanced and observations were applied (the
  // STN bounds are those the tick's decisions will see). Searches that depend on time refresh.
  virtual void BeginTick() {}

  // The policy of the timepoint `at` of `step`. The paper's token policy does not depend on
  // which happening; the temporal search does. An unknown or inactive step gets the default.
  virtual PolicyDecision PolicyFor(StepId step, Happening at = Happening::kStart) = 0;

  // The path behind the answer PolicyFor gave: steps from `step` to the goal step the policy
  // came from, both included (just {step} for kOwn); empty for kDefault and kBaseline.
  virtual std::vector<StepId> ExplainPath(StepId step, Happening at = Happening::kStart) = 0;

  // Bytes held for the bound plan (the cost of caching, for the benchmarks).
  virtual size_t MemoryBytes() const = 0;

  // Snapshots: what a search keeps from one question to the next that its answers depend on
  // beyond Bind(plan) (TemporalSearch: the tight labels of the last tick, taken from the bounds
  // as they were then). Caches that only save time are not part of it: a search rebuilt by
  // Bind answers the same. Empty for searches that keep nothing (the default).
  virtual std::vector<int32_t> ExportState() const { return {}; }
  // After Bind: restores ExportState's output. False when it does not fit the bound plan.
  virtual bool ImportState(const std::vector<int32_t>& state) { return state.empty(); }
};

// "paper" | "cached" | "temporal" | "proactive" | "deferred"; INVALID_ARGUMENT naming the
// unknown name and the known ones otherwise.
absl::StatusOr<std::unique_ptr<PolicySearch>> MakePolicySearch(std::string_view name);
const std::vector<std::string>& PolicySearchNames();

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_POLICY_SEARCH_H_
