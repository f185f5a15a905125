// Folding the executed past into the origin (stn::DcOptions::fold_executed, the default) against
// the unfolded check (the reference): along random execution sequences of random plan-shaped
// STNUs (chains of contingent and controllable steps, some in parallel, cross constraints and
// deadlines), executed mostly as a DC strategy would (inside the limits the check gives, ends
// within their bounds) and sometimes not (late, outside the limits, past a deadline), every
// state gets the same verdict, message, earliest and latest times and waits from both. And the
// incremental check (a DcMemo carried along the sequence, folded and unfolded; new plan
// versions midway, with a step added or a requirement dropped) against the same check without
// one: the same result, derived edges included.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "stn/network.h"
#include "stn/stnu.h"
#include "tests/stn/stnu_random_state.h"

namespace sextant::stn {
namespace {

using FoldCase = testing::StnuCase;

class FoldGen : public testing::RandomGen {
 public:
  using RandomGen::RandomGen;

  // Up to three parallel chains of up to 8 steps; a step is a contingent link or a
  // controllable duration; consecutive steps of a chain separated by a gap; a few constraints
  // across chains and deadlines from the origin.
  FoldCase Plan() {
    FoldCase in;
    in.reaction_delay = U(0, 3) == 0 ? U(1, 2) : 0;
    std::vector<TimepointId> all;
    const int chains = U(1, 3);
    for (int c = 0; c < chains; ++c) {
      TimepointId prev = kOrigin;
      const int steps = U(1, 8);
      for (int s = 0; s < steps; ++s) {
        const TimepointId a = in.net.AddTimepoint(absl::StrCat("s", c, "_", s));
        const TimepointId e = in.net.AddTimepoint(absl::StrCat("e", c, "_", s));
        in.net.AddConstraint(prev, a, U(0, 2), U(0, 3) == 0 ? kInfinity : U(3, 12)).IgnoreError();
        const Time l = U(1, 6);
        const Time u = l + U(0, 5);
        const absl::StatusOr<ConstraintId> id = in.net.AddConstraint(a, e, l, u);
        if (id.ok() && U(0, 3) != 0) {
          in.links.push_back({a, e, l, u, *id, absl::StrCat("step", c, "_", s)});
        }
        all.push_back(a);
        all.push_back(e);
        prev = e;
      }
      in.net.AddConstraint(kOrigin, prev, 0, U(20, 90)).IgnoreError();
    }
    const int cross = U(0, 4);
    for (int i = 0; i < cross && all.size() > 1; ++i) {
      const TimepointId x = all[U(0, static_cast<int>(all.size()) - 1)];
      const TimepointId y = all[U(0, static_cast<int>(all.size()) - 1)];
      if (x != y) in.net.AddConstraint(x, y, -U(0, 30), U(0, 30)).IgnoreError();
    }
    return in;
  }

  // A step (a contingent link or a controllable duration) after a timepoint not yet executed,
  // before another one maybe.
  void AddStep(FoldCase* in) {
    std::vector<TimepointId> open;
    for (TimepointId t = 1; t < in->net.num_timepoints(); ++t) {
      if (!in->net.IsExecuted(t)) open.push_back(t);
    }
    if (open.empty()) return;
    const TimepointId p = open[U(0, static_cast<int>(open.size()) - 1)];
    const TimepointId a = in->net.AddTimepoint("added_s");
    const TimepointId e = in->net.AddTimepoint("added_e");
    in->net.AddConstraint(p, a, U(0, 2), U(3, 12)).IgnoreError();
    const Time l = U(1, 6);
    const Time u = l + U(0, 5);
    const absl::StatusOr<ConstraintId> id = in->net.AddConstraint(a, e, l, u);
    if (id.ok() && U(0, 2) != 0) in->links.push_back({a, e, l, u, *id, "added step"});
    const TimepointId q = open[U(0, static_cast<int>(open.size()) - 1)];
    if (q != p) in->net.AddConstraint(e, q, 0, kInfinity).IgnoreError();
  }

