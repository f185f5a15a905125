// Unit tests: dynamic controllability of STNUs on small cases worked out by hand.

#include "stn/stnu.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "stn/network.h"

namespace sextant::stn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::UnorderedElementsAre;

ContingentLink L(TimepointId a, TimepointId c, Time lower, Time upper, ConstraintId id = -1) {
  return ContingentLink{a, c, lower, upper, id, ""};
}

DcResult Check(const Network& net, const std::vector<ContingentLink>& links,
               const DcOptions& options = {}) {
  absl::StatusOr<DcResult> r = CheckDynamicControllability(net, links, options);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : DcResult{};
}

// A contingent duration with its own (non-requirement) constraint in the network, as the
// planner would enter it.
ContingentLink Link(Network& net, TimepointId a, TimepointId c, Time lower, Time upper,
                    std::string label) {
  const ConstraintId id = *net.AddConstraint(a, c, lower, upper, label);
  return ContingentLink{a, c, lower, upper, id, std::move(label)};
}

// A -[1,10]-> C and X within 1 of C (|C - X| <= 1). No fixed time for X works for every C
// (C may be anywhere in [1, 10]), so the network is not strongly controllable; but X can wait
// for C and execute at C: dynamically controllable, with the wait X >= A + 9 unless C has
// happened (X may not go before C - 1 and C may be as late as A + 10).
TEST(StnuTest, ReactingToAContingentEndIsDcButNotStronglyControllable) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C"),
                    x = net.AddTimepoint("X");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 0, "start").ok());
  const ContingentLink link = Link(net, a, c, 1, 10, "(dive)");
  ASSERT_TRUE(net.AddConstraint(x, c, -1, 1, "sync").ok());
  const DcResult r = Check(net, {link});
  ASSERT_TRUE(r.controllable) << r.message;
  EXPECT_THAT(r.waits, ElementsAre(Wait{x, 0, 9}));
  EXPECT_EQ(r.latest[a], 0);
  EXPECT_EQ(r.earliest[x], 0);  // from the ordinary bounds only: X >= C - 1 >= 0
  EXPECT_EQ(r.latest[x], 11);
  // Not strongly controllable: every fixed X misses some C in [1, 10].
  for (Time fixed = -5; fixed <= 20; ++fixed) {
    bool works_for_all = true;
    for (Time ct = 1; ct <= 10; ++ct) works_for_all &= ct - fixed >= -1 && ct - fixed <= 1;
    EXPECT_FALSE(works_for_all) << fixed;
  }
}

// The same duration, but X must come at least 2 before C: X <= C - 2 is decided before C is
// seen and C may be as early as A + 1, so X <= A - 1: fine while X may precede A. With X after
// A (X - A >= 0) it cannot: not DC (lower-case reduction).
TEST(StnuTest, ATimepointThatMustPrecedeAnUnseenEndIsNotDcWhenItCannotGoEarlyEnough) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C"),
                    x = net.AddTimepoint("X");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 0, "start").ok());
  const ContingentLink link = Link(net, a, c, 1, 10, "(dive)");
  const ConstraintId lead = *net.AddConstraint(x, c, 2, kInfinity, "lead");
  DcResult r = Check(net, {link});
  EXPECT_TRUE(r.controllable) << r.message;
  EXPECT_EQ(r.latest[x], -1);  // X at most A - 1, though the STN allows up to 8
  EXPECT_EQ(net.ub(x), 8);
  const ConstraintId after = *net.AddConstraint(a, x, 0, kInfinity, "after");
  r = Check(net, {link});
  EXPECT_FALSE(r.controllable);
  EXPECT_THAT(r.message, HasSubstr("(dive) takes as little as 1 (bounds [1, 10])"));
  EXPECT_THAT(r.constraints, UnorderedElementsAre(ConstraintSide{after, Side::kMin},
                                                  ConstraintSide{lead, Side::kMin}));
  EXPECT_THAT(r.links, ElementsAre(0));
}

