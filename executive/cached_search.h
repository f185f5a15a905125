#ifndef SEXTANT_EXECUTIVE_CACHED_SEARCH_H_
#define SEXTANT_EXECUTIVE_CACHED_SEARCH_H_

// "cached": the paper's decisions for every step at once, computed when a plan version is bound,
// then answered in O(1).
//
// Algorithm 2 gives a step the highest-priority policy among the goal steps it reaches along
// causal links. Reachability is the reverse of "can be reached from", so one multi-source
// breadth-first pass over the REVERSED causal graph per policy level (EARLIEST first), started
// at the goal steps carrying that policy, finds every step that reaches such a goal, in
// O(N + E) for the whole plan. Being a breadth-first search it needs no topological order and
// is exact on a cyclic graph too (a consistent plan's causal graph is a DAG, but nothing here
// relies on it). It also yields, for each step, the same goal the paper's search names: the
// nearest in causal links, ties to the lowest goal id (the pass is level-synchronous, and a
// vertex's goal is final before it is expanded, so a tie at equal distance is resolved by
// comparing goal ids).

#include <array>
#include <map>
#include <vector>

#include "executive/causal_graph.h"
#include "executive/policy_search.h"

namespace sextant::executive {

class CachedSearch : public PolicySearch {
 public:
  std::string_view name() const override { return "cached"; }
  void Bind(const planner::Plan* plan) override;
  PolicyDecision PolicyFor(StepId step, Happening at) override;
  std::vector<StepId> ExplainPath(StepId step, Happening at) override;
  size_t MemoryBytes() const override;

  // The plan version the cache was computed for (-1 when unbound).
  int64_t version() const { return version_; }

 private:
  struct Entry {
    GoalId goal = -1;
    StepId next = -1;  // the next step on a shortest causal path toward the goal step
    int32_t distance = 0;
    Policy policy = Policy::kLatestStart;
    PolicySource source = PolicySource::kDefault;
  };

  const planner::Plan* plan_ = nullptr;
  std::vector<Entry> entries_;  // indexed by StepId
  // For the few steps that carry their own policy but also lie on another step's path to a goal:
  // their next step toward that goal, per policy level (0 EARLIEST, 1 LATEST).
  std::map<StepId, std::array<StepId, 2>> own_next_;
  int64_t version_ = -1;
};

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_CACHED_SEARCH_H_
