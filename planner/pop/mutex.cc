#include "planner/pop/mutex.h"

#include <algorithm>
#include <utility>

namespace sextant::planner::pop {
namespace {

// A snap as a classical action on atoms (facts, then running items).
struct AtomAction {
  std::vector<int32_t> pre, add, del;
};

// Work allowed: this many applications of every snap (FIFO rounds), in all.
constexpr int32_t kRoundsOfAll = 40;

std::vector<int32_t> SortedUnique(std::vector<int32_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

std::optional<SnapMutexes> SnapMutexes::Compute(const CompiledTask& task, int32_t max_atoms) {
  const int32_t nf = task.num_facts();
  const int32_t na = task.num_actions();
  const int32_t atoms = nf + task.num_runnables();
  if (atoms > max_atoms) return std::nullopt;
  SnapMutexes m;
  m.num_facts_ = nf;
  m.atoms_ = atoms;
  m.row_words_ = (static_cast<size_t>(atoms) + 63) / 64;
  m.pairs_.assign(static_cast<size_t>(atoms) * m.row_words_, 0);

  std::vector<AtomAction> actions;
  actions.reserve(task.num_ops());
  for (int32_t id = 0; id < task.num_ops(); ++id) {
    const Op op = task.OpAt(id);
    const Snap& s = task.snap(id);
    AtomAction a{s.pre_pos, s.add, s.del};
    switch (op.kind) {
      case OpKind::kStart:
      case OpKind::kGoalStart:
        a.add.push_back(m.RunningAtom(op.kind == OpKind::kStart ? op.index : na + op.index));
        break;
      case OpKind::kEnd:
      case OpKind::kGoalEnd: {
        const bool action = op.kind == OpKind::kEnd;
        const Snap& start = task.snap(Op{action ? OpKind::kStart : OpKind::kGoalStart, op.index});
        const int32_t run = m.RunningAtom(action ? op.index : na + op.index);
        a.pre.insert(a.pre.end(), start.inv_pos.begin(), start.inv_pos.end());
        a.pre.push_back(run);
        a.del.push_back(run);
        break;
      }
      case OpKind::kTimedLiteral:
        break;
    }
    a.pre = SortedUnique(std::move(a.pre));
    a.add = SortedUnique(std::move(a.add));
    a.del = SortedUnique(std::move(a.del));
    actions.push_back(std::move(a));
  }

  const size_t words = m.row_words_;
  auto row = [&](int32_t a) { return &m.pairs_[static_cast<size_t>(a) * words]; };
  auto set_pair = [&](int32_t a, int32_t b) {
    row(a)[b >> 6] |= uint64_t{1} << (b & 63);
    row(b)[a >> 6] |= uint64_t{1} << (a & 63);
  };
  std::vector<uint64_t> reached(words, 0);  // atoms reached alone
  const std::vector<FactId>& init = task.task().init;
  for (FactId f : init) {
    reached[f >> 6] |= uint64_t{1} << (f & 63);
    for (FactId g : init) set_pair(f, g);
  }
  // Rounds over the actions whose preconditions' rows changed in the round before (at first,
  // all): what an action yields depends only on those rows (and, with no precondition, on
  // the atoms reached). A chain of 1,000 waypoints takes 1,000 rounds, each touching a few.
  std::vector<std::vector<int32_t>> by_pre(atoms);
  std::vector<int32_t> no_pre;
  for (size_t i = 0; i < actions.size(); ++i) {
    if (actions[i].pre.empty()) no_pre.push_back(static_cast<int32_t>(i));
    for (int32_t p : actions[i].pre) by_pre[p].push_back(static_cast<int32_t>(i));
  }
  std::vector<int32_t> round(actions.size());
  for (size_t i = 0; i < actions.size(); ++i) round[i] = static_cast<int32_t>(i);
  std::vector<uint8_t> dirty(atoms, 0), queued(actions.size(), 0);
  std::vector<int32_t> dirty_atoms;
  bool reached_grew = false;
  auto touch = [&](int32_t x) {
    if (!dirty[x]) {
      dirty[x] = 1;
      dirty_atoms.push_back(x);
    }
  };
  std::vector<uint64_t> mask(words), add_mask(words);
  // A bound on the work: where the rounds keep coming back to most actions (a fact every action
  // needs, whose row grows each round along a chain of 1,000 waypoints) the table costs more
  // than it can buy; then no table (the test that uses it is off).
  int64_t budget = int64_t{kRoundsOfAll} * static_cast<int64_t>(actions.size());
  while (!round.empty()) {
    budget -= static_cast<int64_t>(round.size());
    if (budget < 0) return std::nullopt;
    for (int32_t i : round) {
      const AtomAction& a = actions[i];
      bool applicable = true;
      for (size_t x = 0; x < a.pre.size() && applicable; ++x) {
        for (size_t y = x; y < a.pre.size() && applicable; ++y) {
          applicable = !m.Mutex(a.pre[x], a.pre[y]);
        }
      }
      if (!applicable) continue;
      // The atoms that may hold with all of the preconditions and that the action leaves alone
      // hold with each of its adds afterwards; its adds hold together.
      mask = reached;
      for (int32_t p : a.pre) {
        const uint64_t* r = row(p);
        for (size_t w = 0; w < words; ++w) mask[w] &= r[w];
      }
      for (int32_t d : a.del) mask[d >> 6] &= ~(uint64_t{1} << (d & 63));
      std::fill(add_mask.begin(), add_mask.end(), 0);
      for (int32_t q : a.add) add_mask[q >> 6] |= uint64_t{1} << (q & 63);
      for (int32_t q : a.add) {
        if (!(reached[q >> 6] >> (q & 63) & 1)) reached_grew = true;
        reached[q >> 6] |= uint64_t{1} << (q & 63);
        uint64_t* rq = row(q);
        for (size_t w = 0; w < words; ++w) {
          uint64_t fresh = (mask[w] | add_mask[w]) & ~rq[w];
          if (fresh == 0) continue;
          rq[w] |= fresh;
          touch(q);
          for (; fresh != 0; fresh &= fresh - 1) {
            const int32_t f = static_cast<int32_t>(w * 64 + __builtin_ctzll(fresh));
            row(f)[q >> 6] |= uint64_t{1} << (q & 63);
            touch(f);
          }
        }
      }
    }
    round.clear();
    for (int32_t x : dirty_atoms) {
      dirty[x] = 0;
      for (int32_t i : by_pre[x]) {
        if (!queued[i]) {
          queued[i] = 1;
          round.push_back(i);
        }
      }
    }
    dirty_atoms.clear();
    if (reached_grew) {
      for (int32_t i : no_pre) {
        if (!queued[i]) {
          queued[i] = 1;
          round.push_back(i);
        }
      }
      reached_grew = false;
    }
    for (int32_t i : round) queued[i] = 0;
    std::sort(round.begin(), round.end());  // deterministic, in op order
  }
  return m;
}

}  // namespace sextant::planner::pop
