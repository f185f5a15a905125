#ifndef SEXTANT_CLIENTS_CLI_ONLINE_FORMAT_H_
#define SEXTANT_CLIENTS_CLI_ONLINE_FORMAT_H_

// What the online subcommands print and parse: human times in a mission's terms (durations
// like 3h30m, clock times like 11:30 when the mission has a start time), events as readable
// lines, plans as a table, a terminal Gantt chart and Graphviz. Protobuf messages only, no gRPC.

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "sextant/v1/sextant.pb.h"

namespace sextant::cli {

// How a mission measures time (from its MissionInfo).
struct MissionClock {
  int64_t resolution = 1000;     // ticks per PDDL time unit
  double unit_seconds = 1;       // seconds per PDDL time unit
  int start_minutes = -1;        // clock time of the origin, minutes after midnight; -1: none

  static MissionClock Of(const v1::MissionInfo& mission);
  // "3h30m", "90s", "1h", "45m10s", or a plain decimal in the mission's time unit ("12.5"):
  // mission ticks, exactly (INVALID_ARGUMENT when not a whole number of ticks).
  absl::StatusOr<int64_t> ParseDuration(std::string_view text) const;
  // "11:30" (needs a start time; the next day's times are not guessed) or a duration from the
  // origin ("3h30m"): mission ticks from the origin.
  absl::StatusOr<int64_t> ParseTime(std::string_view text) const;
  // "11:30" / "11:30:15" with a start time, else "t=210" (time units); "inf" for unbounded.
  std::string FormatTime(int64_t ticks) const;
  // "3h30m", "45s", "1h05m"; plain time units when the unit is not seconds-based.
  std::string FormatDuration(int64_t ticks) const;
};

std::string PolicyWord(v1::Policy policy);  // "proactive", "deferred", "none"
std::string EventLine(const v1::MissionEvent& event, const MissionClock& clock);
std::string MissionLine(const v1::MissionInfo& mission);
std::string GoalLine(const v1::GoalInfo& goal, const MissionClock& clock);
std::string PlanTable(const v1::PlanInfo& plan, const MissionClock& clock);
// One row per action step: '#' executed, '=' planned (earliest), '.' room to defer (to the
// latest start); P / D mark proactive / deferred steps; a '|' column marks now.
std::string PlanGantt(const v1::PlanInfo& plan, const MissionClock& clock, int width);
std::string PlanDot(const v1::PlanInfo& plan, const MissionClock& clock);

}  // namespace sextant::cli

#endif  // SEXTANT_CLIENTS_CLI_ONLINE_FORMAT_H_