// A requirement that narrows the contingent duration itself (C - A >= 5 for a duration nature
// may end at 1): not DC. The shortest path C -> A is the upper-case edge (-10), which alone
// would hide the requirement's -5 from the lower-case edge; the check must still see it.
TEST(StnuTest, ARequirementNarrowingTheDurationIsNotDc) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C");
  const ContingentLink link = Link(net, a, c, 1, 10, "(dive)");
  const ConstraintId narrow = *net.AddConstraint(a, c, 5, kInfinity, "long enough");
  const DcResult r = Check(net, {link});
  EXPECT_FALSE(r.controllable);
  EXPECT_THAT(r.message, HasSubstr("if (dive) takes as little as 1"));
  EXPECT_THAT(r.message, HasSubstr("'long enough' (>= 5) cannot be met"));
  EXPECT_THAT(r.constraints, ElementsAre(ConstraintSide{narrow, Side::kMin}));
  // The same with the duration's lower bound at 5: fine.
  const DcResult ok = Check(net, {ContingentLink{a, c, 5, 10, link.constraint, "(dive)"}});
  EXPECT_TRUE(ok.controllable) << ok.message;
}

// A1 -[5,10]-> C1, 1 tick, A2 -[3,7]-> C2 <= deadline. A strategy defers A2 to at most
// deadline - 7 (whatever C1 was) and A1 to at most deadline - 7 - 1 - 10: DC iff
// release + 10 + 1 + 7 <= deadline.
struct Chain {
  Network net;
  TimepointId a1, c1, a2, c2;
  ConstraintId deadline;
  std::vector<ContingentLink> links;
};
Chain MakeChain(Time deadline) {
  Chain ch;
  ch.a1 = ch.net.AddTimepoint("A1");
  ch.c1 = ch.net.AddTimepoint("C1");
  ch.a2 = ch.net.AddTimepoint("A2");
  ch.c2 = ch.net.AddTimepoint("C2");
  EXPECT_TRUE(ch.net.AddConstraint(kOrigin, ch.a1, 0, kInfinity, "release").ok());
  ch.links.push_back(Link(ch.net, ch.a1, ch.c1, 5, 10, "(go auv wp1 wp2)"));
  EXPECT_TRUE(ch.net.AddConstraint(ch.c1, ch.a2, 1, kInfinity, "then").ok());
  ch.links.push_back(Link(ch.net, ch.a2, ch.c2, 3, 7, "(go auv wp2 surface)"));
  ch.deadline = *ch.net.AddConstraint(kOrigin, ch.c2, -kInfinity, deadline, "deadline");
  return ch;
}

TEST(StnuTest, ChainLatestStartsAreDeadlineMinusWorstCases) {
  Chain ch = MakeChain(30);
  const DcResult r = Check(ch.net, ch.links);
  ASSERT_TRUE(r.controllable) << r.message;
  EXPECT_EQ(r.latest[ch.a2], 30 - 7);
  EXPECT_EQ(r.latest[ch.a1], 30 - 7 - 1 - 10);
  EXPECT_EQ(r.earliest[ch.a1], 0);
  EXPECT_EQ(r.earliest[ch.a2], 6);  // C1 at the earliest, plus 1
  // The plain STN only knows A2 <= 30 - 3 and A1 <= 30 - 3 - 1 - 5.
  EXPECT_EQ(ch.net.ub(ch.a2), 27);
  EXPECT_EQ(ch.net.ub(ch.a1), 21);
  EXPECT_GT(r.derived_edges, 0);
  // A2 follows C1 through a negative edge (it is enabled only once C1 is seen): no wait.
  EXPECT_THAT(r.waits, IsEmpty());
}

TEST(StnuTest, ChainIsDcExactlyWhenTheWorstCaseFits) {
  EXPECT_TRUE(Check(MakeChain(18).net, MakeChain(18).links).controllable);
  Chain ch = MakeChain(17);
  const DcResult r = Check(ch.net, ch.links);
  ASSERT_FALSE(r.controllable);
  EXPECT_THAT(r.links, UnorderedElementsAre(0, 1));
  EXPECT_THAT(r.constraints, ::testing::Contains(ConstraintSide{ch.deadline, Side::kMax}));
  EXPECT_THAT(r.message, HasSubstr("(go auv wp1 wp2) takes up to 10 (bounds [5, 10])"));
  EXPECT_THAT(r.message, HasSubstr("(go auv wp2 surface) takes up to 7 (bounds [3, 7])"));
  EXPECT_THAT(r.message, HasSubstr("'deadline' (<= 17)"));
  EXPECT_TRUE(r.earliest.empty());
  // The plain STN is consistent (every duration at its minimum fits).
  EXPECT_EQ(ch.net.ub(ch.c2), 17);
}

