// Dynamic controllability of STNUs: Morris 2014's O(n^3) back-propagation over the labelled
// distance graph, made iterative (an explicit stack of frames) so that the recursion along a
// 10000-timepoint plan cannot overflow the call stack.

#include "stn/stnu.h"

#include <algorithm>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "stn/stnu_common.h"

namespace sextant::stn {
namespace {

using dc_internal::Edge;
using dc_internal::Labelled;
using Kind = dc_internal::EdgeKind;

// One step of a back-propagation path, kept for explanations: the edge taken from a node, then
// the path of that edge's head in the same back-propagation (-1 when the head is the source).
// Records are never overwritten, so a derived edge can be explained after its frame is gone.
struct Record {
  int32_t edge;
  int32_t next;
};

// A node's state in the back-propagation that owns it (`call`). Nested back-propagations save
// an ancestor's entry before reusing the slot and restore it when they end, so the arrays are
// shared by all frames and never reset wholesale.
struct Entry {
  int64_t call = -1;
  int32_t depth = -1;
  int32_t pred = -1;      // edge from this node towards the source
  int32_t rec = -1;       // record, once popped
  Time dist = kInfinity;  // shortest distance to the source found so far
  Time existing = kInfinity;  // best ordinary edge node -> source already in the graph
};

struct Frame {
  int32_t source;
  int64_t call;
  int32_t upper_link;  // link k when the source is A_k (the clone of k's activation), else -1
  int32_t resume;      // popped negative node whose back-propagation runs first, else -1
  int32_t resume_rec;  // its record (the path from it to this frame's source)
  size_t log_start;
};

struct HeapItem {
  Time dist;
  int32_t node;
  bool operator>(const HeapItem& o) const { return dist > o.dist; }
};

struct Csr {  // a node's edges: list[start[v]] .. list[start[v + 1] - 1]
  std::vector<int32_t> start, list;
};

class Checker {
 public:
  Checker(const Network& net, const std::vector<ContingentLink>& links, const DcOptions& options,
          DcMemo* memo = nullptr)
      : net_(net), links_(links), options_(options), n_(net.num_timepoints()), memo_(memo) {}

  absl::StatusOr<DcResult> Run();
  bool folded_any() const { return folded_any_; }

 private:
  // Builds the LO-graph; false (and result_ filled) when a link is already overdue.
  bool Build();
  void AddEdge(int32_t from, int32_t to, Time weight, Kind kind, Side side, int32_t ref) {
    if (from == to) return;
    edges_.push_back({from, to, weight, kind, side, ref});
  }
  void Fold();
  void Index();
  template <typename F>
  void ForEachIn(int32_t v, F&& f) const {
    for (int32_t i = in_start_[v]; i < in_start_[v + 1]; ++i) f(in_list_[i]);
    for (int32_t e = in_head_[v]; e != -1; e = next_in_[e]) f(e);
  }

  bool Backprop(int32_t start);
  Entry& Touch(int32_t v, int32_t depth, int64_t call);
  void PushFrame(int32_t source);
  void FinishFrame();
  void Relax(int32_t depth, int32_t u);
  void AddDerived(int32_t from, int32_t to, Time weight, int32_t rec);
  void RecordNegative(const Frame& f, int32_t u, Time dist, int32_t rec);
  void Fail(int32_t depth, int32_t u, int32_t rec);
  void ExpandRecord(int32_t rec, std::vector<int32_t>* out, int64_t* budget) const;

  bool ComputeBounds();

  // Incremental checks (DcMemo). A node's stable id: 2t for timepoint t, 2c + 1 for the clone
  // of the link whose contingent is c (link indices shift as links end, and timepoints may be
  // added: a new plan version); Current is the inverse (-1: no such node now).
  int32_t Stable(int32_t v) const { return v < n_ ? 2 * v : 2 * links_[v - n_].contingent + 1; }
  int32_t Current(int32_t s) const;
  void BuildKeys(std::vector<int32_t>* start, std::vector<DcMemo::Key>* keys) const;
  bool Reuse();
  bool TryTake(int32_t v);
  void Remember(const std::vector<Wait>& raw_waits);
  // Whether the back-propagation from v, just run at `depth`, derived what the memo has for it.
  bool SameAsMemo(int32_t v, size_t depth) const;

  const Network& net_;
  const std::vector<ContingentLink>& links_;
  const DcOptions options_;
  const int32_t n_;
  DcMemo* const memo_;
  int32_t num_nodes_ = 0;  // timepoints, then one clone A_k per link

  dc_internal::Base base_;
  // Views into base_.
  const std::vector<Time>& eff_lower_ = base_.lower;
  const std::vector<Time>& eff_upper_ = base_.upper;
  const std::vector<int32_t>& contingent_of_ = base_.contingent_of;
  const std::vector<bool>& executed_ = base_.executed;

  std::vector<Edge> edges_;
  // Per timepoint: executed and folded into the origin (DcOptions::fold_executed).
  std::vector<bool> folded_;
  bool folded_any_ = false;
  bool fold_conflict_ = false;  // two folded timepoints' times break a constraint between them
  int32_t static_edges_ = 0;
  std::vector<int32_t> in_start_, in_list_;
  std::vector<int32_t> in_head_, next_in_;  // derived non-negative edges, linked
  std::vector<bool> negative_, terminated_, on_stack_;

