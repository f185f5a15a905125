// Domains with real-valued durations plan with no flag (issue 15, part 1): the examples under
// examples/features/ (1/3, 20/7, 86/9, 0.5297, derived distance / speed and weight / power
// durations, and primes whose exact resolution would not fit) are solved, the plans validate,
// their IPC text reads back to the same ticks, and read as a validator such as VAL reads it
// (times as binary floating point, happenings merged within a tenth of the tolerance, durations
// compared within the tolerance, here 0.001) they have the same happenings and the PDDL durations.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/plan/plan_reader.h"
#include "planner/plan/validator.h"
#include "planner/pop/planner.h"
#include "planner/pop/schedule.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::LoadExample;
using testing::SolveChecked;

constexpr double kValTolerance = 0.001;

// One line of an IPC plan as a floating-point validator reads it.
struct FloatLine {
  double start = 0;
  std::string action;  // "(fill a)"
  double duration = 0;
};

std::vector<FloatLine> ReadAsFloats(const std::string& text) {
  std::vector<FloatLine> out;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    const std::string l(line);
    FloatLine f;
    char* end = nullptr;
    f.start = std::strtod(l.c_str(), &end);
    const size_t open = l.find('('), close = l.find(')'), bracket = l.find('[');
    EXPECT_NE(close, std::string::npos) << l;
    f.action = l.substr(open, close - open + 1);
    f.duration = std::strtod(l.c_str() + bracket + 1, nullptr);
    out.push_back(f);
  }
  return out;
}

// Checks the printed plan at the tolerance: each duration within it of the PDDL value, and the
// happenings a floating-point validator forms (times within tolerance / 10 of a happening's
// first merged into it, as VAL does) are exactly the plan's happenings in ticks.
void CheckAtValTolerance(const Task& task, const IpcPlan& plan, const std::string& text,
                         const std::function<double(const std::string&)>& pddl_duration) {
  const std::vector<FloatLine> lines = ReadAsFloats(text);
  ASSERT_EQ(lines.size(), plan.actions.size());
  struct Event {
    double at;
    Time tick;
    int id;
  };
  std::vector<Event> events;
  for (size_t i = 0; i < lines.size(); ++i) {
    const FloatLine& f = lines[i];
    const TimedAction& a = plan.actions[i];
    EXPECT_EQ(f.action, ActionToString(task.actions[a.action]));
    EXPECT_NEAR(f.duration, pddl_duration(f.action), kValTolerance / 1000) << f.action;
    // What the text says, against the exact tick: far below the tolerance.
    EXPECT_NEAR(f.start, static_cast<double>(a.start) / static_cast<double>(task.resolution), 1e-6);
    events.push_back({f.start, a.start, static_cast<int>(2 * i)});
    events.push_back({f.start + f.duration, a.start + a.duration, static_cast<int>(2 * i + 1)});
  }
  for (size_t k = 0; k < task.timed_literals.size(); ++k) {
    const Time t = task.timed_literals[k].time;
    events.push_back({static_cast<double>(t) / static_cast<double>(task.resolution), t,
                      static_cast<int>(2 * lines.size() + k)});
  }
  std::vector<Event> by_float = events;
  std::stable_sort(by_float.begin(), by_float.end(), [](const Event& a, const Event& b) { return a.at < b.at; });
  std::vector<std::vector<int>> float_groups;
  for (size_t i = 0; i < by_float.size();) {
    size_t j = i;
    std::vector<int> group;
    while (j < by_float.size() && !(by_float[j].at > by_float[i].at + kValTolerance / 10)) group.push_back(by_float[j++].id);
    std::sort(group.begin(), group.end());
    float_groups.push_back(group);
    i = j;
  }
  std::map<Time, std::vector<int>> by_tick;
  for (const Event& e : events) by_tick[e.tick].push_back(e.id);
  std::vector<std::vector<int>> tick_groups;
  for (auto& [tick, ids] : by_tick) {
    std::sort(ids.begin(), ids.end());
    tick_groups.push_back(ids);
  }
  EXPECT_EQ(float_groups, tick_groups) << text;
}

// Plans, validates, writes, reads back and checks at the tolerance.
void PlanAndCheck(const std::string& dir, const std::string& problem, Time resolution,
                  const std::function<double(const std::string&)>& pddl_duration) {
  std::shared_ptr<const Task> task = LoadExample(dir, problem);
  ASSERT_NE(task, nullptr);
  EXPECT_EQ(task->resolution, resolution);
  EXPECT_EQ(task->epsilon, resolution / 1000);
  SolveResult r = SolveChecked(task);  // validated there too
  ASSERT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  const IpcPlan plan = ToIpcPlan(r.plan);
  const std::string text = FormatIpcPlan(r.plan);
  absl::StatusOr<IpcPlan> back = ReadPlan(*task, text, "plan");
  ASSERT_TRUE(back.ok()) << back.status() << "\n" << text;
  EXPECT_EQ(*back, plan) << text;
  absl::StatusOr<ValidationReport> report = ValidatePlan(*task, *back);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_TRUE(report->valid) << report->message << "\n" << text;
  CheckAtValTolerance(*task, plan, text, pddl_duration);
}

double RationalExampleDuration(const std::string& action) {
  static const std::map<std::string, double> fills = {
      {"(fill a)", 20.0 / 7}, {"(fill b)", 86.0 / 9}, {"(fill c)", 0.5297}, {"(fill d)", 1.0 / 3},
      {"(fill t7)", 10.0 / 7}, {"(fill t11)", 10.0 / 11}, {"(fill t13)", 10.0 / 13}, {"(fill t17)", 10.0 / 17},
      {"(fill t19)", 10.0 / 19}, {"(fill t23)", 10.0 / 23}, {"(fill t29)", 10.0 / 29}, {"(fill t31)", 10.0 / 31}};
  if (action.rfind("(check ", 0) == 0) return 1.0 / 3;
  auto it = fills.find(action);
  EXPECT_NE(it, fills.end()) << action;
  return it == fills.end() ? -1 : it->second;
}

TEST(RationalDurations, ThirdsSeventhsNinthsAndFineDecimalsPlanExactly) {
  PlanAndCheck("features/rational-durations", "p01.pddl", 630000, RationalExampleDuration);
}

TEST(RationalDurations, PrimesBeyondTheRangeAreRoundedAndStillValidateAtTheTolerance) {
  PlanAndCheck("features/rational-durations", "p02.pddl", 1'000'000, RationalExampleDuration);
}

TEST(RationalDurations, DepotsLikeDerivedDurations) {
  const std::map<std::string, double> distance = {{"depot0 depot1", 86}, {"depot1 depot0", 86},
                                                  {"depot0 distributor0", 41}, {"distributor0 depot0", 41},
                                                  {"depot1 distributor0", 50}, {"distributor0 depot1", 50}};
  const std::map<std::string, double> speed = {{"truck0", 9}, {"truck1", 7}};
  const std::map<std::string, double> weight = {{"crate0", 20}, {"crate1", 35}, {"crate2", 13}};
  const std::map<std::string, double> power = {{"hoist0", 7}, {"hoist1", 9}, {"hoist2", 3}};
  PlanAndCheck("features/depot-durations", "p01.pddl", 63000, [&](const std::string& action) {
    std::vector<std::string> w = absl::StrSplit(action.substr(1, action.size() - 2), ' ');
    if (w[0] == "drive") return distance.at(w[2] + " " + w[3]) / speed.at(w[1]);
    return weight.at(w[2]) / power.at(w[1]);  // load / unload ?h ?c ?t ?p
  });
}

}  // namespace
}  // namespace sextant::planner::pop
