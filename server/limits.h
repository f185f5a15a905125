#ifndef SEXTANT_SERVER_LIMITS_H_
#define SEXTANT_SERVER_LIMITS_H_

// Size and count limits on what a client may send: a hostile or broken client must not be able
// to exhaust the server's memory or time. Refusals name the limit (RESOURCE_EXHAUSTED) or the
// field (INVALID_ARGUMENT).

#include <cstdint>

namespace sextant::server {

struct MissionLimits {
  int64_t max_pddl_bytes = 1 << 20;  // each of domain_pddl and problem_pddl
  int32_t max_goals = 1000;          // goals a mission may hold (admitted or not)
};

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_LIMITS_H_