  std::vector<Entry> entries_;
  std::vector<std::pair<int32_t, Entry>> log_;
  std::vector<Frame> stack_;
  std::vector<std::vector<HeapItem>> heaps_;  // one per depth, capacity kept
  std::vector<Record> records_;
  int64_t next_call_ = 0;

  // With a memo: the new in-edge keys; by stable id, the sources taken from the memo; the
  // (source, node) pairs of the back-propagations run now, and the order they ended in.
  std::vector<int32_t> new_key_start_;
  std::vector<DcMemo::Key> new_keys_;
  std::vector<bool> reused_;
  // By stable id: taken, or run again with the same derived edges and waits as in the memo (a
  // back-propagation that went through it may then still be taken: early cutoff).
  std::vector<bool> same_;
  std::vector<bool> tried_, changed_;  // by stable id: TryTake looked at it; its in-edges differ
  bool taking_ = false;  // in Reuse: a negative node met before its turn may be taken
  std::vector<int32_t> kept_order_;  // sources taken and run, in the order they were decided
  // Per frame depth: the derived edges (indices) and waits (waiter, delay) it added.
  std::vector<std::vector<int32_t>> frame_edges_;
  std::vector<std::vector<std::pair<TimepointId, Time>>> frame_waits_;
  std::vector<std::pair<int32_t, int32_t>> reads_;
  std::vector<int32_t> fresh_order_;

