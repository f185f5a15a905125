#ifndef SEXTANT_EXECUTIVE_CAUSAL_GRAPH_H_
#define SEXTANT_EXECUTIVE_CAUSAL_GRAPH_H_

// The causal graph view of a plan: one vertex per step (indexed by StepId, inactive steps stay
// as isolated vertices so ids need no remapping), one edge producer -> consumer per active causal
// link between active steps. Built once per plan version in O(N + E) as two compressed sparse
// row graphs (forward for the paper's search, reverse for the cached pass); the plan is only read.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "boost/graph/compressed_sparse_row_graph.hpp"
#include "planner/plan.h"

namespace sextant::executive {

using planner::LinkId;
using planner::StepId;

struct CausalEdge {
  LinkId link = -1;
};

// 32-bit vertex and edge indices: plans stay far below 2^32 steps, and half-size indices keep
// the graph in cache.
using CausalCsr = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property,
                                                     CausalEdge, boost::no_property, uint32_t,
                                                     uint32_t>;
using CausalVertex = CausalCsr::vertex_descriptor;

// The steps `g` has an edge to from `v`, in edge order.
template <typename Fn>
void ForEachTarget(const CausalCsr& g, StepId v, Fn fn) {
  auto [it, end] = boost::out_edges(static_cast<CausalVertex>(v), g);
  for (; it != end; ++it) fn(static_cast<StepId>(boost::target(*it, g)));
}

class CausalGraph {
 public:
  CausalGraph() = default;
  explicit CausalGraph(const planner::Plan& plan);

  const CausalCsr& forward() const { return forward_; }  // producer -> consumer
  const CausalCsr& reverse() const { return reverse_; }  // consumer -> producer
  int32_t num_steps() const { return num_steps_; }
  int32_t num_edges() const { return num_edges_; }
  int64_t plan_version() const { return plan_version_; }

  // Consumers of `step`'s effects, in (consumer, link) order; duplicates when several links
  // join the same pair.
  std::vector<StepId> Consumers(StepId step) const;

  size_t MemoryBytes() const;

 private:
  CausalCsr forward_;
  CausalCsr reverse_;
  int32_t num_steps_ = 0;
  int32_t num_edges_ = 0;
  int64_t plan_version_ = -1;
};

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_CAUSAL_GRAPH_H_
