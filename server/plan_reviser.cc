#include "server/plan_reviser.h"

namespace sextant::server {

// planner/replan (issue 5) has no committed goal-addition entry point yet: no reviser, and the
// goal RPCs answer UNIMPLEMENTED saying so.
std::shared_ptr<PlanReviser> MakeDefaultPlanReviser() { return nullptr; }

}  // namespace sextant::server
