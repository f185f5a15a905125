#ifndef SEXTANT_EXECUTIVE_DISPATCH_LIMITS_H_
#define SEXTANT_EXECUTIVE_DISPATCH_LIMITS_H_

// The limits a dynamic execution strategy puts on each controllable timepoint of a plan with
// contingent durations (stn/stnu.h): the latest time that still meets every requirement
// whatever nature picks within the bounds (a deferred leg leaves room for the worst case of
// what follows it), the earliest, and the waits (not before A + x unless contingent C has been
// observed). Recomputed lazily, after each execution, from the executed plan: the check then
// knows every duration observed so far, and what it allows only widens as ends come in early.
// The re-check is incremental (stn::DcMemo): it re-runs only the back-propagations that the
// execution, the clock or a running step's remaining bounds reach (and, on a new plan version,
// the steps added or removed), and its bounds settle only the timepoints whose earliest or
// latest time changed; same limits as a full check.
//
// Plans without contingent steps have no limits (the STN's bounds are the whole story).

#include <string>
#include <vector>

#include "planner/plan.h"
#include "stn/network.h"
#include "stn/stnu.h"

namespace sextant::executive {

class DispatchLimits {
 public:
  // A new plan version: its contingent links. `observation_delay`: how late an end may be
  // learnt (the executive's round), checked as part of each contingent duration.
  // `fold_executed`: stn::DcOptions::fold_executed. `incremental`: each check starts from what
  // the last one left (stn::DcMemo); false: a full check every time (the reference).
  void Reset(const planner::Plan& plan, stn::Time observation_delay, bool fold_executed = true,
             bool incremental = true);
  // Something executed: the limits are recomputed before they are next read.
  void Invalidate() { dirty_ = true; }

  // Whether the limits apply: the plan has contingent steps and is dynamically controllable
  // from where it stands (refreshed first). When it is not (an end came outside its bounds,
  // or the plan was built without the check), the executive falls back on the STN's bounds
  // and problem() says why.
  bool Active(const planner::Plan& plan);
  const std::string& problem() const { return problem_; }
  bool has_links() const { return !links_.empty(); }

  stn::Time Earliest(stn::TimepointId t) const;
  stn::Time Latest(stn::TimepointId t) const;

  // The wait that holds t at the latest: until when (kInfinity when the activation has not
  // executed) and for which contingent end; until == -kInfinity when none holds.
  struct Hold {
    stn::Time until = -stn::kInfinity;
    stn::TimepointId contingent = stn::kOrigin;
  };
  Hold WaitOf(const planner::Plan& plan, stn::TimepointId t) const;

  int64_t checks() const { return checks_; }  // DC checks run (for tests and benchmarks)
  // Back-propagations the incremental checks took as they were / ran again, over all checks.
  int64_t reused_backprops() const { return reused_; }
  int64_t rerun_backprops() const { return rerun_; }

  // Snapshots: the limits as they are, including a result computed before later clock steps
  // (Active refreshes only after an execution or a new plan, not when now moves): a limits
  // object refreshed on the restored plan could answer differently from the live one.
  struct State {
    std::vector<stn::ContingentLink> links;
    stn::Time observation_delay = 0;
    bool dirty = true;
    bool controllable = false;
    std::string problem;
    std::vector<stn::Time> earliest, latest;
    std::vector<stn::Wait> waits;
    std::vector<int32_t> wait_begin;
    int64_t checks = 0;
  };
  State ExportState() const;
  void ImportState(State state);

 private:
  void Refresh(const planner::Plan& plan);

  std::vector<stn::ContingentLink> links_;
  stn::Time observation_delay_ = 0;
  bool fold_executed_ = true;
  bool incremental_ = true;
  // What the last check left for the next (not in snapshots: a restored one starts afresh,
  // with the same result).
  stn::DcMemo memo_;
  int64_t reused_ = 0, rerun_ = 0;
  bool dirty_ = true;
  bool controllable_ = false;
  std::string problem_;
  stn::DcResult result_;
  // Waits by waiter: [wait_begin_[t], wait_begin_[t + 1]) in result_.waits (sorted by waiter).
  std::vector<int32_t> wait_begin_;
  int64_t checks_ = 0;
};

}  // namespace sextant::executive

#endif  // SEXTANT_EXECUTIVE_DISPATCH_LIMITS_H_
