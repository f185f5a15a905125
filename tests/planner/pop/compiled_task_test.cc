// CompiledTask::StartConditionsHold, the search's flat test of a candidate start, against its
// definition: the start conditions hold on the state, and the over-all conditions hold on the
// state the start's effects lead to (deletes, then adds).

#include "planner/pop/compiled_task.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "tests/planner/pop/task_builder.h"

namespace sextant::planner::pop {
namespace {

using testing::TaskBuilder;

bool Holds(const std::vector<uint64_t>& facts, FactId f) { return facts[f >> 6] >> (f & 63) & 1; }

bool ByDefinition(const Snap& s, std::vector<uint64_t> facts) {
  for (FactId f : s.pre_pos) {
    if (!Holds(facts, f)) return false;
  }
  for (FactId f : s.pre_neg) {
    if (Holds(facts, f)) return false;
  }
  for (FactId f : s.del) facts[f >> 6] &= ~(uint64_t{1} << (f & 63));
  for (FactId f : s.add) facts[f >> 6] |= uint64_t{1} << (f & 63);
  for (FactId f : s.inv_pos) {
    if (!Holds(facts, f)) return false;
  }
  for (FactId f : s.inv_neg) {
    if (Holds(facts, f)) return false;
  }
  return true;
}

TEST(CompiledTaskTest, StartConditionsHoldIsTheStartAndOverAllTest) {
  std::mt19937 rng(151220);
  auto pick = [&](int32_t nf, int32_t most) {
    std::vector<FactId> out;
    const int32_t k = std::uniform_int_distribution<int32_t>(0, most)(rng);
    for (int32_t i = 0; i < k; ++i)
      out.push_back(std::uniform_int_distribution<int32_t>(0, nf - 1)(rng));
    return out;
  };
  int32_t applicable = 0, refused = 0;
  for (int32_t task_index = 0; task_index < 200; ++task_index) {
    TaskBuilder b;
    // Few facts, so that conditions and effects often name the same fact.
    const int32_t nf = std::uniform_int_distribution<int32_t>(2, 70)(rng);
    for (int32_t f = 0; f < nf; ++f) b.Fact("f" + std::to_string(f));
    for (int32_t a = 0; a < 20; ++a) {
      GroundAction& x = b.Action("a" + std::to_string(a), 1);
      x.start_pos = pick(nf, 2);
      x.start_neg = pick(nf, 1);
      x.over_pos = pick(nf, 2);
      x.over_neg = pick(nf, 1);
      x.start_add = pick(nf, 2);
      x.start_del = pick(nf, 2);
    }
    auto t = CompiledTask::Create(b.Build(), {});
    ASSERT_TRUE(t.ok()) << t.status();
    const CompiledTask& ct = **t;
    for (int32_t state = 0; state < 30; ++state) {
      std::vector<uint64_t> facts((nf + 63) / 64 + 1, 0);
      for (FactId f = 0; f < nf; ++f) {
        if (std::uniform_int_distribution<int32_t>(0, 1)(rng))
          facts[f >> 6] |= uint64_t{1} << (f & 63);
      }
      for (ActionId a = 0; a < ct.num_actions(); ++a) {
        const bool want = ByDefinition(ct.snap(Op{OpKind::kStart, a}), facts);
        ASSERT_EQ(ct.StartConditionsHold(a, facts.data()), want)
            << "task " << task_index << " state " << state << " action " << a;
        (want ? applicable : refused)++;
      }
    }
  }
  EXPECT_GT(applicable, 1000);
  EXPECT_GT(refused, 1000);
}

}  // namespace
}  // namespace sextant::planner::pop
