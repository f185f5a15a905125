// PDDL3 trajectory constraints and preferences compiled into the ground Task: monitoring facts,
// timed literals at the constraint's times, extra conditions, conditional monitoring effects as
// action variants, goals (planner/pddl3/README.md states each compilation and why it is sound).

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "planner/pddl3/pddl3.h"
#include "planner/plan/ipc_plan.h"

namespace sextant::planner::pddl3 {
namespace {

using pddl::Pddl3Constraint;
using pddl::Pddl3Kind;
using pddl::Pddl3Literal;

constexpr int kMaxVariants = 256;

#define SEXTANT_PDDL3_RETURN_IF_ERROR(expr)       \
  do {                                            \
    const absl::Status pddl3_status = (expr);     \
    if (!pddl3_status.ok()) return pddl3_status;  \
  } while (false)

bool Contains(const std::vector<FactId>& v, FactId f) { return std::find(v.begin(), v.end(), f) != v.end(); }

const std::vector<FactId>& Adds(const GroundAction& a, int snap) { return snap == 0 ? a.start_add : a.end_add; }
const std::vector<FactId>& Dels(const GroundAction& a, int snap) { return snap == 0 ? a.start_del : a.end_del; }

// The snap makes the literal true (an add wins over a delete of the same fact in one happening).
bool Makes(const GroundAction& a, int snap, const Pddl3Literal& l) {
  if (l.fact < 0) return false;
  const bool add = Contains(Adds(a, snap), l.fact);
  return l.positive ? add : (!add && Contains(Dels(a, snap), l.fact));
}
bool Breaks(const GroundAction& a, int snap, const Pddl3Literal& l) {
  if (l.fact < 0) return false;
  const bool add = Contains(Adds(a, snap), l.fact);
  return l.positive ? (!add && Contains(Dels(a, snap), l.fact)) : add;
}
bool TilMakes(const TimedLiteral& t, const Pddl3Literal& l) { return l.fact >= 0 && t.fact == l.fact && t.positive == l.positive; }
bool TilBreaks(const TimedLiteral& t, const Pddl3Literal& l) { return l.fact >= 0 && t.fact == l.fact && t.positive != l.positive; }

std::string LiteralName(const Task& task, const Pddl3Literal& l) {
  if (l.fact < 0) return l.value ? "(true)" : "(false)";
  const std::string f = FactToString(task.facts[l.fact]);
  return l.positive ? f : absl::StrCat("(not ", f, ")");
}

using Cond = std::pair<FactId, bool>;  // a fact, and whether it must hold

// An effect applied only when every literal of `conds` holds just before the snap ("on"; the
// snap then also requires `require`); otherwise ("off", one variant per literal of `conds`
// that fails) nothing. Empty `conds`: always on.
struct CondEffect {
  int snap = 0;
  std::vector<Cond> conds;
  std::vector<Cond> require;
  std::vector<FactId> add, del;
};

// The snap makes the conjunction true: it makes one of its literals and breaks none; `conds`
// gets the literals it does not make, which must hold before it. False for a conjunction with
// a literal that never holds.
bool BecomesTrue(const GroundAction& a, int snap, const std::vector<Pddl3Literal>& conj, std::vector<Cond>* conds) {
  conds->clear();
  bool makes = false;
  for (const Pddl3Literal& l : conj) {
    if (l.fact < 0) {
      if (!l.value) return false;
      continue;
    }
    if (Breaks(a, snap, l)) return false;
    if (Makes(a, snap, l)) {
      makes = true;
    } else {
      conds->push_back({l.fact, l.positive});
    }
  }
  return makes;
}

// The snap makes the conjunction false: it breaks one of its literals, and all of them hold
// before it (`conds`).
bool BecomesFalse(const GroundAction& a, int snap, const std::vector<Pddl3Literal>& conj, std::vector<Cond>* conds) {
  conds->clear();
  bool breaks = false;
  for (const Pddl3Literal& l : conj) {
    if (l.fact < 0) {
      if (!l.value) return false;
      continue;
    }
    breaks = breaks || Breaks(a, snap, l);
    conds->push_back({l.fact, l.positive});
  }
  return breaks;
}

bool TilTouches(const TimedLiteral& t, const std::vector<Pddl3Literal>& conj) {
  for (const Pddl3Literal& l : conj) {
    if (l.fact >= 0 && t.fact == l.fact) return true;
  }
  return false;
}

struct Edit {
  std::array<std::vector<FactId>, 2> pos, neg, add, del;  // per snap
  std::vector<CondEffect> cond;
  bool removed = false;
};

void SortUnique(std::vector<FactId>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

class Compiler {
 public:
  Compiler(const Task& task, const pddl::Pddl3Spec& spec) : original_(task), spec_(spec), t_(task) {
    edits_.resize(task.actions.size());
  }

  absl::StatusOr<CompiledPddl3> Run(const std::vector<bool>& enabled) {
    for (size_t i = 0; i < spec_.constraints.size(); ++i) {
      const Pddl3Constraint& c = spec_.constraints[i];
      if (!c.hard() && (i >= enabled.size() || !enabled[i])) continue;
      absl::Status s = Compile(static_cast<int>(i), c);
      if (!s.ok()) return s;
    }
    absl::Status s = Materialize();
    if (!s.ok()) return s;
    SortUnique(&t_.init);
    std::stable_sort(t_.timed_literals.begin(), t_.timed_literals.end(),
                     [](const TimedLiteral& a, const TimedLiteral& b) { return a.time < b.time; });
    SortUnique(&t_.goal_pos);
    SortUnique(&t_.goal_neg);
    CompiledPddl3 out;
    out.task = std::move(t_);
    out.impossible = std::move(impossible_);
    return out;
  }

 private:
  bool InitHolds(const Pddl3Literal& l) const {
    if (l.fact < 0) return l.value;
    return std::binary_search(original_.init.begin(), original_.init.end(), l.fact) == l.positive;
  }
  bool InitHolds(const std::vector<Pddl3Literal>& conj) const {
    return std::all_of(conj.begin(), conj.end(), [&](const Pddl3Literal& l) { return InitHolds(l); });
  }
  static bool NeverHolds(const std::vector<Pddl3Literal>& conj) {
    return std::any_of(conj.begin(), conj.end(), [](const Pddl3Literal& l) { return l.fact < 0 && !l.value; });
  }
  // A conjunction of several literals whose literal a timed literal changes: the monitor
  // would need an effect conditional on the others at that literal.
  absl::Status RefuseTilsOnConjunction(const Pddl3Constraint& c, const std::vector<Pddl3Literal>& conj) const {
    if (conj.size() < 2) return absl::OkStatus();
    return RefuseConditionalTils(c, [&](const TimedLiteral& t) { return TilTouches(t, conj); });
  }

  FactId NewFact(int index, const std::string& what) {
    t_.facts.push_back(Fact{absl::StrCat("pddl3-", what, "-", index), {}});
    return static_cast<FactId>(t_.facts.size() - 1);
  }

  void AddTil(Time time, FactId f, bool positive) {
    if (time <= 0) {
      if (positive) {
        t_.init.push_back(f);
      } else {
        t_.init.erase(std::remove(t_.init.begin(), t_.init.end(), f), t_.init.end());
      }
      return;
    }
    t_.timed_literals.push_back(TimedLiteral{time, f, positive});
  }

  void Impossible(const Pddl3Constraint& c, const std::string& why) {
    if (impossible_.empty()) impossible_ = absl::StrCat(c.where, ": ", c.text, " can never hold: ", why);
  }

  absl::Status Unsupported(const Pddl3Constraint& c, const std::string& why) const {
    return absl::UnimplementedError(absl::StrCat(c.where, ": unsupported feature: ", c.text, ": ", why));
  }

  // kUnimplemented for the first timed literal `changes` says the monitor depends on: its
  // effect on the monitor would have to be conditional on the state at that literal.
  template <typename F>
  absl::Status RefuseConditionalTils(const Pddl3Constraint& c, F changes) const {
    for (const TimedLiteral& t : original_.timed_literals) {
      if (changes(t)) {
        return Unsupported(c, absl::StrCat("the timed literal ", TilText(t),
                                           " changes it: the monitor would need an effect conditional on the "
                                           "state at a timed literal"));
      }
    }
    return absl::OkStatus();
  }

  std::string TilText(const TimedLiteral& t) const {
    return absl::StrCat("(at ", FormatTimeCompact(t.time, original_.resolution), " ",
                        t.positive ? "" : "(not ", FactToString(original_.facts[t.fact]), t.positive ? "" : ")", ")");
  }

  template <typename F>
  void ForEachSnap(F f) {
    for (size_t a = 0; a < original_.actions.size(); ++a) {
      for (int snap = 0; snap < 2; ++snap) f(original_.actions[a], edits_[a], snap);
    }
  }

  absl::Status Compile(int i, const Pddl3Constraint& c) {
    switch (c.kind) {
      case Pddl3Kind::kGoal:
        for (const Pddl3Literal& l : c.a) {
          if (l.fact < 0) {
            if (!l.value) Impossible(c, "a fact that never changes is false");
            continue;
          }
          (l.positive ? t_.goal_pos : t_.goal_neg).push_back(l.fact);
        }
        return absl::OkStatus();
      case Pddl3Kind::kAlways:
        for (const Pddl3Literal& l : c.a) {
          if (!InitHolds(l)) {
            Impossible(c, absl::StrCat(LiteralName(original_, l), " does not hold at the start"));
            continue;
          }
          for (const TimedLiteral& t : original_.timed_literals) {
            if (TilBreaks(t, l)) Impossible(c, absl::StrCat("the timed literal ", TilText(t), " breaks it"));
          }
          ForEachSnap([&](const GroundAction& a, Edit& e, int snap) {
            if (Breaks(a, snap, l)) e.removed = true;
          });
        }
        return absl::OkStatus();
      case Pddl3Kind::kSometime:
      case Pddl3Kind::kWithin: {
        if (InitHolds(c.a)) return absl::OkStatus();
        if (NeverHolds(c.a)) {
          Impossible(c, "a fact that never changes is false");
          return absl::OkStatus();
        }
        SEXTANT_PDDL3_RETURN_IF_ERROR(RefuseTilsOnConjunction(c, c.a));
        const bool within = c.kind == Pddl3Kind::kWithin;
        const FactId seen = NewFact(i, within ? "within" : "sometime");
        FactId open = -1;
        if (within) {
          open = NewFact(i, "within-open");
          t_.init.push_back(open);
          // Closed epsilon after t: a happening that reads `open` is then at t at the latest
          // (interfering happenings are epsilon apart), so one at t itself still counts.
          AddTil(c.t1 + original_.epsilon, open, false);
        }
        ForEachSnap([&](const GroundAction& a, Edit& e, int snap) {
          std::vector<Cond> conds;
          if (!BecomesTrue(a, snap, c.a, &conds)) return;
          if (within) conds.push_back({open, true});
          if (conds.empty()) {
            e.add[snap].push_back(seen);
          } else {
            e.cond.push_back(CondEffect{snap, conds, {}, {seen}, {}});
          }
        });
        for (const TimedLiteral& t : original_.timed_literals) {  // one literal (else refused above)
          if (c.a.size() == 1 && TilMakes(t, c.a[0]) && (!within || t.time <= c.t1)) AddTil(t.time, seen, true);
        }
        t_.goal_pos.push_back(seen);
        return absl::OkStatus();
      }
      case Pddl3Kind::kAtMostOnce: {
        if (NeverHolds(c.a)) return absl::OkStatus();
        SEXTANT_PDDL3_RETURN_IF_ERROR(
            RefuseConditionalTils(c, [&](const TimedLiteral& t) { return TilTouches(t, c.a); }));
        const FactId done = NewFact(i, "at-most-once-done");
        ForEachSnap([&](const GroundAction& a, Edit& e, int snap) {
          std::vector<Cond> conds;
          if (BecomesTrue(a, snap, c.a, &conds)) {
            if (conds.empty()) {
              e.neg[snap].push_back(done);
            } else {
              e.cond.push_back(CondEffect{snap, conds, {{done, false}}, {}, {}});
            }
          } else if (BecomesFalse(a, snap, c.a, &conds)) {
            e.cond.push_back(CondEffect{snap, conds, {}, {done}, {}});
          }
        });
        return absl::OkStatus();
      }
      case Pddl3Kind::kSometimeBefore: {
        if (InitHolds(c.a)) {
          Impossible(c, "its first condition holds at the start, before anything");
          return absl::OkStatus();
        }
        if (NeverHolds(c.a)) return absl::OkStatus();
        SEXTANT_PDDL3_RETURN_IF_ERROR(RefuseConditionalTils(c, [&](const TimedLiteral& t) {
          return c.a.size() == 1 ? TilMakes(t, c.a[0]) : TilTouches(t, c.a);
        }));
        SEXTANT_PDDL3_RETURN_IF_ERROR(RefuseTilsOnConjunction(c, c.b));
        const FactId seen = NewFact(i, "sometime-before-seen");
        if (InitHolds(c.b)) t_.init.push_back(seen);
        for (const TimedLiteral& t : original_.timed_literals) {
          if (c.b.size() == 1 && TilMakes(t, c.b[0])) AddTil(t.time, seen, true);
        }
        ForEachSnap([&](const GroundAction& act, Edit& e, int snap) {
          std::vector<Cond> conds;
          if (BecomesTrue(act, snap, c.b, &conds)) {
            if (conds.empty()) {
              e.add[snap].push_back(seen);
            } else {
              e.cond.push_back(CondEffect{snap, conds, {}, {seen}, {}});
            }
          }
          // seen must hold before this snap's effects: b strictly before a.
          if (BecomesTrue(act, snap, c.a, &conds)) {
            if (conds.empty()) {
              e.pos[snap].push_back(seen);
            } else {
              e.cond.push_back(CondEffect{snap, conds, {{seen, true}}, {}, {}});
            }
          }
        });
        return absl::OkStatus();
      }
      case Pddl3Kind::kSometimeAfter: {
        const Pddl3Literal& a = c.a[0];
        const Pddl3Literal& b = c.b[0];
        if (a.fact < 0 && !a.value) return absl::OkStatus();
        if (b.fact < 0 && b.value) return absl::OkStatus();
        if (a.fact < 0) {  // a always holds: b must hold in the last state
          if (b.fact < 0) {
            Impossible(c, "the second literal never holds");
          } else {
            (b.positive ? t_.goal_pos : t_.goal_neg).push_back(b.fact);
          }
          return absl::OkStatus();
        }
        if (b.fact < 0) {  // b never holds: a must never hold
          if (InitHolds(a)) Impossible(c, "the first literal holds at the start and the second never does");
          for (const TimedLiteral& t : original_.timed_literals) {
            if (TilMakes(t, a)) Impossible(c, absl::StrCat("the timed literal ", TilText(t), " makes the first true"));
          }
          ForEachSnap([&](const GroundAction& act, Edit& e, int snap) {
            if (Makes(act, snap, a)) e.removed = true;
          });
          return absl::OkStatus();
        }
        if (absl::Status s = RefuseConditionalTils(c, [&](const TimedLiteral& t) { return TilBreaks(t, b) || TilMakes(t, a); });
            !s.ok()) {
          return s;
        }
        const FactId pending = NewFact(i, "sometime-after-pending");
        if (InitHolds(a) && !InitHolds(b)) t_.init.push_back(pending);
        for (const TimedLiteral& t : original_.timed_literals) {
          if (TilMakes(t, b)) AddTil(t.time, pending, false);
        }
        ForEachSnap([&](const GroundAction& act, Edit& e, int snap) {
          if (Makes(act, snap, b)) {
            e.del[snap].push_back(pending);
          } else if (Breaks(act, snap, b)) {
            if (Makes(act, snap, a)) {
              e.add[snap].push_back(pending);
            } else if (!Breaks(act, snap, a)) {
              e.cond.push_back(CondEffect{snap, {{a.fact, a.positive}}, {}, {pending}, {}});
            }
          } else if (Makes(act, snap, a)) {
            e.cond.push_back(CondEffect{snap, {{b.fact, !b.positive}}, {}, {pending}, {}});
          }
        });
        t_.goal_neg.push_back(pending);
        return absl::OkStatus();
      }
      case Pddl3Kind::kHoldDuring:
      case Pddl3Kind::kHoldAfter: {
        const bool after = c.kind == Pddl3Kind::kHoldAfter;
        const Time t1 = c.t1;
        const Time t2 = after ? stn::kInfinity : c.t2;
        if (t2 <= t1) return absl::OkStatus();  // an empty window
        for (size_t k = 0; k < c.a.size(); ++k) {
          const Pddl3Literal& l = c.a[k];
          if (l.fact < 0) {
            if (!l.value) Impossible(c, "a fact that never changes is false");
            continue;
          }
          const std::string tag = absl::StrCat(after ? "hold-after" : "hold-during", "-", k);
          const FactId in = NewFact(i, absl::StrCat(tag, "-in"));
          FactId pre = -1, ok = -1;
          if (t1 <= 0) {
            if (!InitHolds(l)) Impossible(c, absl::StrCat(LiteralName(original_, l), " does not hold at time 0"));
            t_.init.push_back(in);
          } else {
            pre = NewFact(i, absl::StrCat(tag, "-before"));
            ok = NewFact(i, absl::StrCat(tag, "-ok"));
            t_.init.push_back(pre);
            if (InitHolds(l)) t_.init.push_back(ok);
            AddTil(t1, pre, false);
            AddTil(t1, in, true);
            t_.goal_pos.push_back(ok);
          }
          // Opened epsilon before t2 (when the window is wider than that): a breaker, which must
          // read (not in), then happens at t2 at the earliest, where the window ends.
          if (t2 < stn::kInfinity) AddTil(t2 - original_.epsilon > t1 ? t2 - original_.epsilon : t2, in, false);
          for (const TimedLiteral& t : original_.timed_literals) {
            if (TilBreaks(t, l)) {
              if (t.time >= t1 && t.time < t2) {
                Impossible(c, absl::StrCat("the timed literal ", TilText(t), " breaks it inside the window"));
              } else if (t.time < t1) {
                AddTil(t.time, ok, false);
              }
            } else if (TilMakes(t, l) && t.time <= t1 && ok >= 0) {
              AddTil(t.time, ok, true);
            }
          }
          ForEachSnap([&](const GroundAction& act, Edit& e, int snap) {
            if (Breaks(act, snap, l)) {
              e.neg[snap].push_back(in);
              if (pre >= 0) e.cond.push_back(CondEffect{snap, {{pre, true}}, {}, {}, {ok}});
            } else if (Makes(act, snap, l) && pre >= 0) {
              e.cond.push_back(CondEffect{snap, {{pre, true}}, {}, {ok}, {}});
            }
          });
        }
        return absl::OkStatus();
      }
    }
    return absl::OkStatus();
  }

  // The compiled actions: removed ones left out, the others with their extra conditions and
  // effects, split into one variant per combination of their conditional effects.
  absl::Status Materialize() {
    std::vector<GroundAction> out;
    out.reserve(original_.actions.size());
    for (size_t i = 0; i < original_.actions.size(); ++i) {
      const Edit& e = edits_[i];
      if (e.removed) continue;
      GroundAction base = original_.actions[i];
      for (int snap = 0; snap < 2; ++snap) {
        auto& pos = snap == 0 ? base.start_pos : base.end_pos;
        auto& neg = snap == 0 ? base.start_neg : base.end_neg;
        auto& add = snap == 0 ? base.start_add : base.end_add;
        auto& del = snap == 0 ? base.start_del : base.end_del;
        pos.insert(pos.end(), e.pos[snap].begin(), e.pos[snap].end());
        neg.insert(neg.end(), e.neg[snap].begin(), e.neg[snap].end());
        add.insert(add.end(), e.add[snap].begin(), e.add[snap].end());
        del.insert(del.end(), e.del[snap].begin(), e.del[snap].end());
      }
      // One option per conditional effect: 0 on (its conditions hold), j > 0 off because its
      // j-th condition fails.
      int64_t count = 1;
      for (const CondEffect& ce : e.cond) {
        count *= static_cast<int64_t>(ce.conds.empty() ? 1 : 1 + ce.conds.size());
        if (count > kMaxVariants) {
          return absl::ResourceExhaustedError(absl::StrCat(
              "compiling the PDDL3 constraints: ", ActionToString(base), " would need more than ", kMaxVariants,
              " variants: it changes too many monitored literals"));
        }
      }
      std::vector<GroundAction> variants;
      for (int64_t index = 0; index < count; ++index) {
        GroundAction v = base;
        int64_t rest = index;
        for (const CondEffect& ce : e.cond) {
          const int64_t options = ce.conds.empty() ? 1 : 1 + static_cast<int64_t>(ce.conds.size());
          const int64_t option = rest % options;
          rest /= options;
          auto& pos = ce.snap == 0 ? v.start_pos : v.end_pos;
          auto& neg = ce.snap == 0 ? v.start_neg : v.end_neg;
          if (option == 0) {
            for (const auto& [f, holds] : ce.conds) (holds ? pos : neg).push_back(f);
            for (const auto& [f, holds] : ce.require) (holds ? pos : neg).push_back(f);
            auto& add = ce.snap == 0 ? v.start_add : v.end_add;
            auto& del = ce.snap == 0 ? v.start_del : v.end_del;
            add.insert(add.end(), ce.add.begin(), ce.add.end());
            del.insert(del.end(), ce.del.begin(), ce.del.end());
          } else {
            const auto& [f, holds] = ce.conds[option - 1];
            (holds ? neg : pos).push_back(f);
          }
        }
        for (auto* list : {&v.start_pos, &v.start_neg, &v.over_pos, &v.over_neg, &v.end_pos, &v.end_neg,
                           &v.start_add, &v.start_del, &v.end_add, &v.end_del}) {
          SortUnique(list);
        }
        auto clash = [](const std::vector<FactId>& p, const std::vector<FactId>& q) {
          for (FactId f : p) {
            if (std::binary_search(q.begin(), q.end(), f)) return true;
          }
          return false;
        };
        if (clash(v.start_pos, v.start_neg) || clash(v.end_pos, v.end_neg)) continue;
        auto same = [](const GroundAction& x, const GroundAction& y) {
          return x.start_pos == y.start_pos && x.start_neg == y.start_neg && x.end_pos == y.end_pos &&
                 x.end_neg == y.end_neg && x.start_add == y.start_add && x.start_del == y.start_del &&
                 x.end_add == y.end_add && x.end_del == y.end_del;
        };
        if (std::any_of(variants.begin(), variants.end(), [&](const GroundAction& w) { return same(v, w); })) continue;
        variants.push_back(std::move(v));
      }
      for (GroundAction& v : variants) out.push_back(std::move(v));
    }
    t_.actions = std::move(out);
    return absl::OkStatus();
  }

  const Task& original_;
  const pddl::Pddl3Spec& spec_;
  Task t_;
  std::vector<Edit> edits_;
  std::string impossible_;
};

}  // namespace

absl::StatusOr<CompiledPddl3> CompilePddl3(const Task& task, const pddl::Pddl3Spec& spec,
                                           const std::vector<bool>& enabled) {
  Compiler compiler(task, spec);
  return compiler.Run(enabled);
}

}  // namespace sextant::planner::pddl3
