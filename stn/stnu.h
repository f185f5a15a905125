#ifndef SEXTANT_STN_STNU_H_
#define SEXTANT_STN_STNU_H_

// Simple Temporal Networks with Uncertainty (STNU) on top of a Network: some durations are
// contingent (nature chooses them within bounds; the executive only observes the end), and the
// question is dynamic controllability (DC): is there a strategy that executes the controllable
// timepoints, reacting to what it has observed so far, such that every requirement constraint
// holds whatever the contingent durations turn out to be?
//
// The check is Morris's O(n^3) algorithm (Morris 2014, "Dynamic Controllability and
// Dispatchability Relationships", CPAIOR) on the labelled distance graph of Morris & Muscettola
// 2005. Semantics are the standard ones of those papers: reaction may be instantaneous (a
// timepoint may execute at the very time a contingent end is observed), see docs/stn.md.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "stn/network.h"
#include "stn/time.h"

namespace sextant::stn {

// Once `activation` executes, nature sets `contingent` somewhere in
// [t(activation) + lower, t(activation) + upper]; the executive only observes it.
// 0 <= lower <= upper < kInfinity.
struct ContingentLink {
  TimepointId activation = kOrigin;
  TimepointId contingent = kOrigin;
  Time lower = 0;
  Time upper = 0;
  // The network's own constraint for this duration, if any (its bounds are normally
  // [lower, upper]); it is NOT a requirement: the link replaces it.
  ConstraintId constraint = -1;
  std::string label;  // "(go auv wp1 wp2)" for explanations
};

// `waiter` (controllable) must not execute before t(activation of links[link]) + delay while that
// link's contingent timepoint has not executed (Morris's wait <C:-delay>).
struct Wait {
  TimepointId waiter = kOrigin;
  int32_t link = -1;  // index into the links given
  Time delay = 0;
  friend bool operator==(const Wait&, const Wait&) = default;
};

struct DcOptions {
  // Observation delay: a contingent end is learnt up to this long after it happens. Each link
  // whose contingent has not executed is checked as if its upper bound were
  // upper + reaction_delay.
  Time reaction_delay = 0;
  // Morris's check only. Executed timepoints (but the activations of links still running) are
  // folded into the origin before the check: a constraint u -> t, t executed at x, becomes the
  // same bound on u from the origin, so the check's work grows with the part of the network
  // still to execute, not with the mission so far. The verdict, earliest, latest and waits are
  // the same as unfolded (tests/stn/stnu_fold_test.cc checks it on random execution
  // sequences); derived_edges counts fewer. A result that is not controllable is recomputed
  // unfolded, so that its explanation names the original constraints. false: the unfolded
  // check alone (the reference).
  bool fold_executed = true;
};

struct DcResult {
  bool controllable = true;
  // When not controllable: readable, naming the contingent links (label, bounds) and the
  // requirement constraints (their labels) on the semi-reducible negative cycle.
  std::string message;
  std::vector<ConstraintSide> constraints;  // requirement constraint sides on the cycle
  std::vector<int32_t> links;               // contingent links on the cycle (input indices)
  // When controllable, per timepoint id (size num_timepoints): the bounds of the timepoint in
  // the dispatchable network (original requirements + the edges the DC check derived), with
  // executed timepoints pinned to their times and unexecuted ones >= now. For a controllable
  // timepoint, `latest` is the latest time a DC strategy may execute it whatever the
  // contingent durations turn out to be, `earliest` the earliest it may (waits aside).
  std::vector<Time> earliest, latest;
  std::vector<Wait> waits;    // sorted by (waiter, link)
  int64_t derived_edges = 0;  // edges the check added (for the benchmarks)
};

// What a check leaves for the next one on the same network, so that a re-check after an
// execution or a clock step redoes only what the change reaches (the incremental checks of
// Nilsson, Kvarnstrom & Doherty's EfficientIDC, on Morris 2014's back-propagations): per
// back-propagation source, the nodes whose incoming edges it read and the edges it derived.
// A back-propagation is taken as it was when none of the nodes it read has other incoming
// edges than last time (same tails, weights, labels; executed and contingent alike) and every
// back-propagation it went through is taken too, or was run again and derived the same edges
// and waits as last time (early cutoff); the others run again. The derived edges of a
// back-propagation are a function of what it reads, so the result is the same as without a
// memo (verdict, earliest, latest, waits, derived_edges; tests/stn/stnu_fold_test.cc). The
// bounds' two shortest-path passes start from candidates (to the origin: the network's own
// earliest times; from it: the last check's latest times, kept here) and settle only the
// nodes whose candidate no path of tight edges proves or some edge improves. A result
// that is not controllable is the plain check's (the memo is then emptied). What is taken is
// decided by comparing edges alone, so a memo may be given another network than the last one
// (a new plan version with timepoints added): it is then used where the two agree. Only the
// check reads or writes the fields.
struct DcMemo {
  struct Key {  // one incoming edge of a node, in stable node ids (see stnu.cc)
    int32_t from;
    int32_t code;
    Time weight;
    friend bool operator==(const Key&, const Key&) = default;
    friend auto operator<=>(const Key&, const Key&) = default;
  };
  struct Source {  // one back-propagation
    bool valid = false;
    std::vector<int32_t> read;                   // stable ids
    std::vector<std::pair<int32_t, Time>> edges;  // derived u -> source: (stable u, weight)
    std::vector<std::pair<TimepointId, Time>> waits;  // (waiter, delay), for a clone source
  };
  int32_t num_timepoints = -1;  // -1: empty
  std::vector<int32_t> key_start;
  std::vector<Key> keys;
  std::vector<int32_t> order;  // sources, each after those it went through
  std::vector<Source> sources;  // by stable id
  // The last check's latest times: each node's distance from the origin in the graph the
  // bounds are computed on (by stable id; kInfinity: none), from which the next check's pass
  // starts.
  std::vector<Time> from;
  // The last check's counts (for tests and benchmarks): back-propagations taken / run again;
  // in the bounds' two passes, nodes whose candidate distance was proved / settled again.
  int64_t reused = 0, rerun = 0;
  int64_t bounds_kept = 0, bounds_settled = 0;
};

// Checks the network's active constraints plus `links`. Executed timepoints are fixed at their
// times; a link whose contingent has executed is an ordinary constraint; a link whose
// activation has executed and whose contingent has not: nature's remaining choice is
// [max(lower, now - t(a)), upper] (an end not yet seen by `now` cannot be earlier than now); if
// now - t(a) > upper (+ reaction_delay) the link is overdue: not controllable.
// INVALID_ARGUMENT for a malformed link (unknown timepoint, lower > upper, lower < 0, infinite
// upper, contingent executed but activation not, a timepoint contingent for two links,
// activation == contingent, the origin as contingent, a `constraint` that is unknown or does
// not join activation to contingent) or a negative reaction_delay. The network is not
// modified.
absl::StatusOr<DcResult> CheckDynamicControllability(const Network& net,
                                                     const std::vector<ContingentLink>& links,
                                                     const DcOptions& options = {});
// The same check, incremental: `memo` holds what the last check on this network left (empty at
// first) and is updated. nullptr: as above.
absl::StatusOr<DcResult> CheckDynamicControllability(const Network& net,
                                                     const std::vector<ContingentLink>& links,
                                                     const DcOptions& options, DcMemo* memo);

}  // namespace sextant::stn

#endif  // SEXTANT_STN_STNU_H_