  DcResult result_;
};

bool Checker::Build() {
  const int32_t num_links = static_cast<int32_t>(links_.size());
  num_nodes_ = n_ + num_links;
  // Requirements (two sides), executions or now, links, and about as many derived edges again.
  edges_.reserve(2 * static_cast<size_t>(net_.num_constraint_ids()) + 4 * static_cast<size_t>(n_) +
                 6 * static_cast<size_t>(num_links));
  if (!dc_internal::BuildBase(net_, links_, options_, &base_, &edges_, &result_)) return false;
  for (int32_t k = 0; k < num_links; ++k) {
    const ContingentLink& l = links_[k];
    AddEdge(l.activation, l.contingent, eff_upper_[k], Kind::kLinkMax, Side::kMax, k);
    AddEdge(l.contingent, l.activation, -eff_lower_[k], Kind::kLinkMin, Side::kMin, k);
    if (base_.uncertain[k]) {
      const int32_t clone = n_ + k;
      AddEdge(l.activation, clone, 0, Kind::kClone, Side::kMax, k);
      AddEdge(clone, l.activation, 0, Kind::kClone, Side::kMin, k);
      AddEdge(clone, l.contingent, eff_lower_[k], Kind::kLowerCase, Side::kMax, k);
      AddEdge(l.contingent, clone, -eff_upper_[k], Kind::kUpperCase, Side::kMin, k);
    }
  }
  if (options_.fold_executed) Fold();
  return true;
}

// An executed timepoint t (at x) is a copy of the origin shifted by x: u -> t of weight w is
// u -> origin of weight w - x, t -> v is origin -> v of weight w + x, and a path through t has
// the same weight through the origin. The activation of a link still running folds too: its
// labelled edges hang on its clone, which the clone's edges now pin at x from the origin.
// Folded timepoints are left without edges (the arrays keep their ids); ComputeBounds pins
// them to their times.
void Checker::Fold() {
  folded_.assign(n_, false);
  for (TimepointId t = 1; t < n_; ++t) {
    if (executed_[t]) folded_[t] = folded_any_ = true;
  }
  if (!folded_any_) return;
  const auto folded = [this](int32_t v) { return v < n_ && folded_[v]; };
  // Whether v has an edge v -> origin of weight -now (BuildBase: unexecuted, not contingent).
  const Time now = net_.now();
  const auto now_edge = [this, now](int32_t v) {
    return IsFinite(now) && v > 0 && v < n_ && !executed_[v] && contingent_of_[v] < 0;
  };
  size_t kept = 0;
  for (Edge e : edges_) {
    if (e.kind == Kind::kExecution && folded(e.ref)) continue;
    Time w = e.weight;
    if (folded(e.from)) {
      w = AddTime(w, net_.lb(e.from));
      e.from = kOrigin;
    }
    if (folded(e.to)) {
      w = AddTime(w, NegateTime(net_.lb(e.to)));
      e.to = kOrigin;
    }
    if (e.from == e.to) {
      if (w < 0) fold_conflict_ = true;
      continue;
    }
    // u -> origin no tighter than u's own `now` edge: redundant, and left out so that the
    // origin does not collect the in-edges of everything folded (every back-propagation that
    // reaches the origin scans them).
    if (e.to == kOrigin && e.kind != Kind::kNow && now_edge(e.from) && w >= NegateTime(now)) {
      continue;
    }
    e.weight = w;
    edges_[kept++] = e;
  }
  edges_.resize(kept);
}

// The static edges' in-lists in CSR form; derived edges are appended later as linked lists so
// that adding one never moves the others.
void Checker::Index() {
  static_edges_ = static_cast<int32_t>(edges_.size());
  in_start_.assign(num_nodes_ + 1, 0);
  negative_.assign(num_nodes_, false);
  for (const Edge& e : edges_) {
    ++in_start_[e.to + 1];
    if (e.weight < 0) negative_[e.to] = true;
  }
  for (int32_t v = 0; v < num_nodes_; ++v) in_start_[v + 1] += in_start_[v];
  in_list_.resize(edges_.size());
  std::vector<int32_t> in_pos(in_start_.begin(), in_start_.end() - 1);
  for (int32_t i = 0; i < static_edges_; ++i) in_list_[in_pos[edges_[i].to]++] = i;
  in_head_.assign(num_nodes_, -1);
  next_in_.assign(edges_.size(), -1);
  terminated_.assign(num_nodes_, false);
  on_stack_.assign(num_nodes_, false);
  entries_.assign(num_nodes_, Entry{});
}

Entry& Checker::Touch(int32_t v, int32_t depth, int64_t call) {
  Entry& e = entries_[v];
  if (e.call == call) return e;
  if (e.depth >= 0 && e.depth < depth && stack_[e.depth].call == e.call) log_.push_back({v, e});
  e = Entry{};
  e.call = call;
  e.depth = depth;
  return e;
}

void Checker::PushFrame(int32_t source) {
  const int32_t depth = static_cast<int32_t>(stack_.size());
  const int64_t call = next_call_++;
  stack_.push_back({source, call, source >= n_ ? source - n_ : -1, -1, -1, log_.size()});
  if (static_cast<int32_t>(heaps_.size()) <= depth) heaps_.emplace_back();
  std::vector<HeapItem>& heap = heaps_[depth];
  heap.clear();
  on_stack_[source] = true;
  if (memo_ != nullptr) {
    reads_.push_back({source, source});
    if (static_cast<int32_t>(frame_edges_.size()) <= depth) {
      frame_edges_.emplace_back();
      frame_waits_.emplace_back();
    }
    frame_edges_[depth].clear();
    frame_waits_[depth].clear();
  }
  // Morris: the queue starts with the tails of the source's incoming edges. Non-negative ones
  // would stop at once and only re-derive themselves; they are kept as `existing`, so that no
  // derived edge duplicates an edge that is at least as tight.
  ForEachIn(source, [&](int32_t ei) {
    const Edge& ed = edges_[ei];
    Entry& ev = Touch(ed.from, depth, call);
    if (!Labelled(ed.kind)) ev.existing = std::min(ev.existing, ed.weight);
    if (ed.weight >= 0 || ed.weight >= ev.dist) return;
    ev.dist = ed.weight;
    ev.pred = ei;
    heap.push_back({ed.weight, ed.from});
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  });
}

void Checker::FinishFrame() {
  const Frame& f = stack_.back();
  terminated_[f.source] = true;
  on_stack_[f.source] = false;
  if (memo_ != nullptr) {
    fresh_order_.push_back(f.source);
    kept_order_.push_back(Stable(f.source));
    same_[Stable(f.source)] = SameAsMemo(f.source, stack_.size() - 1);
  }
  for (size_t i = log_.size(); i > f.log_start; --i) entries_[log_[i - 1].first] = log_[i - 1].second;
  log_.resize(f.log_start);
  heaps_[stack_.size() - 1].clear();
  stack_.pop_back();
}

void Checker::Relax(int32_t depth, int32_t u) {
  const int64_t call = stack_[depth].call;
  const int32_t upper_link = stack_[depth].upper_link;
  const Time du = entries_[u].dist;
  std::vector<HeapItem>& heap = heaps_[depth];
  if (memo_ != nullptr) reads_.push_back({stack_[depth].source, u});
  ForEachIn(u, [&](int32_t ei) {
    const Edge& ed = edges_[ei];
    if (ed.weight < 0) return;
    // Unsuitable: the path began with link k's upper-case edge; its own lower-case edge cannot
    // follow (nature cannot make the same duration both short and long).
    if (ed.kind == Kind::kLowerCase && ed.ref == upper_link) return;
    Entry& ev = Touch(ed.from, depth, call);
    if (ev.rec >= 0) return;
    const Time nd = du + ed.weight;  // du < 0 and weight <= kMaxFinite: no overflow
    if (nd >= ev.dist) return;
    ev.dist = nd;
    ev.pred = ei;
    heap.push_back({nd, ed.from});
    std::push_heap(heap.begin(), heap.end(), std::greater<>());
  });
}

void Checker::AddDerived(int32_t from, int32_t to, Time weight, int32_t rec) {
  const int32_t id = static_cast<int32_t>(edges_.size());
  edges_.push_back({from, to, weight, Kind::kDerived, Side::kMax, rec});
  next_in_.push_back(in_head_[to]);
  in_head_[to] = id;
  ++result_.derived_edges;
  if (memo_ != nullptr && rec >= 0) frame_edges_[stack_.size() - 1].push_back(id);
}

// A popped node with a negative distance is the end of a negative reduced edge u -> source.
// Morris's check does not need it (it only adds the non-negative ones), but the bounds do: a
// timepoint that must precede an unseen contingent end by some margin (lower-case reduction)
// has a latest time only this edge gives. It is kept out of the graph the check walks (which
// skips negative edges anyway); upper-case ones are waits, ordinary once delay <= lower.
void Checker::RecordNegative(const Frame& f, int32_t u, Time dist, int32_t rec) {
  if (f.upper_link < 0 || -dist <= eff_lower_[f.upper_link]) {
    if (memo_ != nullptr) {
      frame_edges_[stack_.size() - 1].push_back(static_cast<int32_t>(edges_.size()));
    }
    edges_.push_back({u, f.source, dist, Kind::kDerived, Side::kMax, rec});
    next_in_.push_back(-1);  // not linked: the check never walks it
    return;
  }
  if (u < n_ && contingent_of_[u] < 0 && !executed_[u]) {
    // u >= A_k + (-dist) unless C_k has happened: a wait.
    result_.waits.push_back({u, f.upper_link, -dist});
    if (memo_ != nullptr) frame_waits_[stack_.size() - 1].push_back({u, -dist});
  }
}

// Morris 2014's DCbackprop, from `start` and every back-propagation it needs first. Returns
// false when a back-propagation reaches a node whose own back-propagation is in progress: the
// frames in between close a semi-reducible negative cycle.
bool Checker::Backprop(int32_t start) {
  PushFrame(start);
  while (!stack_.empty()) {
    const int32_t depth = static_cast<int32_t>(stack_.size()) - 1;
    if (stack_[depth].resume >= 0) {
      const int32_t u = stack_[depth].resume;
      stack_[depth].resume = -1;
      Relax(depth, u);
      continue;
    }
    std::vector<HeapItem>& heap = heaps_[depth];
    if (heap.empty()) {
      FinishFrame();
      continue;
    }
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const HeapItem item = heap.back();
    heap.pop_back();
    const Frame& f = stack_[depth];
    Entry& e = entries_[item.node];
    if (e.call != f.call || e.rec >= 0 || e.dist != item.dist) continue;  // stale
    const Edge& pe = edges_[e.pred];
    e.rec = static_cast<int32_t>(records_.size());
    records_.push_back({e.pred, pe.to == f.source ? -1 : entries_[pe.to].rec});
    const int32_t u = item.node;
    if (e.dist >= 0) {
      // The path is a moat from u: its reduction is the edge u -> source (an upper-case path
      // of non-negative weight loses its label: it is >= -lower).
      if (u != f.source && e.dist < e.existing) AddDerived(u, f.source, e.dist, e.rec);
      continue;
    }
    if (u != f.source) RecordNegative(f, u, e.dist, e.rec);
    if (negative_[u]) {
      if (on_stack_[u]) {
        Fail(depth, u, e.rec);
        return false;
      }
      if (!terminated_[u] && !(taking_ && TryTake(u))) {
        stack_[depth].resume = u;
        stack_[depth].resume_rec = e.rec;
        PushFrame(u);
        continue;
      }
    }
    Relax(depth, u);
  }
  return true;
}

void Checker::ExpandRecord(int32_t rec, std::vector<int32_t>* out, int64_t* budget) const {
  std::vector<int32_t> todo = {rec};
  while (!todo.empty() && *budget > 0) {
    const int32_t r = todo.back();
    todo.pop_back();
    if (r < 0) continue;
    todo.push_back(records_[r].next);
    const Edge& e = edges_[records_[r].edge];
    if (e.kind == Kind::kDerived) {
      todo.push_back(e.ref);  // explained first: it comes before the rest of the path
    } else {
      out->push_back(records_[r].edge);
      --*budget;
    }
  }
}

void Checker::Fail(int32_t depth, int32_t u, int32_t rec) {
  // The cycle: u ~> source(depth) ~> source(depth - 1) ~> ... ~> source(i) == u.
  std::vector<int32_t> cycle;
  int64_t budget = 100000;  // derived edges share sub-paths: a full expansion may be huge
  ExpandRecord(rec, &cycle, &budget);
  for (int32_t j = depth - 1; j >= 0 && stack_[j + 1].source != u; --j) {
    ExpandRecord(stack_[j].resume_rec, &cycle, &budget);
  }
  std::vector<const Edge*> edges;
  edges.reserve(cycle.size());
  for (const int32_t ei : cycle) edges.push_back(&edges_[ei]);
  dc_internal::ExplainCycle(net_, links_, base_, options_, edges, &result_);
}

// Shortest distances from the origin (kForward, along out-edges) or to it (along in-edges) over
// the graph `g`, by Dijkstra on the reduced weights w(u, v) + pot(u) - pot(v) (Johnson): the key
// of v is d(v) - pot(v) forward, d(v) + pot(v) backward. `pot` need not be feasible: a negative
// reduced weight only makes a node be popped again (label-correcting), the distances are exact
// whatever the potential; a feasible one pops each node once. 1: done; 0: a negative cycle;
// -1: more than `budget` pops (d is then unusable). `hops` and `heap` are scratch.
template <bool kForward>
int PotentialDijkstra(const std::vector<Edge>& edges, const Csr& g, const std::vector<Time>& pot,
                      int64_t budget, std::vector<Time>& d, std::vector<int32_t>& hops,
                      std::vector<HeapItem>& heap) {
  const int32_t num_nodes = static_cast<int32_t>(pot.size());
  d.assign(num_nodes, kInfinity);
  hops.assign(num_nodes, 0);
  heap.clear();
  // |d| <= kInfinity and |pot| <= kInfinity: no overflow.
  auto key = [&pot](int32_t v, Time dv) { return kForward ? dv - pot[v] : dv + pot[v]; };
  d[kOrigin] = 0;
  heap.push_back({key(kOrigin, 0), kOrigin});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const HeapItem item = heap.back();
    heap.pop_back();
    const int32_t v = item.node;
    const Time dv = d[v];
    if (item.dist != key(v, dv)) continue;  // stale
    if (--budget < 0) return -1;
    const int32_t hv = hops[v] + 1;
    for (int32_t i = g.start[v], end = g.start[v + 1]; i < end; ++i) {
      const Edge& e = edges[g.list[i]];
      const int32_t w = kForward ? e.to : e.from;
      const Time nd = AddTime(dv, e.weight);
      if (nd >= d[w]) continue;
      // The label's walk has hops[w] edges; one of num_nodes edges repeats a node, and as every
      // label along it was a strict improvement, the cycle there is negative.
      if (hv >= num_nodes) return 0;
      hops[w] = hv;
      d[w] = nd;
      heap.push_back({key(w, nd), w});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  }
  return 1;
}

// The same distances, updated from candidates `d` (in: any values, kInfinity for none; out: the
// distances) for the incremental checks (DcMemo): the last check's distances, or the
// network's own earliest times. A candidate is kept when a path of tight edges (d(w) = d(v) +
// w(v, w)) joins it to the origin: it is then the length of a real path. The others are
// dropped, and Dijkstra on the reduced weights runs from the nodes that some edge improves,
// so only the nodes whose distance changed (or lost the path that proved it) are ever pushed
// (a dynamic shortest-path update in the manner of Ramalingam & Reps, the affected nodes
// found by one scan of the edges). Exact: at the end no edge improves any node, so no
// distance is above the true one, and every one is a real path's length, so none is below
// (no negative cycle: the check's derived graph has none when the check succeeded). `kept`:
// the candidates proved, `pops`: the nodes settled after. 1: done; -1: more than `budget`
// pops (a potential far off; d is then unusable and the caller runs the full pass).
template <bool kForward>
int RepairDistances(const std::vector<Edge>& edges, const Csr& g, const std::vector<Time>& pot,
                    int64_t budget, std::vector<Time>& d, std::vector<int32_t>& queue,
                    std::vector<bool>& reached, std::vector<HeapItem>& heap, int64_t* kept,
                    int64_t* pops) {
  const int32_t num_nodes = static_cast<int32_t>(pot.size());
  d.resize(num_nodes, kInfinity);
  auto key = [&pot](int32_t v, Time dv) { return kForward ? dv - pot[v] : dv + pot[v]; };
  auto other = [](const Edge& e) { return kForward ? e.to : e.from; };
  d[kOrigin] = 0;
  reached.assign(num_nodes, false);
  reached[kOrigin] = true;
  queue.assign(1, kOrigin);
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    const int32_t v = queue[qi];
    for (int32_t i = g.start[v], end = g.start[v + 1]; i < end; ++i) {
      const Edge& e = edges[g.list[i]];
      const int32_t w = other(e);
      if (reached[w] || !IsFinite(d[w]) || d[w] != AddTime(d[v], e.weight)) continue;
      reached[w] = true;
      queue.push_back(w);
    }
  }
  *kept += static_cast<int64_t>(queue.size());
  for (int32_t v = 0; v < num_nodes; ++v) {
    if (!reached[v]) d[v] = kInfinity;
  }
  heap.clear();
  auto relax = [&](int32_t v) {
    for (int32_t i = g.start[v], end = g.start[v + 1]; i < end; ++i) {
      const Edge& e = edges[g.list[i]];
      const int32_t w = other(e);
      const Time nd = AddTime(d[v], e.weight);
      if (nd >= d[w]) continue;
      d[w] = nd;
      heap.push_back({key(w, nd), w});
      std::push_heap(heap.begin(), heap.end(), std::greater<>());
    }
  };
  for (const int32_t v : queue) relax(v);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const HeapItem item = heap.back();
    heap.pop_back();
    if (item.dist != key(item.node, d[item.node])) continue;  // stale
    if (--budget < 0) return -1;
    ++*pops;
    relax(item.node);
  }
  return 1;
}

