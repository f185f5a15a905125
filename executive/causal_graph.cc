#include "executive/causal_graph.h"

#include <algorithm>
#include <tuple>
#include <utility>

namespace sextant::executive {
namespace {

struct RawEdge {
  StepId from;
  StepId to;
  LinkId link;
};

CausalCsr BuildCsr(std::vector<RawEdge> edges, int32_t num_steps) {
  // Sorted by (source, target, link) so that out-edge order, and therefore every search over the
  // graph, is deterministic.
  std::sort(edges.begin(), edges.end(), [](const RawEdge& a, const RawEdge& b) {
    return std::tie(a.from, a.to, a.link) < std::tie(b.from, b.to, b.link);
  });
  std::vector<std::pair<StepId, StepId>> pairs;
  std::vector<CausalEdge> props;
  pairs.reserve(edges.size());
  props.reserve(edges.size());
  for (const RawEdge& e : edges) {
    pairs.emplace_back(e.from, e.to);
    props.push_back(CausalEdge{e.link});
  }
  return CausalCsr(boost::edges_are_sorted, pairs.begin(), pairs.end(), props.begin(),
                   static_cast<CausalCsr::vertices_size_type>(num_steps));
}

}  // namespace

CausalGraph::CausalGraph(const planner::Plan& plan)
    : num_steps_(static_cast<int32_t>(plan.steps.size())), plan_version_(plan.version) {
  std::vector<RawEdge> fwd;
  fwd.reserve(plan.links.size());
  for (size_t i = 0; i < plan.links.size(); ++i) {
    const planner::CausalLink& l = plan.links[i];
    if (!l.active) continue;
    if (l.producer < 0 || l.producer >= num_steps_ || l.consumer < 0 ||
        l.consumer >= num_steps_) {
      continue;  // a dangling link cannot lead anywhere; Plan validation reports it elsewhere
    }
    if (!plan.steps[l.producer].active || !plan.steps[l.consumer].active) continue;
    fwd.push_back(RawEdge{l.producer, l.consumer, static_cast<LinkId>(i)});
  }
  std::vector<RawEdge> rev;
  rev.reserve(fwd.size());
  for (const RawEdge& e : fwd) rev.push_back(RawEdge{e.to, e.from, e.link});
  num_edges_ = static_cast<int32_t>(fwd.size());
  forward_ = BuildCsr(std::move(fwd), num_steps_);
  reverse_ = BuildCsr(std::move(rev), num_steps_);
}

std::vector<StepId> CausalGraph::Consumers(StepId step) const {
  std::vector<StepId> out;
  if (step < 0 || step >= num_steps_) return out;
  ForEachTarget(forward_, step, [&out](StepId s) { out.push_back(s); });
  return out;
}

size_t CausalGraph::MemoryBytes() const {
  // CSR: one row offset per vertex (+1) and one column index + property per edge, per direction.
  const size_t per_direction =
      (static_cast<size_t>(num_steps_) + 1) * sizeof(CausalCsr::edges_size_type) +
      static_cast<size_t>(num_edges_) * (sizeof(CausalCsr::vertex_descriptor) + sizeof(CausalEdge));
  return sizeof(*this) + 2 * per_direction;
}

}  // namespace sextant::executive
