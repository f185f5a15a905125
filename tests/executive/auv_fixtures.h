#ifndef SEXTANT_TESTS_EXECUTIVE_AUV_FIXTURES_H_
#define SEXTANT_TESTS_EXECUTIVE_AUV_FIXTURES_H_

// The paper's 12-hour AUV plans, built by hand (time unit: minutes, 8:00 = 0, 20:00 = 720).
//
// Durations: go Surface<->Vent1 60, Vent1<->Vent2 10, sample Vent2 121, sample Vent1 130. They
// reproduce the paper's reported times together: proactive execution is back at the surface at
// 261 = 12:21; the final return leaves Vent1 at its latest start 660 = 19:00; in Fig. 4 that
// leaves 2:50 at Vent1 after sampling (490 -> 660); and leaving Vent2 at 11:30 under the paper's
// search reaches the surface at 12:40, 20 minutes before the 13:00 guard (the paper's Fig. 7:
// "stuck for 20 minutes"). (examples/auv uses other transits, chosen for the paper's 17:50.)

#include "executive/sim/plan_builder.h"

namespace sextant::executive::testing {

using sim::Plan;
using planner::GoalId;
using planner::StepId;

inline constexpr stn::Time kSurfaceVent1 = 60;
inline constexpr stn::Time kVent1Vent2 = 10;
inline constexpr stn::Time kSampleVent2 = 121;
inline constexpr stn::Time kSampleVent1 = 130;
inline constexpr stn::Time kMissionEnd = 720;  // 20:00
inline constexpr stn::Time kGuardTime = 300;   // 13:00
inline constexpr stn::Time kInsertTime = 210;  // 11:30

struct AuvPlan {
  Plan plan;
  StepId go_s_v1 = -1, go_v1_v2 = -1, sample_v2 = -1, go_v2_v1 = -1, go_v1_s = -1;
  GoalId sample_vent2 = -1, at_surface = -1, guard = -1;
  // After InsertSampleVent1 (Fig. 4):
  StepId go_s_v1_again = -1, sample_v1 = -1, go_v1_s_final = -1;
  GoalId sample_vent1 = -1;
};

// Fig. 1b: go S->V1, go V1->V2, sample V2 (goal, EARLIEST), go V2->V1, go V1->S, at Surface by
// 20:00 (goal, LATEST).
AuvPlan InitialPlan();
// Fig. 3: the initial plan plus "at the surface at 13:00" (a goal with no policy, window
// [13:00, 13:00]) reached by the same return.
AuvPlan GuardPlan();
// Fig. 4: a new version of `current` (which holds the executions so far) where "sample Vent1"
// (EARLIEST) is placed after the 13:00 surfacing: go S->V1 after the guard, sample V1, go V1->S,
// and the final at-surface goal now reached by that last go.
AuvPlan InsertSampleVent1(const AuvPlan& fixture, const Plan& current);

}  // namespace sextant::executive::testing

#endif  // SEXTANT_TESTS_EXECUTIVE_AUV_FIXTURES_H_
