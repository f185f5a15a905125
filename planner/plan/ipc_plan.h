#ifndef SEXTANT_PLANNER_PLAN_IPC_PLAN_H_
#define SEXTANT_PLANNER_PLAN_IPC_PLAN_H_

// A temporal plan as IPC plan files give it: ground actions with exact start times and
// durations, in ticks of the Task's resolution, and its text form
// `start: (action args) [duration]`.

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "planner/task.h"

namespace sextant::planner {

struct TimedAction {
  Time start = 0;        // ticks from the mission origin
  ActionId action = -1;  // index into Task::actions
  Time duration = 0;     // ticks

  Time end() const { return start + duration; }
  friend bool operator==(const TimedAction&, const TimedAction&) = default;
};

struct IpcPlan {
  std::vector<TimedAction> actions;
  friend bool operator==(const IpcPlan&, const IpcPlan&) = default;
};

// Sorts by start time, then action id, then duration: the order the writer uses.
void SortPlan(IpcPlan& plan);

// The latest end of any action (0 for the empty plan).
Time Makespan(const IpcPlan& plan);

// `ticks / resolution` as a decimal. A resolution whose only prime factors are 2 and 5
// (1, 10, 1000, 8, ...) has a terminating expansion; every time is then printed exactly, with
// the same number of decimals, the fewest that are exact for every multiple of 1/resolution
// (1000 -> "12.001", "60.000"; 1 -> "60"). Other resolutions (3000 for durations in thirds)
// cannot be printed exactly in decimal: times are rounded to the nearest of max(6, digits of
// the resolution + 1) decimals (3000: 1000 ticks -> "0.333333"), an error below a tenth of a
// tick and far below the 0.001 tolerance of plan validators; ParseTime reads the tick back.
std::string FormatTime(Time ticks, Time resolution);

// As FormatTime, without trailing zeros after the point ("12.5", "60"): for messages.
std::string FormatTimeCompact(Time ticks, Time resolution);

// Parses a decimal ("12", "12.001", ".5", "+3.25") into ticks exactly. Errors (InvalidArgument)
// name the text: not a number, or not a whole number of ticks at this resolution, or too large.
// At a resolution without exact decimals (see FormatTime) a decimal that is not a whole number
// of ticks is taken to the nearest tick, so that FormatTime's output reads back as its tick.
absl::StatusOr<Time> ParseTime(std::string_view text, Time resolution);

// One line per action, in the plan's order: "60.001: (go auv1 vent1 vent2) [65.000]\n".
// Action ids must index task.actions (an id out of range prints "(<invalid action N>)").
std::string WritePlan(const Task& task, const IpcPlan& plan);

}  // namespace sextant::planner

#endif  // SEXTANT_PLANNER_PLAN_IPC_PLAN_H_
