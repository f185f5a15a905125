// Removing an edge: bounds may loosen, but only where the removed edge was on the shortest path
// that set them.
//
// Each bound keeps the edge that set it (its parent in the shortest-path tree from the origin
// for ub, in the reverse tree for lb). Every other timepoint keeps a tree path that avoids the
// removed edge, so its bound is unchanged. The affected ones are exactly the subtree below the
// removed edge: it is collected by walking edges whose head names that edge as parent, reset,
// seeded from its remaining edges into the unaffected part, and settled by a Dijkstra restricted
// to the subtree (Ramalingam & Reps style). Cost: the affected timepoints and their edges.

#include "stn/network_impl.h"

namespace sextant::stn {

using internal::IsNowRef;
using internal::kNoEdge;
using internal::kWideInf;
using internal::NowRef;

void Network::Impl::LoosenAfterRemoval(EdgeRef e) {
  one_edge_.assign(1, e);
  if (!IsNowRef(e)) LoosenUb(one_edge_);  // a now edge leads into the origin: never a ub parent
  LoosenLb(one_edge_);
}

void Network::Impl::LoosenUb(const std::vector<EdgeRef>& removed) {
  NewEpoch();
  list_.clear();
  for (const EdgeRef e : removed) {
    if (IsNowRef(e)) continue;
    const TimepointId head = To(e);
    if (ub_parent_[head] != e || Marked(head)) continue;
    list_.push_back(head);
    Mark(head);
  }
  if (list_.empty()) return;
  for (size_t i = 0; i < list_.size(); ++i) {
    for (const EdgeRef r : out_[list_[i]]) {
      const TimepointId q = edges_[r].to;
      if (ub_parent_[q] == r && !Marked(q)) {
        Mark(q);
        list_.push_back(q);
      }
    }
  }
  for (const TimepointId t : list_) SetUb(t, kWideInf, kNoEdge);
  heap_.clear();
  for (const TimepointId t : list_) {
    Wide best = kWideInf;
    EdgeRef best_edge = kNoEdge;
    for (const EdgeRef r : in_[t]) {
      const TimepointId p = edges_[r].from;
      if (Marked(p) || ub_[p] >= kWideInf) continue;
      const Wide candidate = ub_[p] + edges_[r].weight;
      if (candidate < best) {
        best = candidate;
        best_edge = r;
      }
    }
    if (best_edge != kNoEdge) {
      SetUb(t, best, best_edge);
      HeapPush(best - pot_[t], t);
    }
  }
  RunUbDijkstra(true);
}

void Network::Impl::LoosenLb(const std::vector<EdgeRef>& removed) {
  NewEpoch();
  list_.clear();
  for (const EdgeRef e : removed) {
    const TimepointId tail = From(e);
    if (lb_parent_[tail] != e || Marked(tail)) continue;
    list_.push_back(tail);
    Mark(tail);
  }
  if (list_.empty()) return;
  for (size_t i = 0; i < list_.size(); ++i) {
    for (const EdgeRef r : in_[list_[i]]) {
      const TimepointId q = edges_[r].from;
      if (lb_parent_[q] == r && !Marked(q)) {
        Mark(q);
        list_.push_back(q);
      }
    }
  }
  for (const TimepointId t : list_) SetLb(t, -kWideInf, kNoEdge);
  heap_.clear();
  for (const TimepointId t : list_) {
    Wide best = -kWideInf;
    EdgeRef best_edge = kNoEdge;
    if (Constrained(t)) {
      best = now_;
      best_edge = NowRef(t);
    }
    for (const EdgeRef r : out_[t]) {
      const TimepointId q = edges_[r].to;
      if (Marked(q) || Lb(q) <= -kWideInf) continue;
      const Wide candidate = Lb(q) - edges_[r].weight;
      if (candidate > best) {
        best = candidate;
        best_edge = r;
      }
    }
    if (best_edge != kNoEdge) {
      SetLb(t, best, best_edge);
      HeapPush(pot_[t] - best, t);
    }
  }
  RunLbDijkstra(true);
}

}  // namespace sextant::stn