// The brief's example: the ascent activated at 140 may take up to 66 and the surface deadline
// is 200.
TEST(StnuTest, MessageNamesTheLinkAndTheDeadline) {
  Network net;
  const TimepointId a = net.AddTimepoint("leave vent2"), c = net.AddTimepoint("at-surface");
  const ContingentLink link = Link(net, a, c, 54, 66, "(go auv vent2 surface)");
  const ConstraintId deadline =
      *net.AddConstraint(kOrigin, c, -kInfinity, 200, "deadline at-surface");
  ASSERT_TRUE(net.Execute(a, 140).ok());
  const DcResult r = Check(net, {link});
  ASSERT_FALSE(r.controllable);
  EXPECT_THAT(r.message,
              HasSubstr("not dynamically controllable: if (go auv vent2 surface) takes up to 66 "
                        "(bounds [54, 66]), 'deadline at-surface' (<= 200) cannot be met: "));
  EXPECT_THAT(r.message, HasSubstr("the execution of leave vent2 at 140"));
  EXPECT_THAT(r.constraints, ElementsAre(ConstraintSide{deadline, Side::kMax}));
  {
    // In the owner's words for times (the network's TimeFormat): no raw ticks.
    Network worded = net;
    auto format = std::make_shared<TimeFormat>();
    format->time = [](Time t) { return "T" + std::to_string(t); };
    format->duration = [](Time d) { return "D" + std::to_string(d); };
    worded.SetTimeFormat(format);
    const DcResult w = Check(worded, {link});
    EXPECT_THAT(w.message, HasSubstr("if (go auv vent2 surface) takes up to D66 (bounds [D54, D66]), "
                                     "'deadline at-surface' (<= T200) cannot be met: "));
    EXPECT_THAT(w.message, HasSubstr("the execution of leave vent2 at T140"));
  }
  EXPECT_THAT(r.links, ElementsAre(0));
  // Executed at 134 instead, it fits.
  Network early;
  const TimepointId a2 = early.AddTimepoint("leave vent2"), c2 = early.AddTimepoint("surface");
  const ContingentLink link2 = Link(early, a2, c2, 54, 66, "(go auv vent2 surface)");
  ASSERT_TRUE(early.AddConstraint(kOrigin, c2, -kInfinity, 200, "deadline").ok());
  ASSERT_TRUE(early.Execute(a2, 134).ok());
  EXPECT_TRUE(Check(early, {link2}).controllable);
}

// Activated at 10, bounds [2, 20], now 15 and not yet seen: nature's remaining choice is
// [5, 20] (it cannot end before now), so a requirement C - A >= 4 that was not DC at the start
// (C might have ended at 12) is DC now; and past 30 the link is overdue.
TEST(StnuTest, ExecutedActivationAndNowShrinkTheRemainingChoice) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C");
  const ContingentLink link = Link(net, a, c, 2, 20, "(survey)");
  ASSERT_TRUE(net.AddConstraint(a, c, 4, kInfinity, "at least 4").ok());
  EXPECT_FALSE(Check(net, {link}).controllable);
  ASSERT_TRUE(net.AdvanceNow(10).ok());
  ASSERT_TRUE(net.Execute(a, 10).ok());
  EXPECT_FALSE(Check(net, {link}).controllable);  // elapsed 0: still [2, 20]
  ASSERT_TRUE(net.AdvanceNow(15).ok());
  DcResult r = Check(net, {link});
  ASSERT_TRUE(r.controllable) << r.message;
  EXPECT_EQ(r.earliest[c], 15);
  EXPECT_EQ(r.latest[c], 30);
  ASSERT_TRUE(net.AdvanceNow(30).ok());
  EXPECT_TRUE(Check(net, {link}).controllable);  // it may still end now
  ASSERT_TRUE(net.AdvanceNow(31).ok());
  r = Check(net, {link});
  EXPECT_FALSE(r.controllable);
  EXPECT_THAT(r.message, HasSubstr("(survey) is overdue"));
  EXPECT_THAT(r.message, HasSubstr("by 30"));
  EXPECT_THAT(r.links, ElementsAre(0));
  // Once observed, the link is an ordinary constraint between two executed timepoints.
  Network seen;
  const TimepointId a2 = seen.AddTimepoint("A"), c2 = seen.AddTimepoint("C");
  const ContingentLink link2 = Link(seen, a2, c2, 2, 20, "(survey)");
  ASSERT_TRUE(seen.Execute(a2, 10).ok());
  ASSERT_TRUE(seen.Execute(c2, 12).ok());
  ASSERT_TRUE(seen.AdvanceNow(40).ok());
  r = Check(seen, {link2});
  EXPECT_TRUE(r.controllable) << r.message;
  EXPECT_EQ(r.earliest[c2], 12);
  EXPECT_EQ(r.latest[c2], 12);
}