// The same distances by queue-based Bellman-Ford: the fallback. False on a negative cycle.
bool BellmanFord(const std::vector<Edge>& edges, const Csr& g, bool forward,
                 std::vector<Time>& d) {
  const int32_t num_nodes = static_cast<int32_t>(g.start.size()) - 1;
  d.assign(num_nodes, kInfinity);
  std::vector<int32_t> relaxed(num_nodes, 0);
  std::vector<bool> queued(num_nodes, false);
  std::deque<int32_t> queue;
  d[kOrigin] = 0;
  queue.push_back(kOrigin);
  queued[kOrigin] = true;
  while (!queue.empty()) {
    const int32_t v = queue.front();
    queue.pop_front();
    queued[v] = false;
    if (++relaxed[v] > num_nodes + 1) return false;
    for (int32_t i = g.start[v]; i < g.start[v + 1]; ++i) {
      const Edge& e = edges[g.list[i]];
      const int32_t w = forward ? e.to : e.from;
      const Time nd = AddTime(d[v], e.weight);
      if (nd >= d[w]) continue;
      d[w] = nd;
      if (!queued[w]) {
        queued[w] = true;
        queue.push_back(w);
      }
    }
  }
  return true;
}

// Shortest paths from and to the origin over the ordinary edges (requirements, links' bounds,
// executions, now, clones, derived edges of both signs). Queue-based Bellman-Ford went
// quadratic on plan chains (every timepoint first reached in one hop, then corrected once per
// predecessor: ~800 pops per node on a 2050-step plan). Instead, Dijkstra with potentials. To
// the origin first, with the network's own earliest times as the potential: a schedule of the
// requirements, executions and now, and of the links' bounds (they only widen the network's
// constraint, or narrow to what now already implies); derived edges may violate it, which the
// label-correcting search absorbs (about one pop per node on planner plans). Its distances to
// the origin, when all finite, are an exact potential for the pass from the origin. A pass that
// exceeds its pop budget (a potential far off) is redone by Bellman-Ford: same distances.
bool Checker::ComputeBounds() {
  // start[v] counts up to the end of v's range, then back down to its beginning as the edges
  // are placed, last first.
  Csr out, in;
  out.start.assign(num_nodes_ + 1, 0);
  in.start.assign(num_nodes_ + 1, 0);
  for (const Edge& e : edges_) {
    if (Labelled(e.kind)) continue;
    ++out.start[e.from];
    ++in.start[e.to];
  }
  for (int32_t v = 0; v < num_nodes_; ++v) {
    out.start[v + 1] += out.start[v];
    in.start[v + 1] += in.start[v];
  }
  out.list.resize(out.start[num_nodes_]);
  in.list.resize(in.start[num_nodes_]);
  for (int32_t i = static_cast<int32_t>(edges_.size()) - 1; i >= 0; --i) {
    if (Labelled(edges_[i].kind)) continue;
    out.list[--out.start[edges_[i].from]] = i;
    in.list[--in.start[edges_[i].to]] = i;
  }
  // The network's earliest times (a timepoint without one: its latest, else 0); a clone at its
  // activation's.
  std::vector<Time> pot(num_nodes_, 0);
  for (TimepointId t = 1; t < n_; ++t) {
    const Bounds b = net_.bounds(t);
    pot[t] = IsFinite(b.lb) ? b.lb : IsFinite(b.ub) ? b.ub : 0;
  }
  for (int32_t k = 0; k < static_cast<int32_t>(links_.size()); ++k) {
    pot[n_ + k] = pot[links_[k].activation];
  }
  const int64_t budget =
      4 * static_cast<int64_t>(num_nodes_) + static_cast<int64_t>(out.list.size()) + 64;
  std::vector<Time> from, to;
  std::vector<int32_t> hops;
  std::vector<HeapItem> heap;
  heap.reserve(2 * num_nodes_);
  // Incremental (a memo): each pass starts from candidates and settles only what they get
  // wrong (RepairDistances); to the origin from the network's earliest times (the STN keeps
  // them up to date on every change, and they are the answer but where derived edges or a
  // link's delay make a difference), from the origin from the last check's distances (an
  // execution changes the latest times of few nodes). The full passes are the fallback.
  std::vector<bool> reached;
  int r = -1;
  if (memo_ != nullptr) {
    to.resize(num_nodes_);
    for (int32_t v = 0; v < num_nodes_; ++v) to[v] = NegateTime(pot[v]);
    r = RepairDistances</*kForward=*/false>(edges_, in, pot, budget, to, hops, reached, heap,
                                            &memo_->bounds_kept, &memo_->bounds_settled);
  }
  if (r < 0) r = PotentialDijkstra</*kForward=*/false>(edges_, in, pot, budget, to, hops, heap);
  if (r == 0) return false;  // a negative cycle: a bug upstream
  if (r < 0 && !BellmanFord(edges_, in, /*forward=*/false, to)) return false;
  for (TimepointId t = 1; folded_any_ && t < n_; ++t) {
    if (folded_[t]) to[t] = NegateTime(net_.lb(t));
  }
  if (std::all_of(to.begin(), to.end(), [](Time x) { return IsFinite(x); })) {
    // pot(v) - pot(u) = to(u) - to(v) <= w(u, v): feasible.
    for (int32_t v = 0; v < num_nodes_; ++v) pot[v] = NegateTime(to[v]);
  }
  r = -1;
  if (memo_ != nullptr) {
    from.assign(num_nodes_, kInfinity);
    for (int32_t v = 0; v < num_nodes_; ++v) {
      const size_t s = static_cast<size_t>(Stable(v));
      if (s < memo_->from.size()) from[v] = memo_->from[s];
    }
    r = RepairDistances</*kForward=*/true>(edges_, out, pot, budget, from, hops, reached, heap,
                                           &memo_->bounds_kept, &memo_->bounds_settled);
  }
  if (r < 0) r = PotentialDijkstra</*kForward=*/true>(edges_, out, pot, budget, from, hops, heap);
  if (r == 0) return false;
  if (r < 0 && !BellmanFord(edges_, out, /*forward=*/true, from)) return false;
  if (memo_ != nullptr) {  // the graph's own distances (before the pins below), by stable id
    memo_->from.assign(2 * static_cast<size_t>(n_), kInfinity);
    for (int32_t v = 0; v < num_nodes_; ++v) memo_->from[Stable(v)] = from[v];
  }
  for (TimepointId t = 1; folded_any_ && t < n_; ++t) {
    if (folded_[t]) from[t] = net_.lb(t);
  }
  from.resize(n_);  // the clones' are not reported
  to.resize(n_);
  for (Time& x : to) x = NegateTime(x);
  result_.latest = std::move(from);
  result_.earliest = std::move(to);
  return true;
}

