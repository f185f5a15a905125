// Adding edges: the consistency check (potential repair) and the bound propagation.
//
// Consistency: the incremental algorithm for difference constraints (Ramalingam et al. 1999,
// Cotton & Maler 2006). The potential pot is a solution of every edge. A new edge u -> v of
// weight w that pot violates (pot(v) > pot(u) + w) can only be fixed by lowering pot(v) and,
// transitively, the potentials of what v reaches. The amount each timepoint must drop is found
// by a Dijkstra from v over reduced costs (all >= 0 under the old pot). If that search reaches
// u still needing to drop, the path v ~> u plus the new edge is a negative cycle: the exact
// test, with no iteration limit, and it catches cycles among timepoints the origin does not
// reach. Cost: the timepoints whose potential changes (times log).
//
// Bounds: ub(t) = d(origin, t) and lb(t) = -d(t, origin). A new edge only shortens paths that
// use it, so only what it improves is visited: a Dijkstra from v (for ub) or backwards from u
// (for lb), keyed by reduced distances so that keys never decrease. Cost: the timepoints whose
// bound changes and their edges (times log).

#include <algorithm>

#include "absl/status/status.h"
#include "stn/network_impl.h"

namespace sextant::stn {

using internal::IsNowRef;
using internal::kNoEdge;
using internal::kWideInf;
using internal::NowRef;

bool Network::Impl::InsertEdge(EdgeRef e, std::vector<EdgeRef>* cycle) {
  Attach(e);
  if (!RepairPotential(e, cycle)) return false;
  const Edge& edge = edges_[e];
  const TimepointId u = edge.from;
  const TimepointId v = edge.to;
  const Wide w = edge.weight;
  if (ub_[u] < kWideInf && ub_[u] + w < ub_[v]) {
    SetUb(v, ub_[u] + w, e);
    heap_.clear();
    HeapPush(ub_[v] - pot_[v], v);
    RunUbDijkstra(false);
  }
  if (Lb(v) > -kWideInf && Lb(v) - w > Lb(u)) {
    SetLb(u, Lb(v) - w, e);
    heap_.clear();
    HeapPush(pot_[u] - Lb(u), u);
    RunLbDijkstra(false);
  }
  return true;
}

bool Network::Impl::RepairPotential(EdgeRef e, std::vector<EdgeRef>* cycle) {
  const TimepointId u = From(e);
  const TimepointId v = To(e);
  const Wide start = pot_[u] + Weight(e) - pot_[v];
  if (start >= 0) return true;
  if (u == v) {  // a negative self-loop
    cycle->assign(1, e);
    return false;
  }
  NewEpoch();
  heap_.clear();
  tmp_[v] = start;  // tmp_: how much the potential must drop (< 0)
  pred_[v] = e;
  Mark(v);
  HeapPush(start, v);
  while (!heap_.empty()) {
    const HeapItem item = HeapPop();
    const TimepointId s = item.node;
    if (item.key > tmp_[s]) continue;  // stale entry
    SetPot(s, pot_[s] + item.key);
    auto relax = [&](EdgeRef r) -> bool {
      const TimepointId q = To(r);
      const Wide drop = pot_[s] + Weight(r) - pot_[q];
      if (drop >= 0) return true;
      if (q == u) {
        // Negative cycle: e, then v ~> s along pred_, then r.
        cycle->clear();
        for (TimepointId x = s; x != v; x = From(pred_[x])) cycle->push_back(pred_[x]);
        cycle->push_back(e);
        std::reverse(cycle->begin(), cycle->end());
        cycle->push_back(r);
        return false;
      }
      if (!Marked(q) || drop < tmp_[q]) {
        Mark(q);
        tmp_[q] = drop;
        pred_[q] = r;
        HeapPush(drop, q);
      }
      return true;
    };
    for (const EdgeRef r : out_[s]) {
      if (!relax(r)) return false;
    }
    if (Constrained(s) && !relax(NowRef(s))) return false;
  }
  return true;
}

void Network::Impl::RunUbDijkstra(bool restrict_to_marked) {
  while (!heap_.empty()) {
    const HeapItem item = HeapPop();
    const TimepointId s = item.node;
    if (item.key > ub_[s] - pot_[s]) continue;  // stale entry
    // Implicit now edges lead to the origin, whose ub (0) no consistent network improves: they
    // are skipped.
    for (const EdgeRef r : out_[s]) {
      const Edge& edge = edges_[r];
      const TimepointId q = edge.to;
      if (restrict_to_marked && !Marked(q)) continue;
      const Wide candidate = ub_[s] + edge.weight;
      if (candidate < ub_[q]) {
        SetUb(q, candidate, r);
        HeapPush(candidate - pot_[q], q);
      }
    }
  }
}

void Network::Impl::RunLbDijkstra(bool restrict_to_marked) {
  while (!heap_.empty()) {
    const HeapItem item = HeapPop();
    const TimepointId s = item.node;
    const Wide lb_s = Lb(s);
    if (item.key > pot_[s] - lb_s) continue;  // stale entry
    // The origin (lb 0) is never raised, so its implicit in-edges (now) never need scanning.
    // A relative s files its pairs with the tails it does not raise here, once settled: filed
    // when set, a pair would often be of a tail raised a moment later (a leftover to pop).
    for (const EdgeRef r : in_[s]) {
      const Edge& edge = edges_[r];
      const TimepointId q = edge.from;
      const Wide candidate = lb_s - edge.weight;
      if ((!restrict_to_marked || Marked(q)) && candidate > Lb(q)) {
        SetLb(q, candidate, r);
        HeapPush(pot_[q] - candidate, q);
      } else if (lb_rel_[s]) {
        FileCrossingEdge(r);
      }
    }
  }
}

// Every constrained t needs pot(t) >= pot(origin) + now. The potentials that fall short are
// raised, and so, transitively, are those of their predecessors: the mirror image of the repair
// above, a Dijkstra over reverse edges ordered by the amount to raise (largest first, stored
// negated in the min-heap). AdvanceNow only applies now to timepoints with ub >= now, which is
// exactly the condition for the implicit edges to close no negative cycle, so the origin is
// never reached; reaching it would be a bug, reported as INTERNAL.
absl::Status Network::Impl::RaisePotentialsForNow(const std::vector<TimepointId>* candidates) {
  NewEpoch();
  heap_.clear();
  list_.clear();
  const Wide floor = pot_[kOrigin] + now_;
  // One pass finds both the potentials and the lower bounds below now (the latter are kept in
  // list_ for RaiseLowerBoundsToNow: raising potentials changes no bound).
  auto look_at = [&](TimepointId t) {
    if (!Constrained(t)) return;
    if (pot_[t] < floor) {
      Mark(t);
      tmp_[t] = floor - pot_[t];
      HeapPush(-tmp_[t], t);
    }
    if (Lb(t) < now_) list_.push_back(t);  // absolute: a relative one is >= now
  };
  if (candidates == nullptr) {
    for (TimepointId t = 1; t < n(); ++t) look_at(t);
  } else {
    for (const TimepointId t : *candidates) look_at(t);
  }
  while (!heap_.empty()) {
    const HeapItem item = HeapPop();
    const TimepointId s = item.node;
    const Wide raise = -item.key;
    if (raise < tmp_[s]) continue;  // stale entry
    SetPot(s, pot_[s] + raise);
    for (const EdgeRef r : in_[s]) {
      const TimepointId q = edges_[r].from;
      const Wide need = pot_[s] - edges_[r].weight - pot_[q];
      if (need <= 0) continue;
      if (q == kOrigin) {
        return absl::InternalError("AdvanceNow: now closes a negative cycle (a bug)");
      }
      if (!Marked(q) || need > tmp_[q]) {
        Mark(q);
        tmp_[q] = need;
        HeapPush(-need, q);
      }
    }
  }
  return absl::OkStatus();
}

void Network::Impl::RaiseLowerBoundsToNow(const std::vector<TimepointId>& crossing) {
  // The sources, in ascending ids (both lists are), each with the larger of now (list_) and
  // its best relative edge (crossing), now first on a tie; values taken before any is set.
  using Source = internal::LbSource;
  std::vector<Source>& sources = sources_;
  sources.clear();
  size_t i = 0, j = 0;
  while (i < list_.size() || j < crossing.size()) {
    const TimepointId t = j == crossing.size() || (i < list_.size() && list_[i] <= crossing[j])
                              ? list_[i]
                              : crossing[j];
    Source src{t, -kWideInf, kNoEdge};
    if (i < list_.size() && list_[i] == t) {
      src = {t, now_, NowRef(t)};
      ++i;
    }
    if (j < crossing.size() && crossing[j] == t) {
      Wide relative = 0;
      const EdgeRef r = BestRelativeEdge(t, &relative);
      if (r != kNoEdge && now_ + relative > src.value) src = {t, now_ + relative, r};
      ++j;
    }
    sources.push_back(src);
  }
  heap_.clear();
  for (const Source& src : sources) {
    if (src.parent == kNoEdge || src.value <= Lb(src.t)) continue;
    SetLb(src.t, src.value, src.parent);
    HeapPush(pot_[src.t] - src.value, src.t);
  }
  RunLbDijkstra(false);
}

}  // namespace sextant::stn
