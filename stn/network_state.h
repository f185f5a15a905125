#ifndef SEXTANT_STN_NETWORK_STATE_H_
#define SEXTANT_STN_NETWORK_STATE_H_

// The whole state of an stn::Network as plain data, for saving a network and rebuilding it
// exactly (a server's mission snapshots). Exact means more than the same constraints: the
// shortest-path trees (which edge supports a bound), the feasible potentials and the order of
// every adjacency list are what later propagations, supports and conflict explanations walk,
// so a network rebuilt from its constraints alone could explain or tie-break differently.
// Export between operations only: live checkpoints (and their trail) are not part of it.

#include <cstdint>
#include <string>
#include <vector>

#include "stn/network.h"

namespace sextant::stn {

// A 128-bit internal value (bounds and potentials are kept wide: sums of many int64 weights).
struct WideValue {
  int64_t hi = 0;
  uint64_t lo = 0;
  friend bool operator==(const WideValue&, const WideValue&) = default;
};

struct NetworkState {
  struct EdgeState {
    TimepointId from = kOrigin;
    TimepointId to = kOrigin;
    Time weight = 0;
    ConstraintId cid = -1;
    Side side = Side::kMax;
    int32_t out_pos = -1;
    int32_t in_pos = -1;
    friend bool operator==(const EdgeState&, const EdgeState&) = default;
  };
  struct ConstraintState {
    Constraint constraint;
    int32_t edge_max = -1;
    int32_t edge_min = -1;
    bool active = false;
  };
  // Per timepoint:
  std::vector<std::string> names;
  std::vector<WideValue> lb, ub, pot;
  std::vector<int32_t> lb_parent, ub_parent;  // edge references (see network_impl.h)
  std::vector<uint8_t> executed, exempt;
  std::vector<std::vector<int32_t>> out, in;
  // Per edge and per constraint id:
  std::vector<EdgeState> edges;
  std::vector<ConstraintState> constraints;
  Time now = -kInfinity;
  int64_t next_checkpoint = 1;
};

}  // namespace sextant::stn

#endif  // SEXTANT_STN_NETWORK_STATE_H_
