#include "planner/pop/token_groups.h"

#include <algorithm>
#include <functional>  // std::greater
#include <numeric>
#include <utility>

namespace sextant::planner::pop {
namespace {

int32_t TokenRoot(std::vector<int32_t>& parent, int32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

bool TokenLists(const std::vector<FactId>& v, FactId f) {
  return std::find(v.begin(), v.end(), f) != v.end();
}

}  // namespace

TokenGroups::TokenGroups(const CompiledTask* task, int64_t max_entries) {
  const Task& t = task->task();
  const int32_t nf = task->num_facts();
  const int32_t ntf = task->num_task_facts();
  group_.assign(nf, -1);
  value_.assign(nf, -1);
  // Join what a start takes away with what its action adds.
  std::vector<int32_t> parent(ntf);
  std::iota(parent.begin(), parent.end(), 0);
  auto consumed = [&](const GroundAction& a, FactId f) {
    return TokenLists(a.start_pos, f) && TokenLists(a.start_del, f);
  };
  for (const GroundAction& a : t.actions) {
    for (FactId u : a.start_del) {
      if (u >= ntf || !consumed(a, u)) continue;
      for (const std::vector<FactId>* adds : {&a.start_add, &a.end_add}) {
        for (FactId w : *adds) {
          if (w < ntf) parent[TokenRoot(parent, u)] = TokenRoot(parent, w);
        }
      }
    }
  }
  std::vector<std::vector<FactId>> members(ntf);
  for (FactId f = 0; f < ntf; ++f) members[TokenRoot(parent, f)].push_back(f);
  std::vector<int32_t> root_of(ntf, -1);  // fact -> its candidate's root
  std::vector<int32_t> candidates;
  for (FactId r = 0; r < ntf; ++r) {
    if (members[r].size() < 2) continue;
    candidates.push_back(r);
    for (FactId f : members[r]) root_of[f] = r;
  }
  // The token test (see the header), per candidate.
  std::vector<uint8_t> bad(ntf, 0);
  std::vector<int32_t> init_count(ntf, 0);
  for (FactId f : t.init) {
    if (f < ntf && root_of[f] >= 0 && ++init_count[root_of[f]] > 1) bad[root_of[f]] = 1;
  }
  for (const TimedLiteral& til : t.timed_literals) {
    if (til.positive && til.fact < ntf && root_of[til.fact] >= 0) bad[root_of[til.fact]] = 1;
  }
  // Per action and group it adds to: the transition (from, to, at end).
  struct Transition {
    int32_t root;
    FactId from, to;
    Time length;
  };
  std::vector<Transition> transitions;
  for (const GroundAction& a : t.actions) {
    std::vector<std::pair<int32_t, FactId>> added;  // (root, fact)
    std::vector<int32_t> added_at_end;
    for (int end = 0; end < 2; ++end) {
      for (FactId w : end ? a.end_add : a.start_add) {
        if (w >= ntf || root_of[w] < 0) continue;
        added.push_back({root_of[w], w});
        added_at_end.push_back(end);
      }
    }
    for (size_t i = 0; i < added.size(); ++i) {
      const int32_t r = added[i].first;
      int32_t adds = 0;
      for (const auto& [other, unused] : added) adds += other == r;
      FactId from = -1;
      int32_t takes = 0;
      for (FactId u : a.start_del) {
        if (u < ntf && root_of[u] == r && consumed(a, u)) {
          from = u;
          ++takes;
        }
      }
      if (adds != 1 || takes != 1) {
        bad[r] = 1;
        continue;
      }
      transitions.push_back({r, from, added[i].second, added_at_end[i] ? a.min_duration : 0});
    }
  }
  std::vector<int32_t> kept;
  for (int32_t r : candidates) {
    if (!bad[r]) kept.push_back(r);
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [&](int32_t x, int32_t y) { return members[x].size() < members[y].size(); });
  int64_t entries = 0;
  std::vector<int32_t> group_of_root(ntf, -1);
  for (int32_t r : kept) {
    const int64_t n = static_cast<int64_t>(members[r].size());
    if (entries + n * n > max_entries) break;
    entries += n * n;
    const int32_t g = static_cast<int32_t>(size_.size());
    group_of_root[r] = g;
    size_.push_back(static_cast<int32_t>(n));
    offset_.push_back(static_cast<int64_t>(dist_.size()));
    dist_.resize(dist_.size() + n * n, stn::kInfinity);
    for (int32_t i = 0; i < n; ++i) {
      group_[members[r][i]] = g;
      value_[members[r][i]] = i;
    }
  }
  // Least durations, from every fact of a group (Dijkstra on its transitions).
  std::vector<std::vector<std::pair<int32_t, Time>>> out(ntf);  // fact -> (fact, length)
  for (const Transition& tr : transitions) {
    if (group_of_root[tr.root] >= 0) out[tr.from].push_back({tr.to, tr.length});
  }
  std::vector<std::pair<Time, FactId>> heap;
  for (FactId source = 0; source < ntf; ++source) {
    const int32_t g = group_[source];
    if (g < 0) continue;
    Time* row = &dist_[offset_[g] + static_cast<int64_t>(value_[source]) * size_[g]];
    heap.assign(1, {0, source});
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<>());
      const auto [d, f] = heap.back();
      heap.pop_back();
      if (d >= row[value_[f]]) continue;
      row[value_[f]] = d;
      for (const auto& [to, length] : out[f]) {
        if (d + length < row[value_[to]]) {
          heap.push_back({d + length, to});
          std::push_heap(heap.begin(), heap.end(), std::greater<>());
        }
      }
    }
  }
}

}  // namespace sextant::planner::pop
