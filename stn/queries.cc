// Queries: distances on demand, lower-bound supports, memory.

#include <algorithm>
#include <functional>
#include <vector>

#include "stn/network_impl.h"

namespace sextant::stn {

using internal::HeapItem;
using internal::kWideInf;
using internal::Wide;

namespace {

// Per-thread scratch, so that const queries allocate nothing once warm and stay safe to run
// concurrently on different threads.
struct QueryScratch {
  std::vector<Wide> dist;
  std::vector<uint32_t> stamp;
  uint32_t epoch = 0;
  std::vector<HeapItem> heap;

  void Begin(size_t n) {
    if (stamp.size() < n) {
      stamp.resize(n, 0);
      dist.resize(n, 0);
    }
    if (++epoch == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      epoch = 1;
    }
    heap.clear();
  }
};

QueryScratch& Scratch() {
  thread_local QueryScratch scratch;
  return scratch;
}

}  // namespace

// Dijkstra from a over reduced costs w + pot(u) - pot(v) >= 0 (Johnson reweighting), stopping
// at b. Any path through the origin weighs at least d(a, origin) + d(origin, b) = ub(b) - lb(a),
// which is known: it starts as the best answer, the search never expands the origin (nor the
// implicit now edges, which lead there), and it stops as soon as nothing cheaper is left.
Time Network::Distance(TimepointId a, TimepointId b) const {
  return DistanceCapped(a, b, kInfinity);
}

// With a cap, the search also stops at the cap's reduced cost: a caller asking only whether
// the distance is below some bound (two happenings surely ordered, a separation possible)
// explores the few timepoints closer than it, not every timepoint closer than the answer.
Time Network::DistanceCapped(TimepointId a, TimepointId b, Time cap) const {
  const Impl& s = *impl_;
  if (!s.ValidTimepoint(a) || !s.ValidTimepoint(b)) return kInfinity;
  if (a == b) return std::min<Time>(0, cap);
  Wide best = kWideInf;  // reduced
  if (s.ub_[b] < kWideInf && s.Lb(a) > -kWideInf) {
    best = s.ub_[b] - s.Lb(a) + s.pot_[a] - s.pot_[b];
  }
  if (cap < kInfinity) best = std::min(best, internal::ToWide(cap) + s.pot_[a] - s.pot_[b]);
  QueryScratch& q = Scratch();
  q.Begin(s.names_.size());
  if (a != kOrigin) {
    q.dist[a] = 0;
    q.stamp[a] = q.epoch;
    q.heap.push_back({0, a});
  }
  while (!q.heap.empty()) {
    std::pop_heap(q.heap.begin(), q.heap.end(), std::greater<>());
    const HeapItem item = q.heap.back();
    q.heap.pop_back();
    if (item.key >= best) break;
    const TimepointId x = item.node;
    if (item.key > q.dist[x]) continue;  // stale entry
    if (x == b) {
      best = item.key;
      break;
    }
    for (const internal::EdgeRef r : s.out_[x]) {
      const internal::Edge& edge = s.edges_[r];
      const TimepointId y = edge.to;
      if (y == kOrigin) continue;
      const Wide d = item.key + edge.weight + s.pot_[x] - s.pot_[y];
      if (d < best && (q.stamp[y] != q.epoch || d < q.dist[y])) {
        q.stamp[y] = q.epoch;
        q.dist[y] = d;
        q.heap.push_back({d, y});
        std::push_heap(q.heap.begin(), q.heap.end(), std::greater<>());
      }
    }
  }
  if (best >= kWideInf) return kInfinity;
  return internal::ToTime(best - s.pot_[a] + s.pot_[b]);
}

bool Network::MayPrecede(TimepointId a, TimepointId b, Time separation) const {
  if (separation <= -kInfinity) return true;
  if (separation >= kInfinity) return Distance(a, b) >= separation;
  return DistanceCapped(a, b, separation) >= separation;
}

std::vector<Support> Network::LowerBoundSupport(TimepointId t) const {
  std::vector<Support> supports;
  LowerBoundSupport(t, &supports);
  return supports;
}

void Network::LowerBoundSupport(TimepointId t, std::vector<Support>* supports) const {
  const Impl& s = *impl_;
  supports->clear();
  if (!s.ValidTimepoint(t) || t == kOrigin || s.Lb(t) <= -kWideInf) return;
  const Wide lb_t = s.Lb(t);
  for (const internal::EdgeRef r : s.out_[t]) {
    const internal::Edge& edge = s.edges_[r];
    if (edge.cid < 0) continue;  // executions are not constraints
    const Wide lb_to = s.Lb(edge.to);
    if (lb_to <= -kWideInf) continue;
    if (lb_t == lb_to - edge.weight) {
      supports->push_back({{edge.cid, edge.side}, edge.to});
    }
  }
  // Adjacency order changes with removals; callers get a stable order.
  std::sort(supports->begin(), supports->end(), [](const Support& x, const Support& y) {
    return x.via.id != y.via.id ? x.via.id < y.via.id : x.via.side < y.via.side;
  });
}

uint64_t Network::LowerBoundEpoch() const { return impl_->lb_epoch_; }

const std::vector<TimepointId>& Network::ExecutionLog() const { return impl_->execution_log_; }

bool Network::LowerBoundFromNow(TimepointId t) const {
  const Impl& s = *impl_;
  return s.ValidTimepoint(t) && s.Constrained(t) && s.Lb(t) == s.now_;
}

bool Network::LowerBoundFollowsNow(TimepointId t) const {
  return impl_->ValidTimepoint(t) && impl_->lb_rel_[t] != 0;
}

size_t Network::MemoryBytes() const { return impl_->MemoryBytes(); }

size_t Network::Impl::MemoryBytes() const {
  size_t bytes = sizeof(Network) + sizeof(Impl);
  auto vec = [&](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
  vec(names_);
  for (const std::string& name : names_) {
    if (name.capacity() > 15) bytes += name.capacity() + 1;  // beyond the small-string buffer
  }
  vec(lb_);
  vec(lb_rel_);
  vec(ub_);
  vec(pot_);
  vec(lb_parent_);
  vec(ub_parent_);
  vec(executed_);
  vec(execution_log_);
  vec(exempt_);
  vec(out_);
  vec(in_);
  for (const auto& list : out_) vec(list);
  for (const auto& list : in_) vec(list);
  vec(edges_);
  vec(constraints_);
  for (const ConstraintRecord& c : constraints_) {
    if (c.c.label.capacity() > 15) bytes += c.c.label.capacity() + 1;
  }
  vec(trail_);
  vec(checkpoints_);
  vec(tmp_);
  vec(pred_);
  vec(stamp_);
  vec(heap_);
  vec(list_);
  vec(one_edge_);
  vec(due_);
  vec(open_);
  vec(open_key_);
  vec(cross_);
  vec(cross_key_);
  vec(crossing_);
  vec(sources_);
  vec(exempt_list_);
  return bytes;
}

}  // namespace sextant::stn
