#ifndef SEXTANT_TESTS_STN_ORACLE_H_
#define SEXTANT_TESTS_STN_ORACLE_H_

// An independent model of an STN for property tests: it keeps the raw constraints, executions
// and now, and answers every question by running Boost.Graph's Bellman-Ford from scratch. It
// shares no code with stn/ except the Time constants.

#include <cstdint>
#include <optional>
#include <vector>

#include "stn/time.h"

namespace sextant::stn::testing {

struct OracleEdge {
  int32_t from;
  int32_t to;
  Time weight;
};

struct OracleModel {
  struct C {
    int32_t from, to;
    Time min, max;
    bool active;
  };
  int32_t n = 1;  // the origin
  std::vector<C> constraints;
  std::vector<std::optional<Time>> executed = {std::nullopt};
  std::vector<bool> exempt = {false};
  std::optional<Time> now;

  int32_t AddTimepoint();
  bool Constrained(int32_t t) const;  // subject to now
  std::vector<OracleEdge> Edges() const;
  bool Consistent() const;
  // Shortest distances from `source` (kInfinity when unreachable). Needs a consistent model.
  std::vector<Time> DistancesFrom(int32_t source) const;
  // Shortest distances to `target` (kInfinity when it cannot be reached).
  std::vector<Time> DistancesTo(int32_t target) const;
  std::vector<Time> Ub() const { return DistancesFrom(0); }
  std::vector<Time> Lb() const;
  // The largest lower bound along paths that end at the origin by a constraint or an execution
  // (never by a now edge), and along those that end by a now edge: Lb() is the larger of the two.
  std::vector<Time> LbWithoutNow() const;
  std::vector<Time> LbThroughNow() const;
};

}  // namespace sextant::stn::testing

#endif  // SEXTANT_TESTS_STN_ORACLE_H_