absl::StatusOr<DcResult> Checker::Run() {
  if (absl::Status s = dc_internal::Validate(net_, links_, options_); !s.ok()) return s;
  if (!Build()) return result_;
  if (fold_conflict_) {
    result_.controllable = false;  // explained by the unfolded check
    return result_;
  }
  Index();
  records_.reserve(edges_.size());
  if (memo_ != nullptr && !Reuse()) {
    result_.waits.clear();
    return result_;
  }
  for (int32_t v = 0; v < num_nodes_; ++v) {
    if (negative_[v] && !terminated_[v] && !Backprop(v)) {
      result_.waits.clear();
      return result_;
    }
  }
  if (memo_ != nullptr) Remember(result_.waits);
  if (!ComputeBounds()) {
    return absl::InternalError("dynamic controllability check: derived edges are inconsistent");
  }
  // A wait is dropped where the ordinary bounds already imply it: the activation has executed
  // and the waiter cannot be earlier than activation + delay anyway.
  std::vector<Wait> waits;
  for (const Wait& w : result_.waits) {
    const TimepointId a = links_[w.link].activation;
    if (executed_[a] && result_.earliest[w.waiter] >= AddTime(net_.lb(a), w.delay)) continue;
    waits.push_back(w);
  }
  std::sort(waits.begin(), waits.end(), [](const Wait& x, const Wait& y) {
    return std::pair(x.waiter, x.link) < std::pair(y.waiter, y.link);
  });
  // One back-propagation per link: (waiter, link) pairs are unique, but keep the largest delay
  // should that ever change.
  std::vector<Wait> unique;
  for (const Wait& w : waits) {
    if (!unique.empty() && unique.back().waiter == w.waiter && unique.back().link == w.link) {
      unique.back().delay = std::max(unique.back().delay, w.delay);
    } else {
      unique.push_back(w);
    }
  }
  result_.waits = std::move(unique);
  return result_;
}

