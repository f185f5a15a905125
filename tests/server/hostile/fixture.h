#ifndef SEXTANT_TESTS_SERVER_HOSTILE_FIXTURE_H_
#define SEXTANT_TESTS_SERVER_HOSTILE_FIXTURE_H_

// A Mission over the AUV experiment (200 ticks of 1000 STN units, simulated clock) with its
// published events kept, and a fingerprint of everything a client can see of it (plan, goals,
// mission info, events, IPC export): equal fingerprints before and after a refusal mean the
// refusal changed nothing.

#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "server/mission.h"
#include "server/plan_reviser.h"
#include "sextant/v1/sextant.pb.h"

namespace sextant::server::hostile {

// STN units per PDDL time unit (the experiment's resolution).
inline constexpr int64_t kSecond = 1000;

inline std::string ReadExample(const std::string& name) {
  std::ifstream in(std::string(SEXTANT_EXAMPLES_DIR) + "/auv/" + name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The experiment model; `proactive`: sample Waypoint10 as early as possible (else everything
// is deferred and nothing starts before its latest time).
inline v1::CreateMissionRequest Experiment(bool proactive = true) {
  v1::CreateMissionRequest r;
  r.set_domain_pddl(ReadExample("domain.pddl"));
  r.set_problem_pddl(ReadExample("experiment-200.pddl"));
  r.set_domain_name("domain.pddl");
  r.set_problem_name("experiment-200.pddl");
  r.mutable_config()->mutable_clock()->set_mode(v1::SIMULATED);
  r.mutable_config()->set_default_goal_policy(v1::LATEST_START);
  if (proactive) {
    v1::GoalPolicy* p = r.mutable_config()->add_goal_policies();
    p->set_literal("(sampled waypoint10)");
    p->set_policy(v1::EARLIEST_START);
  }
  return r;
}

struct TestMission {
  std::vector<v1::MissionEvent> events;
  std::unique_ptr<Mission> mission;

  std::string Fingerprint() {
    v1::PlanInfo plan;
    mission->FillPlan(&plan);
    v1::ListGoalsResponse goals;
    mission->ListGoals(&goals);
    v1::MissionInfo info;
    mission->FillInfo(&info);
    return plan.DebugString() + goals.DebugString() + info.DebugString() +
           "events: " + std::to_string(events.size()) + "\n" + mission->ExportIpcPlan() +
           "pending: " + std::to_string(mission->pending_observations());
  }
  v1::PlanInfo Plan() {
    v1::PlanInfo plan;
    mission->FillPlan(&plan);
    return plan;
  }
  Mission* operator->() { return mission.get(); }
};

inline absl::StatusOr<std::unique_ptr<TestMission>> MakeMission(
    const v1::CreateMissionRequest& request, const MissionLimits& limits = {}) {
  auto t = std::make_unique<TestMission>();
  TestMission* raw = t.get();
  absl::StatusOr<std::unique_ptr<Mission>> m = Mission::Create(
      "m", request, MakeDefaultPlanReviser(),
      [raw](v1::MissionEvent& e) {
        raw->events.push_back(e);
        return static_cast<int64_t>(raw->events.size());
      },
      limits);
  if (!m.ok()) return m.status();
  t->mission = std::move(*m);
  return t;
}

}  // namespace sextant::server::hostile

#endif  // SEXTANT_TESTS_SERVER_HOSTILE_FIXTURE_H_
