// Every mission ends (issue 26, section 0): without contingent durations, a vehicle that
// reports an end late, at its true time, past the latest start of a step that must follow it,
// leaves a dispatch the network no longer allows. That must repair the plan (drop or fail what
// can no longer be met, keep the safety goals, send the vehicle home), never leave the mission
// EXECUTING for ever. For a late end at every step of the demo mission (and at several
// lateness), the mission reaches COMPLETED or FAILED by its close plus one round.

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/hostile/fixture.h"
#include "tests/support/proto_time.h"

namespace sextant::server::hostile {
namespace {

constexpr int64_t kMinute = 1000;  // STN units per mission minute
constexpr int64_t kClose = 720 * kMinute;  // 20:00: the mission-open literal goes false

struct LateRun {
  bool ended = false;       // COMPLETED or FAILED (not running any more)
  int64_t ended_at = -1;    // mission time of the round it ended in
  int late_steps = 0;       // how many starts the lateness hit (0: the step never ran)
  std::map<std::string, int> goals;  // literal -> v1::GoalStatus at the end
  std::map<std::string, std::string> reasons;  // literal -> its reason at the end
  int refused = 0;          // error events (a dispatch the network refused, an observation)
  int64_t last_report = 0;  // the round the vehicle's last report arrived in
  std::string log;
};

// Runs the demo as sextant-vehicle-sim does (each start at its dispatch's `at`, each end
// reported at its true time before the tick that follows it), every step at its nominal
// duration except the `nth` start dispatched (0-based), which takes `late` longer. "sample
// Vent1" is added at 11:30 as in the demo. Stops at 23:00 at the latest.
// `report_delay`: that step's end is reported that much after it happened (stamped with its
// true time), instead of taking longer.
LateRun RunLate(const v1::CreateMissionRequest& request, int nth, int64_t late,
               int64_t report_delay = 0, uint64_t seed = 0, bool add_vent1 = true) {
  LateRun out;
  absl::StatusOr<std::unique_ptr<TestMission>> made = MakeMission(request);
  EXPECT_TRUE(made.ok()) << made.status();
  if (!made.ok()) return out;
  TestMission& m = **made;
  std::mt19937_64 rng(seed);
  std::multimap<int64_t, int> running;  // end time -> step
  std::map<int, int64_t> delayed;       // step -> delay of its report
  int64_t last_report = 0;
  size_t seen = 0;
  auto note = [&out](const v1::MissionEvent& e) {
    if (e.has_observation() && !e.observation().ok()) {
      out.log += "refused: " + e.observation().error() + "\n";
      ++out.refused;
    }
    if (e.has_plan_changed()) out.log += "plan: " + e.plan_changed().cause() + "\n";
    if (e.has_state()) out.log += "state: " + e.state().reason() + "\n";
  };
  int starts = 0;
  bool goal_added = false;
  while (m->running() && m->now() <= 1440 * kMinute) {
    for (; seen < m.events.size(); ++seen) {
      const v1::MissionEvent& e = m.events[seen];
      note(e);
      if (!e.has_decision()) continue;
      const v1::DispatchDecision& d = e.decision();
      if (d.action() != v1::DISPATCH || d.happening() != v1::START || !d.has_min_duration()) continue;
      int64_t dur = Ms(d.min_duration());
      if (seed != 0) dur = dur * std::uniform_int_distribution<int64_t>(90, 110)(rng) / 100;
      if (starts++ == nth) {
        dur += late;
        if (report_delay > 0) delayed[d.step()] = report_delay;
        ++out.late_steps;
        out.log += "late: " + d.label() + "\n";
      }
      running.emplace(Ms(d.at()) + dur, d.step());
    }
    const int64_t next = m->next_tick_time();
    std::vector<std::pair<int, google::protobuf::Duration>> due;
    for (auto it = running.begin(); it != running.end() && it->first < next;) {
      if (auto dl = delayed.find(it->second);
          dl != delayed.end() && it->first + dl->second >= next) {
        ++it;  // not reported yet
        continue;
      }
      last_report = m->now();
      due.emplace_back(it->second, Ms(it->first));
      it = running.erase(it);
    }
    ReportEnds(m, due);
    if (add_vent1 && !goal_added && next > 210 * kMinute) {  // 11:30
      goal_added = true;
      v1::AddGoalRequest g;
      g.set_literal("(sampled vent1)");
      g.set_policy(v1::EARLIEST_START);
      v1::AddGoalResponse resp;
      (void)m->AddGoal(g, &resp);
    }
    m->AdvanceTo(next);
  }
  out.ended = !m->running();
  for (; seen < m.events.size(); ++seen) note(m.events[seen]);  // what the last round said

  out.last_report = last_report;
  out.ended_at = m->now();
  v1::ListGoalsResponse goals;
  m->ListGoals(&goals);
  for (const v1::GoalInfo& g : goals.goals()) {
    out.goals[g.literal()] = g.status();
    out.reasons[g.literal()] = g.reason();
    out.log += g.literal() + ": " + v1::GoalStatus_Name(g.status()) + " " + g.reason() + "\n";
  }
  return out;
}

// The mission has ended by the close plus one round, or by the round after the vehicle's last
// report when that came later (the vehicle home at 19:58 but saying so at 20:28: the mission
// learns it then).
void ExpectEnded(const LateRun& r, const std::string& what, int64_t close = kClose) {
  EXPECT_TRUE(r.ended) << what;
  // (last_report is the round before the one that applies it: that round, plus one.)
  EXPECT_LE(r.ended_at, std::max(close + kMinute, r.last_report + 2 * kMinute)) << what;
  // The vehicle always comes home (the safety goal is kept, late if it must be), and no
  // dispatch is refused: the plan is repaired the round the network stops allowing it. Home
  // after the mission closed is not achieved: FAILED, saying when it got there.
  const int home = r.goals.at("(at auv1 surface)");
  EXPECT_TRUE(home == v1::ACHIEVED ||
              (home == v1::FAILED &&
               r.reasons.at("(at auv1 surface)").find("reached only at") != std::string::npos))
      << what;
  EXPECT_EQ(r.refused, 0) << what;
}

TEST(LateEnd, TheDemoMissionEndsWhateverStepEndsLate) {
  for (const int64_t late : {2 * kMinute, 5 * kMinute, 30 * kMinute, 120 * kMinute}) {
    for (int nth = 0;; ++nth) {
      const LateRun r = RunLate(Experiment12h(/*contingent=*/false), nth, late);
      if (r.late_steps == 0) break;  // past the last step
      ExpectEnded(r, "step " + std::to_string(nth) + " late by " +
                         std::to_string(late / kMinute) + " min\n" + r.log);
    }
  }
}

TEST(LateEnd, TheDemoMissionEndsWhateverEndIsReportedLate) {
  // The end on time, its report late (stamped with its true time): by then the next step's
  // latest start may have passed.
  for (const int64_t delay : {2 * kMinute, 5 * kMinute, 30 * kMinute}) {
    for (int nth = 0;; ++nth) {
      const LateRun r = RunLate(Experiment12h(/*contingent=*/false), nth, 0, delay);
      if (r.late_steps == 0) break;
      ExpectEnded(r, "step " + std::to_string(nth) + " reported " +
                         std::to_string(delay / kMinute) + " min late\n" + r.log);
    }
  }
}

// A random mission of the AUV domain: the surface and a chain of 2-4 vents (transits of
// 20-70 min, samples of 5-20), samples of some of them (proactive), maybe a rendezvous at the
// surface in a 20-minute window, and back at the surface (deferred, safety) before the
// mission closes at `*close` (nominal durations leave 20-60% slack).
v1::CreateMissionRequest RandomMission(uint64_t seed, int64_t* close) {
  std::mt19937_64 rng(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int vents = pick(2, 4);
  std::string objects = "auv1 - auv surface - location", init = "(at auv1 surface) (mission-open)";
  std::string goals = "(at auv1 surface)";
  std::vector<std::string> goal_vents;
  int total = 0;  // the nominal round trip to the last goal vent, with its samples
  std::string prev = "surface";
  std::vector<int> legs;
  for (int i = 1; i <= vents; ++i) {
    const std::string v = "v" + std::to_string(i);
    objects += " " + v + " - vent";
    const int leg = pick(20, 70), sample = pick(5, 20);
    legs.push_back(leg);
    init += " (connected " + prev + " " + v + ") (connected " + v + " " + prev + ")";
    init += " (= (transit " + prev + " " + v + ") " + std::to_string(leg) + ")";
    init += " (= (transit " + v + " " + prev + ") " + std::to_string(leg) + ")";
    init += " (= (sample-time " + v + ") " + std::to_string(sample) + ")";
    if (pick(0, 2) > 0 || i == vents) {
      goals += " (sampled " + v + ")";
      total = 0;
      for (int l : legs) total += 2 * l;
      total += sample;  // (roughly: the other samples are counted below)
      goal_vents.push_back(v);
    }
    prev = v;
  }
  total += 20 * static_cast<int>(goal_vents.size());
  const int horizon = total * pick(120, 160) / 100;
  init += " (at " + std::to_string(horizon) + " (not (mission-open)))";
  init += " (= (rendezvous-time) 10) (= (recover-time) 1)";
  if (pick(0, 1) == 1) {  // a rendezvous at the surface, before the dive or on the way back
    const int open = pick(0, 1) == 0 ? 0 : horizon - 40;
    if (open > 0) init += " (at " + std::to_string(open) + " (rendezvous-window surface))";
    else init += " (rendezvous-window surface)";
    init += " (at " + std::to_string(open + 20) + " (not (rendezvous-window surface)))";
    goals += " (met-ship auv1)";
  }
  v1::CreateMissionRequest r = Experiment12h(/*contingent=*/false);
  v1::MissionConfig& c = *r.mutable_config();
  c.clear_goal_policies();
  for (const std::string& v : goal_vents) {
    v1::GoalPolicy* p = c.add_goal_policies();
    p->set_literal("(sampled " + v + ")");
    p->set_policy(v1::EARLIEST_START);
  }
  v1::GoalPolicy* home = c.add_goal_policies();
  home->set_literal("(at auv1 surface)");
  home->set_policy(v1::LATEST_START);
  home->set_safety(true);
  r.set_problem_pddl("(define (problem random) (:domain auv) (:objects " + objects +
                     ") (:init " + init + ") (:goal (and " + goals + ")))");
  *close = horizon * kMinute;
  return r;
}

TEST(LateEnd, RandomMissionsEndWhateverStepIsLate) {
  int missions = 0, runs = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    int64_t close = 0;
    const v1::CreateMissionRequest request = RandomMission(seed, &close);
    if (absl::StatusOr<std::unique_ptr<TestMission>> probe = MakeMission(request); !probe.ok()) {
      std::cerr << "seed " << seed << ": " << probe.status() << "\n";
      continue;  // no plan at all: nothing to execute
    }
    ++missions;
    std::mt19937_64 rng(seed);
    for (int run = 0;; ++run) {
      // Each step twice: once late, once reported late, by 2, 10 or 45 minutes.
      const int nth = run / 2;
      const bool reported_late = run % 2 == 1;
      const int64_t amount = std::vector<int64_t>{2, 10, 45}[rng() % 3] * kMinute;
      const LateRun r = RunLate(request, nth, reported_late ? 0 : amount,
                                reported_late ? amount : 0, /*seed=*/seed, /*add_vent1=*/false);
      if (r.late_steps == 0) break;
      ++runs;
      const std::string what = "seed " + std::to_string(seed) + ": step " + std::to_string(nth) +
                               (reported_late ? " reported " : " late by ") +
                               std::to_string(amount / kMinute) + " min\n" + request.problem_pddl() +
                               "\n" + r.log;
      EXPECT_TRUE(r.ended) << what;
      EXPECT_LE(r.ended_at, std::max(close + kMinute, r.last_report + 2 * kMinute)) << what;
      EXPECT_EQ(r.refused, 0) << what;
      // Home, or failed saying why (the return may be out of reach once the mission closes).
      EXPECT_TRUE(r.goals.at("(at auv1 surface)") == v1::ACHIEVED ||
                  r.goals.at("(at auv1 surface)") == v1::FAILED)
          << what;
    }
  }
  EXPECT_GE(missions, 6);
  EXPECT_GE(runs, 80);
}

}  // namespace
}  // namespace sextant::server::hostile