int32_t Checker::Current(int32_t s) const {
  const int32_t t = s / 2;
  if (s < 0 || t >= n_) return -1;
  if (s % 2 == 0) return t;
  return contingent_of_[t] >= 0 ? n_ + contingent_of_[t] : -1;
}

// Per stable node, what its back-propagation steps read of it: its flags (a header entry) and
// its static incoming edges (tail, weight, and for a labelled edge its kind and link), sorted.
void Checker::BuildKeys(std::vector<int32_t>* start, std::vector<DcMemo::Key>* keys) const {
  const int32_t num_stable = 2 * n_;
  start->assign(num_stable + 1, 0);
  for (int32_t v = 0; v < num_nodes_; ++v) ++(*start)[Stable(v) + 1];
  for (int32_t i = 0; i < static_edges_; ++i) ++(*start)[Stable(edges_[i].to) + 1];
  for (int32_t s = 0; s < num_stable; ++s) (*start)[s + 1] += (*start)[s];
  keys->resize((*start)[num_stable]);
  std::vector<int32_t> pos(start->begin(), start->end() - 1);
  for (int32_t v = 0; v < num_nodes_; ++v) {
    DcMemo::Key header{-1, 0, 0};
    if (v < n_) {
      header.code = (executed_[v] ? 1 : 0) | (contingent_of_[v] >= 0 ? 2 : 0) |
                    (folded_.empty() || !folded_[v] ? 0 : 4);
    } else {
      const int32_t k = v - n_;
      header.code = 8 | (base_.uncertain[k] ? 16 : 0);
      header.weight = eff_lower_[k];  // what RecordNegative compares with
    }
    (*keys)[pos[Stable(v)]++] = header;
  }
  for (int32_t i = 0; i < static_edges_; ++i) {
    const Edge& e = edges_[i];
    int32_t code = 0;
    if (Labelled(e.kind)) {
      code = (e.kind == Kind::kLowerCase ? 1 : 2) + 4 * (links_[e.ref].contingent + 1);
    }
    (*keys)[pos[Stable(e.to)]++] = {Stable(e.from), code, e.weight};
  }
  for (int32_t s = 0; s < num_stable; ++s) {
    std::sort(keys->begin() + (*start)[s], keys->begin() + (*start)[s + 1]);
  }
}