  void DropConstraint(FoldCase* in);
};

// Another new plan version: a requirement dropped (a goal given up, a step replanned), so that
// some bounds loosen and the memo's distances are too tight for the new network.
void FoldGen::DropConstraint(FoldCase* in) {
  std::vector<ConstraintId> ids;
  for (ConstraintId c = 0; c < in->net.num_constraint_ids(); ++c) {
    const bool link = std::any_of(in->links.begin(), in->links.end(),
                                  [c](const ContingentLink& l) { return l.constraint == c; });
    if (in->net.IsActive(c) && !link) ids.push_back(c);
  }
  if (!ids.empty()) in->net.RemoveConstraint(ids[U(0, static_cast<int>(ids.size()) - 1)]).IgnoreError();
}

struct Tally {
  int dc = 0, not_dc = 0, folded_dc = 0;
  int64_t reused = 0, rerun = 0;  // back-propagations taken from a memo, run again
  int64_t bounds_kept = 0, bounds_settled = 0;  // the bounds' candidates proved, nodes settled
};

struct Memos {
  DcMemo folded, unfolded;
};

// `same_derived`: derived_edges too (folding derives fewer).
void ExpectSame(const absl::StatusOr<DcResult>& x, const absl::StatusOr<DcResult>& y,
                const std::string& what, bool same_derived) {
  ASSERT_EQ(x.ok(), y.ok()) << what;
  if (!y.ok()) {
    EXPECT_EQ(x.status(), y.status()) << what;
    return;
  }
  ASSERT_EQ(x->controllable, y->controllable) << what << ": " << y->message;
  EXPECT_EQ(x->message, y->message) << what;
  EXPECT_EQ(x->earliest, y->earliest) << what;
  EXPECT_EQ(x->latest, y->latest) << what;
  EXPECT_EQ(x->waits, y->waits) << what;
  if (same_derived) {
    EXPECT_EQ(x->derived_edges, y->derived_edges) << what;
  }
}

void Compare(const FoldCase& in, const std::string& what, Tally* tally, Memos* memos,
             DcResult* limits) {
  DcOptions folded{.reaction_delay = in.reaction_delay};
  DcOptions reference = folded;
  reference.fold_executed = false;
  const absl::StatusOr<DcResult> f = CheckDynamicControllability(in.net, in.links, folded);
  const absl::StatusOr<DcResult> r = CheckDynamicControllability(in.net, in.links, reference);
  ExpectSame(CheckDynamicControllability(in.net, in.links, folded, &memos->folded), f,
             absl::StrCat(what, " (incremental, folded)"), true);
  tally->reused += memos->folded.reused;
  tally->rerun += memos->folded.rerun;
  tally->bounds_kept += memos->folded.bounds_kept;
  tally->bounds_settled += memos->folded.bounds_settled;
  ExpectSame(CheckDynamicControllability(in.net, in.links, reference, &memos->unfolded), r,
             absl::StrCat(what, " (incremental, unfolded)"), true);
  ExpectSame(f, r, what, false);
  if (::testing::Test::HasFatalFailure() || !r.ok()) return;
  if (!r->controllable) {
    ++tally->not_dc;
    return;
  }
  ++tally->dc;
  bool any_executed = false;
  for (TimepointId t = 1; t < in.net.num_timepoints(); ++t) any_executed |= in.net.IsExecuted(t);
  if (any_executed) ++tally->folded_dc;
  *limits = *r;
}

// One execution sequence: now moves by 0-3, and each timepoint that may execute by now does so
// with some chance: a controllable one inside the limits of the last DC result (else anywhere
// the STN allows), a contingent end within its bounds (rarely later).
void RunSequence(uint64_t seed, Tally* tally) {
  FoldGen gen(seed);
  FoldCase in = gen.Plan();
  const int n = in.net.num_timepoints();
  std::vector<int32_t> link_of(n + 2, -1);
  for (int32_t k = 0; k < static_cast<int32_t>(in.links.size()); ++k) {
    link_of[in.links[k].contingent] = k;
  }
  DcResult limits;
  Memos memos;
  const std::string what = absl::StrCat("seed ", seed);
  Compare(in, absl::StrCat(what, " at start"), tally, &memos, &limits);
  const bool obey = gen.U(0, 4) != 0;
  Time now = 0;
  for (int round = 0; round < 60 && !::testing::Test::HasFailure(); ++round) {
    now += gen.U(0, 3);
    if (!in.net.AdvanceNow(now).ok()) return;
    if (round == 10 && gen.U(0, 1) == 0) {
      // A new plan version: a step added after a timepoint still to execute, the memos kept.
      gen.AddStep(&in);
      link_of.resize(in.net.num_timepoints(), -1);
      if (static_cast<int32_t>(in.links.size()) > 0 && in.links.back().contingent >= n) {
        link_of[in.links.back().contingent] = static_cast<int32_t>(in.links.size()) - 1;
      }
    }
    if (round == 20 && gen.U(0, 1) == 0) gen.DropConstraint(&in);
    for (TimepointId t = 1; t < in.net.num_timepoints(); ++t) {
      if (in.net.IsExecuted(t) || gen.U(0, 2) != 0) continue;
      Time lo = std::max<Time>(in.net.lb(t), 0), hi = std::min(in.net.ub(t), now);
      const int32_t k = link_of[t];
      if (k >= 0) {
        const ContingentLink& l = in.links[k];
        if (!in.net.IsExecuted(l.activation)) continue;
        const Time at = in.net.lb(l.activation);
        if (gen.U(0, 9) != 0) {
          lo = std::max(lo, at + l.lower);
          hi = std::min(hi, at + l.upper);
        }
      } else if (obey && limits.controllable && t < static_cast<TimepointId>(limits.latest.size())) {
        lo = std::max(lo, limits.earliest[t]);
        hi = std::min(hi, limits.latest[t]);
        for (const Wait& w : limits.waits) {
          const ContingentLink& l = in.links[w.link];
          if (w.waiter == t && !in.net.IsExecuted(l.contingent)) {
            lo = std::max(lo, in.net.IsExecuted(l.activation) ? in.net.lb(l.activation) + w.delay
                                                              : kInfinity);
          }
        }
      }
      if (lo > hi) continue;
      if (!in.net.Execute(t, gen.U(static_cast<int>(lo), static_cast<int>(hi))).ok()) continue;
    }
    Compare(in, absl::StrCat(what, " round ", round, " now ", now), tally, &memos, &limits);
  }
}

TEST(StnuFoldTest, AgreesWithTheUnfoldedCheckAlongExecutions) {
  Tally tally;
  for (uint64_t seed = 1; seed <= 800 && !::testing::Test::HasFailure(); ++seed) {
    RunSequence(seed, &tally);
  }
  std::printf("DC %d (with executed timepoints %d), not DC %d; incremental: %lld back-propagations "
              "taken, %lld run again; bounds: %lld distances proved, %lld settled again\n",
              tally.dc, tally.folded_dc, tally.not_dc, static_cast<long long>(tally.reused),
              static_cast<long long>(tally.rerun), static_cast<long long>(tally.bounds_kept),
              static_cast<long long>(tally.bounds_settled));
  EXPECT_GT(tally.folded_dc, 5000);
  EXPECT_GT(tally.not_dc, 2000);
  EXPECT_GT(tally.reused, tally.rerun);  // the memo is used, not only refilled
  // The bounds start from their candidates, and correct some (both paths are exercised).
  EXPECT_GT(tally.bounds_kept, 2 * tally.bounds_settled);
  EXPECT_GT(tally.bounds_settled, 1000);
}

// The incremental check's bounds start from candidates (the network's own earliest times, the
// last check's latest times) and keep only those that a path proves: a timepoint with a
// deadline but nothing before it has no earliest time, although the network's potential for it
// is its deadline; and a deadline dropped in a new plan version takes the latest times it held
// with it, although the memo still has them.
TEST(StnuFoldTest, TheIncrementalBoundsKeepOnlyWhatAPathProves) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C"),
                    x = net.AddTimepoint("X"), y = net.AddTimepoint("Y");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 5).ok());
  const ConstraintId dive = *net.AddConstraint(a, c, 2, 6, "(dive)");
  const std::vector<ContingentLink> links = {{a, c, 2, 6, dive, "(dive)"}};
  ASSERT_TRUE(net.AddConstraint(kOrigin, x, -kInfinity, 10).ok());  // no earliest time
  ASSERT_TRUE(net.AddConstraint(c, y, 0, kInfinity).ok());
  const ConstraintId deadline = *net.AddConstraint(kOrigin, y, -kInfinity, 30);
  DcMemo memo;
  absl::StatusOr<DcResult> r = CheckDynamicControllability(net, links, {}, &memo);
  ASSERT_TRUE(r.ok() && r->controllable);
  EXPECT_EQ(r->earliest[x], -kInfinity);
  EXPECT_EQ(r->latest[x], 10);
  EXPECT_EQ(r->latest[y], 30);
  EXPECT_EQ(r->latest[a], 5);
  ExpectSame(r, CheckDynamicControllability(net, links), "first check", true);
  ASSERT_TRUE(net.RemoveConstraint(deadline).ok());
  r = CheckDynamicControllability(net, links, {}, &memo);
  ASSERT_TRUE(r.ok() && r->controllable);
  EXPECT_EQ(r->latest[y], kInfinity);
  EXPECT_EQ(r->latest[c], 11);  // A at 5 at the latest, then the dive at its longest
  ExpectSame(r, CheckDynamicControllability(net, links), "deadline dropped", true);
}

}  // namespace
}  // namespace sextant::stn