// Executed timepoints are pinned and the others start at now: the waits that remain refer to
// the activation's actual time.
TEST(StnuTest, WaitsAfterTheActivationExecutes) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C"),
                    x = net.AddTimepoint("X");
  const ContingentLink link = Link(net, a, c, 1, 10, "(dive)");
  ASSERT_TRUE(net.AddConstraint(x, c, -1, 1, "sync").ok());
  ASSERT_TRUE(net.AdvanceNow(5).ok());
  ASSERT_TRUE(net.Execute(a, 5).ok());
  ASSERT_TRUE(net.AdvanceNow(7).ok());
  const DcResult r = Check(net, {link});
  ASSERT_TRUE(r.controllable) << r.message;
  EXPECT_EQ(r.earliest[a], 5);
  EXPECT_EQ(r.latest[a], 5);
  EXPECT_EQ(r.earliest[x], 7);  // C >= now, X >= C - 1, and X >= now
  EXPECT_THAT(r.waits, ElementsAre(Wait{x, 0, 9}));  // X >= 14 unless C has been seen
}

// C must end by 10 and may take 10 once A starts at 0: DC without delay; with a reaction delay
// of 1 the end may be learnt at 11.
TEST(StnuTest, ReactionDelayMakesATightCaseNotDc) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, kInfinity, "release").ok());
  const ContingentLink link = Link(net, a, c, 5, 10, "(dive)");
  ASSERT_TRUE(net.AddConstraint(kOrigin, c, -kInfinity, 10, "deadline").ok());
  EXPECT_TRUE(Check(net, {link}).controllable);
  const DcResult r = Check(net, {link}, DcOptions{.reaction_delay = 1});
  EXPECT_FALSE(r.controllable);
  EXPECT_THAT(r.message, HasSubstr("(dive) takes up to 11 (bounds [5, 10] + reaction delay 1)"));
}

// Two contingent links from the same activation, and a controllable that must follow both:
// it waits for each separately.
TEST(StnuTest, TwoLinksFromOneActivation) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c1 = net.AddTimepoint("C1"),
                    c2 = net.AddTimepoint("C2"), x = net.AddTimepoint("X");
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 0, 0, "start").ok());
  const ContingentLink l1 = Link(net, a, c1, 2, 6, "(sonar)");
  const ContingentLink l2 = Link(net, a, c2, 1, 8, "(camera)");
  ASSERT_TRUE(net.AddConstraint(c1, x, 0, kInfinity, "after sonar").ok());
  ASSERT_TRUE(net.AddConstraint(c2, x, 0, kInfinity, "after camera").ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, x, -kInfinity, 8, "report").ok());
  const DcResult r = Check(net, {l1, l2});
  ASSERT_TRUE(r.controllable) << r.message;
  EXPECT_THAT(r.waits, ElementsAre(Wait{x, 0, 6}, Wait{x, 1, 8}));
  EXPECT_EQ(r.latest[x], 8);
  EXPECT_FALSE(Check(net, {ContingentLink{a, c2, 1, 9, l2.constraint, "(camera)"}, l1})
                   .controllable);
}