// Takes from the memo every back-propagation whose inputs are as they were (DcMemo): its
// derived edges and waits go into the graph, and its source counts as done.
bool Checker::Reuse() {
  DcMemo& m = *memo_;
  BuildKeys(&new_key_start_, &new_keys_);
  const int32_t num_stable = 2 * n_;
  reused_.assign(num_stable, false);
  same_.assign(num_stable, false);
  tried_.assign(num_stable, false);
  if (m.num_timepoints < 0) return true;
  // A node that is new (timepoints added since) has changed.
  const int32_t old_stable = std::min(num_stable, 2 * m.num_timepoints);
  changed_.assign(num_stable, true);
  for (int32_t s = 0; s < old_stable; ++s) {
    changed_[s] = !std::equal(m.keys.begin() + m.key_start[s],
                              m.keys.begin() + m.key_start[s + 1],
                              new_keys_.begin() + new_key_start_[s],
                              new_keys_.begin() + new_key_start_[s + 1]);
  }
  // First what is as it was, each after those it went through (the memo's order).
  for (const int32_t s : m.order) {
    const int32_t v = Current(s);
    if (v >= 0 && negative_[v] && !terminated_[v]) TryTake(v);
  }
  // Then the rest in the same order, each run unless what made it wait was run again with the
  // same result (what went through it can then be decided); what a run needs first is taken
  // when it can be (Backprop), else run too.
  tried_.assign(num_stable, false);
  taking_ = true;
  for (const int32_t s : m.order) {
    const int32_t v = Current(s);
    if (v < 0 || !negative_[v] || terminated_[v] || TryTake(v)) continue;
    if (m.sources[s].valid && !Backprop(v)) return false;
  }
  taking_ = false;
  return true;
}

