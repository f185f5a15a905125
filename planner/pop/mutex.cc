#include "planner/pop/mutex.h"

#include <algorithm>
#include <utility>

namespace sextant::planner::pop {
namespace {

// A snap as a classical action on atoms (facts, then running items).
struct AtomAction {
  std::vector<int32_t> pre, add, del;
};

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
  std::vector<uint64_t> mask(words), add_mask(words);
  for (bool changed = true; changed;) {
    changed = false;
    for (const AtomAction& a : actions) {
      bool applicable = true;
      for (size_t i = 0; i < a.pre.size() && applicable; ++i) {
        for (size_t j = i; j < a.pre.size() && applicable; ++j) {
          applicable = !m.Mutex(a.pre[i], a.pre[j]);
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
        reached[q >> 6] |= uint64_t{1} << (q & 63);
        uint64_t* rq = row(q);
        for (size_t w = 0; w < words; ++w) {
          uint64_t fresh = (mask[w] | add_mask[w]) & ~rq[w];
          if (fresh == 0) continue;
          changed = true;
          rq[w] |= fresh;
          for (; fresh != 0; fresh &= fresh - 1) {
            const int32_t f = static_cast<int32_t>(w * 64 + __builtin_ctzll(fresh));
            row(f)[q >> 6] |= uint64_t{1} << (q & 63);
          }
        }
      }
    }
  }
  return m;
}

}  // namespace sextant::planner::pop
