// A mission whose durations are thirds of a time unit (issue 15, part 1): the front end picks
// 3000 ticks per unit, and sextantd's Mission accepts it, plans it, dispatches it and runs it to
// completion with every end reported at its true time (in nanoseconds, as a vehicle does: a tick
// is 333,333.33 ns, not a whole number of them); the exported IPC plan reads back exactly.

#include <map>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "planner/plan/plan_reader.h"
#include "planner/pddl/load.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

using ::testing::HasSubstr;

constexpr char kThirdsDomain[] = R"(
(define (domain thirds)
  (:requirements :strips :typing :durative-actions)
  (:types site)
  (:predicates (at ?s - site) (road ?a ?b - site) (sampled ?s - site))
  (:durative-action go
    :parameters (?a ?b - site)
    :duration (= ?duration (/ 1 3))
    :condition (and (at start (at ?a)) (over all (road ?a ?b)))
    :effect (and (at start (not (at ?a))) (at end (at ?b))))
  (:durative-action sample
    :parameters (?s - site)
    :duration (= ?duration (/ 2 3))
    :condition (over all (at ?s))
    :effect (at end (sampled ?s))))
)";

constexpr char kThirdsProblem[] = R"(
(define (problem thirds-1)
  (:domain thirds)
  (:objects base s1 s2 - site)
  (:init (at base) (road base s1) (road s1 s2) (road s2 base))
  (:goal (and (sampled s1) (sampled s2) (at base))))
)";

v1::CreateMissionRequest ThirdsMission() {
  v1::CreateMissionRequest r;
  r.set_domain_pddl(kThirdsDomain);
  r.set_problem_pddl(kThirdsProblem);
  r.set_domain_name("thirds.pddl");
  r.set_problem_name("thirds-1.pddl");
  v1::MissionConfig& c = *r.mutable_config();
  c.mutable_clock()->set_mode(v1::SIMULATED);
  c.set_default_goal_policy(v1::EARLIEST_START);
  *c.mutable_tick_period() = Nanos(1'000'000'000 / 30);  // 100 ticks: a thirtieth of a second
  return r;
}

TEST(RationalMission, ThirdsOfASecondRunToCompletion) {
  absl::StatusOr<std::unique_ptr<TestMission>> made = MakeMission(ThirdsMission());
  ASSERT_TRUE(made.ok()) << made.status();
  TestMission& m = **made;
  v1::MissionInfo info;
  m->FillInfo(&info);
  EXPECT_EQ(Ns(info.time_resolution()), 333'333);  // one tick of 3000 per second, to the ns
  EXPECT_EQ(m->tick_period(), 100);

  std::multimap<int64_t, int> running;  // end (ns) -> step
  size_t seen = 0;
  int dispatched = 0;
  int refused = 0;
  std::string log;
  while (m->running() && m->now() < 60 * 3000) {
    for (; seen < m.events.size(); ++seen) {
      const v1::MissionEvent& e = m.events[seen];
      if (e.has_observation() && !e.observation().ok()) {
        ++refused;
        log += e.observation().error() + "\n";
      }
      if (!e.has_decision()) continue;
      const v1::DispatchDecision& d = e.decision();
      if (d.action() != v1::DISPATCH || d.happening() != v1::START || !d.has_min_duration()) continue;
      ++dispatched;
      log += d.label() + " at " + std::to_string(Ns(d.at())) + " ns for " + std::to_string(Ns(d.min_duration())) +
             " ns\n";
      running.emplace(Ns(d.at()) + Ns(d.min_duration()), d.step());
    }
    const int64_t next = m->next_tick_time();  // ticks
    const int64_t next_ns = next * 1'000'000'000 / 3000;
    v1::ReportObservationRequest report;
    for (auto it = running.begin(); it != running.end() && it->first < next_ns;) {
      v1::Observation* o = report.add_observations();
      o->set_kind(v1::OBSERVED_ENDED);
      o->set_step(it->second);
      *o->mutable_at() = Nanos(it->first);
      it = running.erase(it);
    }
    if (report.observations_size() > 0) {
      absl::StatusOr<int> n = m->Observe(report);
      EXPECT_TRUE(n.ok()) << n.status();
    }
    m->AdvanceTo(next);
  }
  EXPECT_FALSE(m->running()) << log;
  EXPECT_EQ(refused, 0) << log;
  EXPECT_EQ(dispatched, 5) << log;  // go, sample, go, sample, go
  v1::ListGoalsResponse goals;
  m->ListGoals(&goals);
  ASSERT_EQ(goals.goals_size(), 3) << log;
  for (const v1::GoalInfo& g : goals.goals()) EXPECT_EQ(g.status(), v1::ACHIEVED) << g.literal() << ": " << log;

  // The plan as executed, in IPC text: thirds printed to 6 decimals, read back to the ticks.
  const std::string ipc = m->ExportIpcPlan();
  EXPECT_THAT(ipc, HasSubstr("[0.333333]"));
  EXPECT_THAT(ipc, HasSubstr("[0.666667]"));
  absl::StatusOr<planner::Task> task =
      planner::pddl::LoadTask(kThirdsDomain, "thirds.pddl", kThirdsProblem, "thirds-1.pddl");
  ASSERT_TRUE(task.ok()) << task.status();
  EXPECT_EQ(task->resolution, 3000);
  absl::StatusOr<planner::IpcPlan> read = planner::ReadPlan(*task, ipc, "export");
  ASSERT_TRUE(read.ok()) << read.status() << "\n" << ipc;
  ASSERT_EQ(read->actions.size(), 5u) << ipc;
  for (const planner::TimedAction& a : read->actions) {
    EXPECT_EQ(a.duration, task->actions[a.action].min_duration) << ipc;
  }
}

}  // namespace
}  // namespace sextant::server::hostile
