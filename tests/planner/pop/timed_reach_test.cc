// Deadline-aware reachability (planner/pop/timed_reach.h) as the search uses it: states from
// which a goal can no longer be reached in time are pruned where the deadline is lost, a task
// no schedule can meet is refused at once, and a window that reopens later is not mistaken for
// a lost one.

#include <memory>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "planner/pop/compiled_task.h"
#include "planner/pop/path_context.h"
#include "planner/pop/planner.h"
#include "planner/pop/timed_reach.h"
#include "tests/planner/pop/task_builder.h"
#include "tests/planner/pop/test_util.h"

namespace sextant::planner::pop {
namespace {

using testing::FindStep;
using testing::LoadExample;
using testing::SolveChecked;
using testing::TaskBuilder;

// A courier at the depot: one road to the office (12 ticks) that the relaxed plan prefers
// (one happening fewer), and a detour through the market (2 + 2). The office takes a parcel
// during a 3-tick stay while it is open, from `opens` until `closes` (timed literals).
std::shared_ptr<const Task> CourierTask(Time opens, Time closes) {
  TaskBuilder b;
  const FactId depot = b.Fact("at-depot"), market = b.Fact("at-market");
  const FactId office = b.Fact("at-office"), open = b.Fact("office-open");
  const FactId delivered = b.Fact("delivered");
  b.Init(depot);
  b.Til(opens, open, true);
  b.Til(closes, open, false);
  b.Transit("road-depot-office", 12, depot, office);
  b.Transit("road-depot-market", 2, depot, market);
  b.Transit("road-market-office", 2, market, office);
  GroundAction& hand = b.Action("hand-over", 3);
  hand.start_pos = {office};
  hand.over_pos = {open};
  hand.end_add = {delivered};
  b.Goal(delivered);
  return b.Build();
}

TEST(TimedReachTest, TheLongRoadIsPrunedWhereTheDeadlineIsLost) {
  SolveOptions options;
  options.search.improve_expansions = 0;
  SolveResult r = SolveChecked(CourierTask(1, 10), options);
  ASSERT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  EXPECT_GE(FindStep(r.plan, "(road-depot-market"), 0);
  EXPECT_EQ(FindStep(r.plan, "(road-depot-office"), -1);
  // Starting the long road already makes the office unreachable before it closes: pruned
  // there, so the merging search never dropped the detour's state as a duplicate of it.
  EXPECT_GT(r.stats.too_late, 0);
  EXPECT_EQ(r.stats.complete_expanded, 0);

  // Without it, the long road reaches "at the office, open" first and too late, the detour's
  // same state is merged away, and only the search without merging finds the plan.
  options.search.timed_reachability = false;
  // Without compressed actions (search.h) too: they plan skywatch p16 blind to deadlines.
  options.search.compress_actions = false;
  SolveResult blind = SolveChecked(CourierTask(1, 10), options);
  ASSERT_EQ(blind.outcome, Outcome::kSolved) << blind.reason;
  EXPECT_EQ(blind.stats.too_late, 0);
  EXPECT_GT(blind.stats.complete_expanded, 0);
}

TEST(TimedReachTest, ADeadlineNoScheduleMeetsIsRefusedBeforeSearching) {
  // The detour reaches the office at 4 and the hand-over ends at 7 at the earliest: an office
  // closing at 6 is out of reach even ignoring everything but time.
  SolveResult r = SolveChecked(CourierTask(1, 6));
  EXPECT_EQ(r.outcome, Outcome::kUnsolvable);
  EXPECT_EQ(r.stats.expanded, 0);
  EXPECT_NE(r.reason.find("goal (delivered) cannot be reached before its deadline"),
            std::string::npos)
      << r.reason;
}

TEST(TimedReachTest, AGoalWindowThatClosesTooEarlyIsRefusedByName) {
  // The office opens at 5 (until 30): the hand-over ends at 8 at the earliest, so a goal to
  // have delivered by 6 is out of reach.
  std::shared_ptr<const Task> courier = CourierTask(5, 30);
  Task task = *courier;
  const FactId delivered = task.goal_pos[0];
  task.goal_pos.clear();
  SolveOptions options;
  options.window_goals.push_back(
      {"delivered-early", delivered, true, TimeWindow{0, 6, 0}, Policy::kNone, 0});
  SolveResult r = SolveChecked(std::make_shared<const Task>(task), options);
  EXPECT_EQ(r.outcome, Outcome::kUnsolvable);
  EXPECT_EQ(r.stats.expanded, 0);
  EXPECT_NE(r.reason.find("delivered-early cannot be reached inside its window"),
            std::string::npos)
      << r.reason;
  // By 12 it can (the hand-over follows the opening and the road by an epsilon each).
  options.window_goals[0].window.latest = 12;
  EXPECT_EQ(SolveChecked(std::make_shared<const Task>(task), options).outcome, Outcome::kSolved);
}

TEST(TimedReachTest, AWindowThatReopensLaterIsNotALostOne) {
  // The office opens twice: [1, 4), too short for a 3-tick hand-over after the 2 + 2 detour,
  // and [20, 30). The plan waits for the second opening.
  std::shared_ptr<const Task> courier = CourierTask(1, 4);
  Task task = *courier;
  const FactId open = task.timed_literals[0].fact;
  task.timed_literals.push_back({20, open, true});
  task.timed_literals.push_back({30, open, false});
  SolveResult r = SolveChecked(std::make_shared<const Task>(task));
  ASSERT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  const StepId hand = FindStep(r.plan, "(hand-over");
  ASSERT_GE(hand, 0);
  EXPECT_GE(r.plan.stn.lb(r.plan.steps[hand].start), 20);
}

// A coverage instance (bench/planner/coverage/`domain`) is planned within `expansions` with
// the deadline test, some state pruned as too late, and not without the test.
void ExpectPlannedOnlyWithTheTest(const std::string& domain, const std::string& problem,
                                  int64_t expansions) {
  std::shared_ptr<const Task> task = LoadExample("../bench/planner/coverage/" + domain, problem);
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.max_expansions = expansions;
  options.search.improve_expansions = 0;
  SolveResult r = SolveChecked(task, options);
  EXPECT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  EXPECT_GT(r.stats.too_late, 0);

  options.search.timed_reachability = false;
  // Without compressed actions (search.h) too: they plan skywatch p16 blind to deadlines.
  options.search.compress_actions = false;
  SolveResult blind = SolveChecked(task, options);
  EXPECT_EQ(blind.outcome, Outcome::kBudgetExhausted) << blind.reason;
}

// Sixteen targets of two satellites, each visible in its own window: the relaxed plan counts
// the same happenings whichever target a satellite turns to, so without the deadlines the
// search sends satellites to targets that open late and misses the early ones (newest-first
// ties alone did not plan it in 30 s; with the oldest-first alternation it takes 8,411
// expansions). With them it plans in about 5,100 (2,100 before issue 25: an image needs its
// target visible over all only, so it may end as the window closes, and the deadline test,
// exact now, prunes fewer states).
TEST(TimedReachTest, TargetsInTimeWindowsAreServedInTime) {
  ExpectPlannedOnlyWithTheTest("skywatch", "p16.pddl", 6000);
}

// Deliveries each before its own deadline, a timed literal that only closes (trucks with
// timed literals; bench/planner/coverage/courier, issue 25 section 4): one truck, four
// packages. The relaxed plan counts the same happenings whichever package comes first, so
// without the deadlines the search fills with states reached too late and merges away the
// timely ones (no plan in 30 s: the merging search is exhausted without a proof and the
// search without merging runs out). The test runs on such tasks: several deadline facts.
TEST(TimedReachTest, DeliveriesBeforeTheirDeadlinesAreOrderedInTime) {
  ExpectPlannedOnlyWithTheTest("courier", "p02.pddl", 20000);
}

// The same deadlines compiled into actions (bench/planner/coverage/courier-compiled, the IPC's
// "compiled" variants): no timed literal, but a clock of tick actions inside a day envelope one
// unit longer, each tick's end taking away the deliveries due then (planner/pop/envelope.h).
// Before, the pass knew only timed literals and stayed off: the merging search was exhausted
// without a proof after some 60,000 expansions and the search without merging ran out (the
// same with the pass off, below). With the ticks' latest ends as deadlines it planned in
// about 700; with the trucks' token bounds too, in 48.
TEST(TimedReachTest, DeadlinesCompiledIntoAClockAreOrderedInTime) {
  ExpectPlannedOnlyWithTheTest("courier-compiled", "p02.pddl", 20000);
}

// Six packages of two trucks, each before its tick's end (courier-compiled p04): the timed
// pass let a truck that had driven off to load a package unload it where it had been (its
// place there was never deleted), so a delivery out of reach looked in time and the search
// spent 109,554 expansions on such states. With the truck's place a token (token_groups.h:
// the unload comes no sooner than the drive from the load's place after the load) it plans
// after 74.
TEST(TimedReachTest, ATruckDrivesBeforeItUnloadsWhatItLoadedElsewhere) {
  std::shared_ptr<const Task> task =
      LoadExample("../bench/planner/coverage/courier-compiled", "p04.pddl");
  ASSERT_NE(task, nullptr);
  SolveOptions options;
  options.search.max_expansions = 1000;
  options.search.improve_expansions = 0;
  SolveResult r = SolveChecked(task, options);
  EXPECT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  options.search.token_bounds = false;
  EXPECT_EQ(SolveChecked(task, options).outcome, Outcome::kBudgetExhausted);
}

// A truck at b, a parcel waiting at a for b (roads of 5 each way, load and unload 1 each),
// the unload while the office is open (from 1 until `closes`, over all): drive to a (0-5),
// load (5-6), drive back (6-11), unload (11-12). Ignoring deletes the truck is still at b
// once it has loaded at a, and the unload could end at 7.
std::shared_ptr<const Task> TruckTask(Time closes) {
  TaskBuilder b;
  const FactId at_a = b.Fact("at-a"), at_b = b.Fact("at-b"), waiting = b.Fact("waiting");
  const FactId in = b.Fact("in"), done = b.Fact("done"), open = b.Fact("open");
  b.Transit("drive-a-b", 5, at_a, at_b);
  b.Transit("drive-b-a", 5, at_b, at_a);
  GroundAction& load = b.Action("load", 1);
  load.start_pos = {waiting};
  load.start_del = {waiting};
  load.over_pos = {at_a};
  load.end_add = {in};
  GroundAction& unload = b.Action("unload", 1);
  unload.start_pos = {in};
  unload.start_del = {in};
  unload.over_pos = {at_b, open};
  unload.end_add = {done};
  b.Init(at_b);
  b.Init(waiting);
  b.Til(1, open, true);
  b.Til(closes, open, false);
  b.Goal(done);
  return b.Build();
}

TEST(TimedReachTest, ATruckIsInOnePlaceAtATime) {
  for (bool tokens : {true, false}) {
    absl::StatusOr<std::shared_ptr<const CompiledTask>> compiled =
        CompiledTask::Create(TruckTask(10), {});
    ASSERT_TRUE(compiled.ok()) << compiled.status();
    TimedReach reach(compiled->get(), tokens);
    ASSERT_TRUE(reach.enabled());
    PathContext context(compiled->get());
    std::vector<uint64_t> facts(1, 0);
    for (FactId f : compiled->get()->task().init) facts[0] |= uint64_t{1} << f;
    EXPECT_EQ(reach.Reachable(facts.data(), {}, 0, context), !tokens);
  }
  // Refused by one pass of the timed relaxation, the truck's bound a condition of the unload
  // within it (session 15 ran a first pass without the bounds, then a second with them,
  // where a bound delayed anything: courier p05's first plan took 8.9 s of CPU, not 6.0).
  {
    absl::StatusOr<std::shared_ptr<const CompiledTask>> compiled =
        CompiledTask::Create(TruckTask(10), {});
    ASSERT_TRUE(compiled.ok()) << compiled.status();
    TimedReach reach(compiled->get());
    PathContext context(compiled->get());
    std::vector<uint64_t> facts(1, 0);
    for (FactId f : compiled->get()->task().init) facts[0] |= uint64_t{1} << f;
    EXPECT_FALSE(reach.Reachable(facts.data(), {}, 0, context));
    EXPECT_EQ(reach.passes(), 1);
  }
  // Refused before searching when the office closes at 10; planned, to the tick, at 12 (the
  // drives and the load may share their instants: over-all conditions).
  SolveResult r = SolveChecked(TruckTask(10));
  EXPECT_EQ(r.outcome, Outcome::kUnsolvable);
  EXPECT_EQ(r.stats.expanded, 0);
  SolveResult in_time = SolveChecked(TruckTask(12));
  ASSERT_EQ(in_time.outcome, Outcome::kSolved) << in_time.reason;
  const StepId unload = FindStep(in_time.plan, "(unload");
  ASSERT_GE(unload, 0);
  EXPECT_EQ(in_time.plan.stn.lb(in_time.plan.steps[unload].end), 12);
}

// A day that can only start once the crew is ready (60): the ticks' deadlines count from the
// day's start s, not from 0. Two deliveries (3 each, b's after a's), each before its tick's
// end (40 and then 50, in a day of 100): a's before s + 50, b's before s + 100. As absolute
// times the bounds would put a's before 50, b's before 100, which no plan meets once the day
// starts late: every state after the day's start would be pruned, the task called
// unsolvable.
std::shared_ptr<const Task> LateDayTask() {
  TaskBuilder b;
  const FactId dawn = b.Fact("dawn"), ready = b.Fact("ready"), clock = b.Fact("clock-on");
  const FactId now0 = b.Fact("now0"), now1 = b.Fact("now1"), now2 = b.Fact("now2");
  const FactId due_a = b.Fact("due-a"), due_b = b.Fact("due-b");
  const FactId got_a = b.Fact("got-a"), got_b = b.Fact("got-b");
  GroundAction& prep = b.Action("prepare", 60);
  prep.end_add = {ready};
  GroundAction& day = b.Action("day", 100);
  day.start_pos = {dawn, ready};
  day.start_del = {dawn};
  day.start_add = {clock};
  day.end_del = {clock};
  const struct {
    const char* name;
    Time length;
    FactId from, to, due;
  } ticks[] = {{"tick1", 40, now0, now1, due_a}, {"tick2", 50, now1, now2, due_b}};
  for (const auto& t : ticks) {
    GroundAction& a = b.Action(t.name, t.length);
    a.start_pos = {t.from};
    a.start_del = {t.from};
    a.over_pos = {clock};
    a.end_add = {t.to};
    a.end_del = {t.due};
  }
  // Each delivery needs the day (after the crew is ready) and its deadline fact at its end;
  // b's comes after a's.
  GroundAction& serve_a = b.Action("serve-a", 3);
  serve_a.start_pos = {clock};
  serve_a.end_pos = {due_a};
  serve_a.end_add = {got_a};
  GroundAction& serve_b = b.Action("serve-b", 3);
  serve_b.start_pos = {clock, got_a};
  serve_b.end_pos = {due_b};
  serve_b.end_add = {got_b};
  for (FactId f : {dawn, now0, due_a, due_b}) b.Init(f);
  for (FactId f : {now2, got_a, got_b}) b.Goal(f);
  return b.Build();
}

TEST(TimedReachTest, CompiledDeadlinesCountFromTheEnvelopesStart) {
  absl::StatusOr<std::shared_ptr<const CompiledTask>> compiled =
      CompiledTask::Create(LateDayTask(), {});
  ASSERT_TRUE(compiled.ok()) << compiled.status();
  EXPECT_TRUE(TimedReach(compiled->get()).enabled());
  SolveResult r = SolveChecked(LateDayTask());
  ASSERT_EQ(r.outcome, Outcome::kSolved) << r.reason;
  const StepId day = FindStep(r.plan, "(day"), serve_b = FindStep(r.plan, "(serve-b");
  ASSERT_GE(day, 0);
  ASSERT_GE(serve_b, 0);
  const Time start = r.plan.stn.lb(r.plan.steps[day].start);
  EXPECT_GE(start, 60);
  EXPECT_LT(r.plan.stn.lb(r.plan.steps[serve_b].end), start + 100);
}

// CourierTask with the office open from the start until 10, and the parcel then signed off
// at the counter while it is open (until 40, when `counter_closes`; else the office's close
// is a mission horizon alone): one road to the office (12 ticks, action 0) and a detour
// through the market (2 + 2, actions 1 and 2).
std::shared_ptr<const Task> OfficeTask(bool counter_closes) {
  Task task = *CourierTask(/*opens=*/1, /*closes=*/10);
  const FactId open = task.timed_literals[0].fact;
  task.timed_literals.erase(task.timed_literals.begin());  // open from the start
  const FactId counter = static_cast<FactId>(task.facts.size()), signed_off = counter + 1;
  task.facts.push_back({"counter-open", {}});
  task.facts.push_back({"signed-off", {}});
  task.init.push_back(open);
  task.init.push_back(counter);
  if (counter_closes) task.timed_literals.push_back({40, counter, false});
  GroundAction sign;
  sign.schema = "sign-off";
  sign.min_duration = sign.max_duration = 2;
  sign.start_pos = {task.actions[3].start_pos[0], task.goal_pos[0]};  // at the office, delivered
  sign.over_pos = {counter};
  sign.end_add = {signed_off};
  task.actions.push_back(sign);
  task.goal_pos = {signed_off};
  return std::make_shared<const Task>(task);
}

FactId FactNamed(const Task& task, const std::string& name) {
  for (FactId f = 0; f < static_cast<FactId>(task.facts.size()); ++f) {
    if (task.facts[f].predicate == name) return f;
  }
  return -1;
}

// One deadline alone (a mission horizon: the AUV's (mission-open)) is pruned where it binds
// (PathContext::BoundByComingTils) and the test stays off: on long missions it cost three
// times the search and pruned nothing. Two deliveries with their own deadlines turn it on.
TEST(TimedReachTest, RunsWithTwoDeadlinesNotWithOneHorizon) {
  auto enabled = [](std::shared_ptr<const Task> task) {
    absl::StatusOr<std::shared_ptr<const CompiledTask>> compiled = CompiledTask::Create(task, {});
    EXPECT_TRUE(compiled.ok()) << compiled.status();
    return TimedReach(compiled->get()).enabled();
  };
  EXPECT_FALSE(enabled(OfficeTask(/*counter_closes=*/false)));
  EXPECT_TRUE(enabled(OfficeTask(/*counter_closes=*/true)));
}

// With deadlines alone the search's helpful actions come from the timed pass: its relaxed
// plan reaches the office by the 2 + 2 detour, before the office closes at 10, not by the
// 12-tick road a plan blind to time takes (one happening fewer). So the detour's first leg is
// helpful and the long road is not.
TEST(TimedReachTest, HelpfulActionsComeFromAchieversThatMeetTheDeadline) {
  absl::StatusOr<std::shared_ptr<const CompiledTask>> compiled =
      CompiledTask::Create(OfficeTask(/*counter_closes=*/true), {});
  ASSERT_TRUE(compiled.ok()) << compiled.status();
  TimedReach reach(compiled->get());
  ASSERT_TRUE(reach.deadlines_only());
  PathContext context(compiled->get());
  std::vector<uint64_t> facts(1, 0);
  for (const char* name : {"at-depot", "office-open", "counter-open"}) {
    const FactId f = FactNamed(compiled->get()->task(), name);
    ASSERT_GE(f, 0) << name;
    facts[0] |= uint64_t{1} << f;
  }
  std::vector<int32_t> helpful;
  ASSERT_TRUE(reach.Reachable(facts.data(), {}, 0, context, nullptr, nullptr, &helpful));
  EXPECT_EQ(helpful, std::vector<int32_t>{1});  // the start of road-depot-market
}

}  // namespace
}  // namespace sextant::planner::pop
