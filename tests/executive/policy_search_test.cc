// The searches on their own: SelectPolicy, the factory, paper vs cached on hand-made causal
// graphs (including a cycle), explanations, and invalidation on a new plan version.

#include "executive/policy_search.h"

#include "absl/strings/str_cat.h"
#include "executive/causal_graph.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/executive/auv_fixtures.h"

namespace sextant::executive {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(SelectPolicy, FixedPriorityAndDefault) {
  EXPECT_EQ(SelectPolicy({}), Policy::kLatestStart);
  EXPECT_EQ(SelectPolicy({Policy::kNone}), Policy::kLatestStart);
  EXPECT_EQ(SelectPolicy({Policy::kLatestStart, Policy::kEarliestStart}), Policy::kEarliestStart);
  EXPECT_EQ(SelectPolicy({Policy::kLatestStart}), Policy::kLatestStart);
}

TEST(MakePolicySearch, KnowsItsNamesAndRefusesOthers) {
  for (const std::string& n : PolicySearchNames()) {
    auto s = MakePolicySearch(n);
    ASSERT_TRUE(s.ok()) << n;
    EXPECT_EQ((*s)->name(), n);
  }
  auto bad = MakePolicySearch("eager");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("\"eager\""));
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("paper, cached, temporal"));
}

// A plan with only structure (steps, links, goals): the causal searches never read the STN.
planner::Plan StructurePlan(int steps, const std::vector<std::pair<int, int>>& links,
                            const std::vector<std::pair<int, Policy>>& goal_steps) {
  planner::Plan p;
  for (int i = 0; i < steps; ++i) {
    planner::Step s;
    s.id = i;
    s.kind = i == 0 ? planner::StepKind::kInitial : planner::StepKind::kAction;
    p.steps.push_back(s);
  }
  for (const auto& [step, policy] : goal_steps) {
    planner::Goal g;
    g.id = static_cast<GoalId>(p.goals.size());
    g.name = absl::StrCat("g", g.id);
    g.policy = policy;
    g.step = step;
    p.steps[step].kind = planner::StepKind::kGoal;
    p.steps[step].goal = g.id;
    p.goals.push_back(g);
  }
  for (const auto& [a, b] : links) {
    planner::CausalLink l;
    l.id = static_cast<planner::LinkId>(p.links.size());
    l.producer = a;
    l.consumer = b;
    p.links.push_back(l);
  }
  return p;
}

void ExpectSameAnswers(const planner::Plan& p) {
  auto paper = MakePolicySearch("paper");
  auto cached = MakePolicySearch("cached");
  (*paper)->Bind(&p);
  (*cached)->Bind(&p);
  for (StepId s = 0; s < static_cast<StepId>(p.steps.size()); ++s) {
    EXPECT_EQ((*paper)->PolicyFor(s), (*cached)->PolicyFor(s)) << "step " << s;
    EXPECT_EQ((*paper)->ExplainPath(s).size(), (*cached)->ExplainPath(s).size()) << "step " << s;
  }
}

TEST(CachedSearch, MatchesPaperOnACyclicCausalGraph) {
  // 1 -> 2 -> 3 -> 1 (a cycle no consistent plan has), 3 -> 4 (EARLIEST goal), 5 -> 6 (LATEST),
  // 2 -> 5, 7 isolated.
  planner::Plan p = StructurePlan(8, {{1, 2}, {2, 3}, {3, 1}, {3, 4}, {5, 6}, {2, 5}},
                                  {{4, Policy::kEarliestStart}, {6, Policy::kLatestStart}});
  ExpectSameAnswers(p);
  auto cached = MakePolicySearch("cached");
  (*cached)->Bind(&p);
  EXPECT_EQ((*cached)->PolicyFor(1).policy, Policy::kEarliestStart);
  EXPECT_EQ((*cached)->PolicyFor(1).distance, 3);
  EXPECT_THAT((*cached)->ExplainPath(1), ElementsAre(1, 2, 3, 4));
  EXPECT_EQ((*cached)->PolicyFor(5).policy, Policy::kLatestStart);
  EXPECT_EQ((*cached)->PolicyFor(5).source, PolicySource::kGoal);
  EXPECT_EQ((*cached)->PolicyFor(7).source, PolicySource::kDefault);
  EXPECT_TRUE((*cached)->ExplainPath(7).empty());
}

