#include "tests/stn/oracle.h"

// GCC 12 reports a false -Wmaybe-uninitialized inside Boost.Graph's edge iterators (an
// optional<> it inlines into this file); it is Boost's code, not ours.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/bellman_ford_shortest_paths.hpp>
#include <limits>
#include <vector>

namespace sextant::stn::testing {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS,
                                    boost::no_property,
                                    boost::property<boost::edge_weight_t, int64_t>>;

// Bellman-Ford from `source` over `edges` on `n` vertices; false on a negative cycle reachable
// from the source.
bool BellmanFord(int32_t n, const std::vector<OracleEdge>& edges, int32_t source,
                 std::vector<Time>* dist) {
  Graph g(n);
  for (const OracleEdge& e : edges) boost::add_edge(e.from, e.to, e.weight, g);
  std::vector<int64_t> d(n);
  std::vector<Graph::vertex_descriptor> pred(n);
  const bool ok = boost::bellman_ford_shortest_paths(
      g, boost::root_vertex(static_cast<Graph::vertex_descriptor>(source))
             .weight_map(boost::get(boost::edge_weight, g))
             .distance_map(d.data())
             .predecessor_map(pred.data()));
  dist->resize(n);
  for (int32_t i = 0; i < n; ++i) {
    (*dist)[i] = d[i] == std::numeric_limits<int64_t>::max() ? kInfinity : d[i];
  }
  return ok;
}

}  // namespace

int32_t OracleModel::AddTimepoint() {
  executed.push_back(std::nullopt);
  exempt.push_back(false);
  return n++;
}

bool OracleModel::Constrained(int32_t t) const {
  return now.has_value() && t != 0 && !executed[t].has_value() && !exempt[t];
}

std::vector<OracleEdge> OracleModel::Edges() const {
  std::vector<OracleEdge> edges;
  for (const C& c : constraints) {
    if (!c.active) continue;
    if (c.max < kInfinity) edges.push_back({c.from, c.to, c.max});
    if (c.min > -kInfinity) edges.push_back({c.to, c.from, -c.min});
  }
  for (int32_t t = 1; t < n; ++t) {
    if (executed[t].has_value()) {
      edges.push_back({0, t, *executed[t]});
      edges.push_back({t, 0, -*executed[t]});
    }
    if (Constrained(t)) edges.push_back({t, 0, -*now});
  }
  return edges;
}

bool OracleModel::Consistent() const {
  // A virtual source with 0-edges to every timepoint reaches every cycle.
  std::vector<OracleEdge> edges = Edges();
  for (int32_t t = 0; t < n; ++t) edges.push_back({n, t, 0});
  std::vector<Time> dist;
  return BellmanFord(n + 1, edges, n, &dist);
}

std::vector<Time> OracleModel::DistancesFrom(int32_t source) const {
  std::vector<Time> dist;
  BellmanFord(n, Edges(), source, &dist);
  return dist;
}

std::vector<Time> OracleModel::DistancesTo(int32_t target) const {
  std::vector<OracleEdge> reversed = Edges();
  for (OracleEdge& e : reversed) std::swap(e.from, e.to);
  std::vector<Time> dist;
  BellmanFord(n, reversed, target, &dist);
  return dist;
}

std::vector<Time> OracleModel::Lb() const {
  std::vector<Time> lb = DistancesTo(0);
  for (Time& x : lb) x = x >= kInfinity ? -kInfinity : -x;
  return lb;
}

std::vector<Time> OracleModel::LbWithoutNow() const {
  OracleModel without = *this;
  without.now.reset();
  return without.Lb();
}

std::vector<Time> OracleModel::LbThroughNow() const {
  std::vector<Time> lb(n, -kInfinity);
  if (!now.has_value()) return lb;
  // Reversed edges from a virtual node N that each constrained timepoint reaches by weight 0.
  OracleModel without = *this;
  without.now.reset();
  std::vector<OracleEdge> reversed = without.Edges();
  for (OracleEdge& e : reversed) std::swap(e.from, e.to);
  for (int32_t t = 1; t < n; ++t) {
    if (Constrained(t)) reversed.push_back({n, t, 0});
  }
  std::vector<Time> dist;
  BellmanFord(n + 1, reversed, n, &dist);
  for (int32_t t = 0; t < n; ++t) {
    if (dist[t] < kInfinity) lb[t] = *now - dist[t];
  }
  return lb;
}

}  // namespace sextant::stn::testing
