#include "executive/paper_search.h"

#include <algorithm>
#include <tuple>

#include "boost/graph/breadth_first_search.hpp"
#include "boost/pending/queue.hpp"

namespace sextant::executive {
namespace {

// Marks what the search reaches and collects the policies of the goal steps among it.
class CollectVisitor : public boost::default_bfs_visitor {
 public:
  struct Found {
    Policy policy;
    int32_t dist;
    GoalId goal;
    StepId step;
  };

  CollectVisitor(const planner::Plan& plan, StepId root, std::vector<int32_t>& dist,
                 std::vector<StepId>& pred, std::vector<StepId>& touched,
                 std::vector<Found>& found)
      : plan_(plan), root_(root), dist_(dist), pred_(pred), touched_(touched), found_(found) {}

  template <typename Vertex, typename Graph>
  void discover_vertex(Vertex v, const Graph&) const {
    const StepId s = static_cast<StepId>(v);
    touched_.push_back(s);
    if (s == root_) return;  // T itself: its own policy was checked before searching
    const Policy p = OwnPolicy(plan_, s);
    if (p != Policy::kNone) found_.push_back(Found{p, dist_[s], plan_.steps[s].goal, s});
  }

  template <typename Edge, typename Graph>
  void tree_edge(Edge e, const Graph& g) const {
    const StepId from = static_cast<StepId>(boost::source(e, g));
    const StepId to = static_cast<StepId>(boost::target(e, g));
    dist_[to] = dist_[from] + 1;
    pred_[to] = from;
  }

 private:
  const planner::Plan& plan_;
  StepId root_;
  std::vector<int32_t>& dist_;
  std::vector<StepId>& pred_;
  std::vector<StepId>& touched_;
  std::vector<Found>& found_;
};

}  // namespace

void PaperSearch::Bind(const planner::Plan* plan) {
  plan_ = plan;
  graph_ = plan != nullptr ? CausalGraph(*plan) : CausalGraph();
  const size_t n = static_cast<size_t>(graph_.num_steps());
  color_.assign(n, boost::white_color);
  dist_.assign(n, 0);
  pred_.assign(n, -1);
  touched_.clear();
  last_step_ = -1;
}

PolicyDecision PaperSearch::Search(StepId step) {
  PolicyDecision d;
  last_step_ = -1;
  if (plan_ == nullptr || step < 0 || step >= graph_.num_steps() || !plan_->steps[step].active) {
    return d;
  }
  const Policy own = OwnPolicy(*plan_, step);
  if (own != Policy::kNone) {  // "if T has Policy then return T -> Policy"
    d.policy = own;
    d.source = PolicySource::kOwn;
    d.goal = plan_->steps[step].goal;
    d.goal_step = step;
    last_step_ = step;
    return d;
  }
  for (StepId s : touched_) {
    color_[s] = boost::white_color;
    pred_[s] = -1;
  }
  touched_.clear();
  std::vector<CollectVisitor::Found> found;
  dist_[step] = 0;
  CollectVisitor vis(*plan_, step, dist_, pred_, touched_, found);
  boost::queue<CausalVertex> queue;
  auto color = boost::make_iterator_property_map(color_.begin(),
                                                 boost::get(boost::vertex_index, graph_.forward()));
  boost::breadth_first_visit(graph_.forward(), static_cast<CausalVertex>(step),
                             queue, vis, color);
  last_step_ = step;

  std::vector<Policy> policies;
  policies.reserve(found.size());
  for (const auto& f : found) policies.push_back(f.policy);
  const Policy selected = SelectPolicy(policies);
  const CollectVisitor::Found* best = nullptr;
  for (const auto& f : found) {
    if (f.policy != selected) continue;
    if (best == nullptr || std::tie(f.dist, f.goal) < std::tie(best->dist, best->goal)) best = &f;
  }
  d.policy = selected;
  if (best != nullptr) {
    d.source = PolicySource::kGoal;
    d.goal = best->goal;
    d.goal_step = best->step;
    d.distance = best->dist;
  }
  return d;
}

PolicyDecision PaperSearch::PolicyFor(StepId step, Happening /*at*/) { return Search(step); }

std::vector<StepId> PaperSearch::ExplainPath(StepId step, Happening /*at*/) {
  const PolicyDecision d = Search(step);
  if (d.source == PolicySource::kOwn) return {step};
  if (d.source != PolicySource::kGoal) return {};
  std::vector<StepId> path;
  for (StepId s = d.goal_step; s != -1; s = (s == step ? -1 : pred_[s])) path.push_back(s);
  std::reverse(path.begin(), path.end());
  return path;
}

size_t PaperSearch::MemoryBytes() const {
  return sizeof(*this) + graph_.MemoryBytes() +
         color_.capacity() * sizeof(boost::default_color_type) +
         dist_.capacity() * sizeof(int32_t) + pred_.capacity() * sizeof(StepId) +
         touched_.capacity() * sizeof(StepId);
}

}  // namespace sextant::executive
