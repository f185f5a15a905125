#ifndef SEXTANT_PLANNER_POP_MUTEX_H_
#define SEXTANT_PLANNER_POP_MUTEX_H_

// Pairs of facts that never hold together in a state the search reaches (h^2 mutexes,
// Haslum & Geffner 2000, computed on the snap actions the search applies). A state here is
// what the search's states are: the facts and the actions (and goal steps) running; each
// runnable item gets an atom "running" of its own, added by its start and deleted by its end
// (an item never runs twice at once: the search does not start what is running). A start
// needs its at-start conditions, an end its at-end ones, its item running and the item's
// over-all conditions (they hold in every state while it runs: the search checks them after
// every happening); a timed literal needs nothing. Negative and numeric conditions, the order
// of timed literals and the over-all conditions of the other running items are ignored: the
// pairs found reachable are a superset of the pairs some reached state holds, so a pair found
// unreachable is a true mutex of every state reached from the task's initial state.

#include <cstdint>
#include <optional>
#include <vector>

#include "planner/pop/compiled_task.h"

namespace sextant::planner::pop {

class SnapMutexes {
 public:
  // nullopt when the task has more than `max_atoms` atoms (facts and runnable items; the
  // table holds atoms^2 bits), or when reaching the fixpoint takes more than 40 applications
  // of every snap (mutex.cc).
  static std::optional<SnapMutexes> Compute(const CompiledTask& task, int32_t max_atoms = 4096);

  // The atom of runnable item `r` (an action id, or num_actions() + a window goal) running.
  int32_t RunningAtom(int32_t r) const { return num_facts_ + r; }
  int32_t num_atoms() const { return atoms_; }
  // Whether atoms a and b (a == b: atom a alone) hold together in no reached state.
  bool Mutex(int32_t a, int32_t b) const {
    return !(pairs_[static_cast<size_t>(a) * row_words_ + (b >> 6)] >> (b & 63) & 1);
  }

 private:
  SnapMutexes() = default;
  int32_t num_facts_ = 0;
  int32_t atoms_ = 0;
  size_t row_words_ = 0;
  std::vector<uint64_t> pairs_;  // row a, bit b: the pair {a, b} may hold together
};

}  // namespace sextant::planner::pop

#endif  // SEXTANT_PLANNER_POP_MUTEX_H_