TEST(StnuTest, MalformedLinksAreRefused) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), c = net.AddTimepoint("C"),
                    d = net.AddTimepoint("D");
  const ConstraintId other = *net.AddConstraint(a, d, 0, 5);
  const auto refused = [&](const std::vector<ContingentLink>& links, const char* why,
                           DcOptions options = {}) {
    const absl::StatusOr<DcResult> r = CheckDynamicControllability(net, links, options);
    ASSERT_FALSE(r.ok()) << why;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kInvalidArgument) << why;
    EXPECT_THAT(std::string(r.status().message()), HasSubstr(why));
  };
  refused({L(a, 9, 1, 2)}, "unknown timepoint");
  refused({L(-1, c, 1, 2)}, "unknown timepoint");
  refused({L(a, c, 3, 2)}, "0 <= lower <= upper < inf");
  refused({L(a, c, -1, 2)}, "0 <= lower <= upper < inf");
  refused({L(a, c, 1, kInfinity)}, "0 <= lower <= upper < inf");
  refused({L(a, a, 1, 2)}, "activation == contingent");
  refused({L(a, kOrigin, 1, 2)}, "the origin cannot be contingent");
  refused({L(a, c, 1, 2), L(d, c, 1, 2)}, "already contingent for link 0");
  refused({L(a, c, 1, 2, 99)}, "unknown constraint 99");
  refused({L(a, c, 1, 2, other)}, "does not join its activation to its contingent");
  refused({L(a, c, 1, 2)}, "reaction_delay", DcOptions{.reaction_delay = -1});
  Network executed = net;
  ASSERT_TRUE(executed.Execute(c, 3).ok());
  const absl::StatusOr<DcResult> r = CheckDynamicControllability(executed, {L(a, c, 1, 2)});
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("executed before its activation"));
  // The origin is executed at 0 by definition: it may activate a link that has ended.
  EXPECT_TRUE(CheckDynamicControllability(executed, {L(kOrigin, c, 1, 5)}).ok());
}

TEST(StnuTest, TheNetworkIsNotModifiedAndNoLinksIsAnStn) {
  Network net;
  const TimepointId a = net.AddTimepoint("A"), b = net.AddTimepoint("B");
  ASSERT_TRUE(net.AddConstraint(a, b, 3, 8).ok());
  ASSERT_TRUE(net.AddConstraint(kOrigin, a, 1, 4).ok());
  const int32_t constraints = net.num_constraint_ids();
  const DcResult r = Check(net, {});
  ASSERT_TRUE(r.controllable);
  for (TimepointId t = 0; t < net.num_timepoints(); ++t) {
    EXPECT_EQ(r.earliest[t], net.lb(t)) << t;
    EXPECT_EQ(r.latest[t], net.ub(t)) << t;
  }
  EXPECT_EQ(net.num_constraint_ids(), constraints);
  EXPECT_EQ(net.num_checkpoints(), 0);
}

// 10000 timepoints in one chain of contingent steps: the back-propagations nest along the
// whole chain, which must not overflow the call stack (they are iterative).
TEST(StnuTest, LongChainsDoNotOverflowTheStack) {
  Network net;
  std::vector<ContingentLink> links;
  TimepointId prev = kOrigin;
  for (int i = 0; i < 5000; ++i) {
    const TimepointId s = net.AddTimepoint("", 3 * i), e = net.AddTimepoint("", 3 * i + 2);
    ASSERT_TRUE(net.AddConstraint(prev, s, 1, kInfinity).ok());
    if (i % 2 == 0) {
      links.push_back(Link(net, s, e, 1, 2, ""));
    } else {
      ASSERT_TRUE(net.AddConstraint(s, e, 1, 2).ok());
    }
    prev = e;
  }
  // Worst case: 5000 separations of 1, 2500 contingent steps of 2, 2500 controllable ones
  // of 1 (the strategy picks the short end of those).
  ASSERT_TRUE(net.AddConstraint(kOrigin, prev, -kInfinity, 12500).ok());
  DcResult r = Check(net, links);
  ASSERT_TRUE(r.controllable) << r.message;
  EXPECT_EQ(r.latest[prev - 1], 12500 - 1);
  EXPECT_EQ(r.latest[1], 1);  // the first step starts at once
  ASSERT_TRUE(net.AddConstraint(kOrigin, prev, -kInfinity, 12499).ok());
  r = Check(net, links);
  EXPECT_FALSE(r.controllable);
}

}  // namespace
}  // namespace sextant::stn