// Takes the memo's back-propagation from negative node v (not yet done) when its inputs are as
// they were: none of the nodes it read changed, and every negative node it went through was
// taken or derived the same again. Its derived edges and waits go into the graph.
bool Checker::TryTake(int32_t v) {
  const int32_t s = Stable(v);
  if (tried_[s]) return false;
  tried_[s] = true;
  const int32_t num_stable = 2 * n_;
  if (s >= static_cast<int32_t>(memo_->sources.size())) return false;
  const DcMemo::Source& src = memo_->sources[s];
  if (!src.valid) return false;
  for (const int32_t r : src.read) {
    const int32_t cr = Current(r);
    // A negative node it went through: its derived edges were read too (taken, or derived
    // again the same).
    if (cr < 0 || changed_[r] || (r != s && negative_[cr] && !(r < num_stable && same_[r]))) {
      return false;
    }
  }
  for (const auto& e : src.edges) {
    if (Current(e.first) < 0) return false;
  }
  reused_[s] = same_[s] = true;
  kept_order_.push_back(s);
  for (const auto& [u, w] : src.edges) {
    if (w >= 0) {
      AddDerived(Current(u), v, w, -1);
    } else {
      edges_.push_back({Current(u), v, w, Kind::kDerived, Side::kMax, -1});
      next_in_.push_back(-1);
    }
  }
  for (const auto& [waiter, delay] : src.waits) result_.waits.push_back({waiter, v - n_, delay});
  terminated_[v] = true;
  return true;
}

bool Checker::SameAsMemo(int32_t v, size_t depth) const {
  const int32_t s = Stable(v);
  if (memo_->num_timepoints < 0 || s >= static_cast<int32_t>(memo_->sources.size())) return false;
  const DcMemo::Source& old = memo_->sources[s];
  const std::vector<int32_t>& added = frame_edges_[depth];
  const std::vector<std::pair<TimepointId, Time>>& waits = frame_waits_[depth];
  if (!old.valid || old.edges.size() != added.size() || old.waits != waits) return false;
  for (size_t i = 0; i < added.size(); ++i) {
    const Edge& e = edges_[added[i]];
    if (old.edges[i] != std::pair<int32_t, Time>(Stable(e.from), e.weight)) return false;
  }
  return true;
}

// The memo for the next check: the new keys, the sources taken, and those run now.
void Checker::Remember(const std::vector<Wait>& raw_waits) {
  DcMemo& m = *memo_;
  const int32_t num_stable = 2 * n_;
  // Sources of nodes beyond the network (fewer timepoints than last time) are dropped.
  for (int32_t s = num_stable; s < static_cast<int32_t>(m.sources.size()); ++s) {
    m.sources[s] = DcMemo::Source{};
  }
  m.sources.resize(num_stable);
  for (int32_t s = 0; s < num_stable; ++s) {
    if (!reused_[s]) m.sources[s] = DcMemo::Source{};  // run again below, or gone
  }
  for (const int32_t v : fresh_order_) {
    m.sources[Stable(v)] = DcMemo::Source{};
    m.sources[Stable(v)].valid = true;
  }
  for (const auto& [v, u] : reads_) m.sources[Stable(v)].read.push_back(Stable(u));
  for (size_t i = static_edges_; i < edges_.size(); ++i) {
    const Edge& e = edges_[i];
    if (e.kind != Kind::kDerived || reused_[Stable(e.to)]) continue;
    m.sources[Stable(e.to)].edges.push_back({Stable(e.from), e.weight});
  }
  for (const Wait& w : raw_waits) {
    const int32_t s = Stable(n_ + w.link);
    if (!reused_[s]) m.sources[s].waits.push_back({w.waiter, w.delay});
  }
  m.order = std::move(kept_order_);
  m.rerun = static_cast<int64_t>(fresh_order_.size());
  m.reused = static_cast<int64_t>(m.order.size()) - m.rerun;
  m.bounds_kept = m.bounds_settled = 0;  // counted by ComputeBounds, next
  m.key_start = std::move(new_key_start_);
  m.keys = std::move(new_keys_);
  m.num_timepoints = n_;
}

}  // namespace

absl::StatusOr<DcResult> CheckDynamicControllability(const Network& net,
                                                     const std::vector<ContingentLink>& links,
                                                     const DcOptions& options, DcMemo* memo) {
  if (memo == nullptr) return CheckDynamicControllability(net, links, options);
  Checker checker(net, links, options, memo);
  absl::StatusOr<DcResult> r = checker.Run();
  if (r.ok() && r->controllable) return r;
  // Not controllable, or an error: the plain check's result, explanation included.
  *memo = DcMemo{};
  return CheckDynamicControllability(net, links, options);
}

absl::StatusOr<DcResult> CheckDynamicControllability(const Network& net,
                                                     const std::vector<ContingentLink>& links,
                                                     const DcOptions& options) {
  Checker checker(net, links, options);
  absl::StatusOr<DcResult> r = checker.Run();
  if (!checker.folded_any() || (r.ok() && r->controllable) ||
      (!r.ok() && r.status().code() != absl::StatusCode::kInternal)) {
    return r;
  }
  // Not controllable (or an internal inconsistency): the unfolded check says it in the
  // network's own terms.
  DcOptions unfolded = options;
  unfolded.fold_executed = false;
  Checker reference(net, links, unfolded);
  return reference.Run();
}

}  // namespace sextant::stn