TEST(CachedSearch, PathsThroughAGoalStepWithItsOwnPolicy) {
  // 1 -> 2 (LATEST goal step that also feeds) -> 3 (EARLIEST goal step). The paper passes
  // through 2; 2 itself answers with its own policy.
  planner::Plan p = StructurePlan(4, {{1, 2}, {2, 3}},
                                  {{2, Policy::kLatestStart}, {3, Policy::kEarliestStart}});
  ExpectSameAnswers(p);
  auto cached = MakePolicySearch("cached");
  (*cached)->Bind(&p);
  EXPECT_EQ((*cached)->PolicyFor(1).policy, Policy::kEarliestStart);
  EXPECT_THAT((*cached)->ExplainPath(1), ElementsAre(1, 2, 3));
  EXPECT_EQ((*cached)->PolicyFor(2).source, PolicySource::kOwn);
  EXPECT_EQ((*cached)->PolicyFor(2).policy, Policy::kLatestStart);
}

TEST(CachedSearch, TiesGoToTheNearestGoalThenTheLowestGoalId) {
  // 1 -> 2 -> goal A (id 0); 1 -> goal B (id 1); 1 -> goal C (id 2): B and C at distance 1.
  planner::Plan p = StructurePlan(6, {{1, 2}, {2, 3}, {1, 5}, {1, 4}},
                                  {{3, Policy::kEarliestStart},
                                   {4, Policy::kEarliestStart},
                                   {5, Policy::kEarliestStart}});
  ExpectSameAnswers(p);
  auto cached = MakePolicySearch("cached");
  (*cached)->Bind(&p);
  EXPECT_EQ((*cached)->PolicyFor(1).goal, 1);
  EXPECT_EQ((*cached)->PolicyFor(1).distance, 1);
}

TEST(CachedSearch, ANewPlanVersionInvalidatesTheCache) {
  planner::Plan p = StructurePlan(4, {{1, 2}}, {{2, Policy::kLatestStart}, {3, Policy::kEarliestStart}});
  auto cached = MakePolicySearch("cached");
  (*cached)->Bind(&p);
  EXPECT_EQ((*cached)->PolicyFor(1).policy, Policy::kLatestStart);
  planner::Plan q = p;
  q.version = p.version + 1;
  q.links.push_back(planner::CausalLink{1, 1, planner::Happening::kEnd, -1, true, 3,
                                        planner::ConditionKind::kGoal, true});
  (*cached)->Bind(&q);
  EXPECT_EQ((*cached)->PolicyFor(1).policy, Policy::kEarliestStart);
  EXPECT_EQ((*cached)->PolicyFor(1).goal, 1);
}

TEST(CausalGraph, InactiveLinksAndStepsAreNotEdges) {
  planner::Plan p = StructurePlan(4, {{1, 2}, {2, 3}, {1, 3}}, {});
  p.links[1].active = false;
  p.steps[3].active = false;
  CausalGraph g(p);
  EXPECT_EQ(g.num_edges(), 1);
  EXPECT_THAT(g.Consumers(1), ElementsAre(2));
  EXPECT_TRUE(g.Consumers(2).empty());
}

TEST(PolicySearches, UnknownStepsGetTheDefault) {
  testing::AuvPlan f = testing::InitialPlan();
  for (const std::string& n : PolicySearchNames()) {
    auto s = MakePolicySearch(n);
    (*s)->Bind(&f.plan);
    (*s)->BeginTick();
    const PolicyDecision d = (*s)->PolicyFor(9999);
    EXPECT_EQ(d.policy, Policy::kLatestStart) << n;
    EXPECT_EQ(d.goal, -1) << n;
  }
}

TEST(PolicySearches, CachedMemoryIsLinearInSteps) {
  auto cached = MakePolicySearch("cached");
  planner::Plan small = StructurePlan(100, {}, {});
  planner::Plan big = StructurePlan(10000, {}, {});
  (*cached)->Bind(&small);
  const size_t a = (*cached)->MemoryBytes();
  (*cached)->Bind(&big);
  const size_t b = (*cached)->MemoryBytes();
  EXPECT_GT(b, a);
  EXPECT_LT(b / 10000, 40u);  // a few words per step
}

}  // namespace
}  // namespace sextant::executive
