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

// `ticks / resolution` as an exact decimal. A resolution whose only prime factors are 2 and 5
// (1, 10, 1000, 8, ...) has a terminating expansion; every time is then printed with the same
// number of decimals, the fewest that are exact for every multiple of 1/resolution (1000 ->
// "12.001", "60.000"; 1 -> "60"). Other resolutions cannot be printed exactly in decimal:
// they get 18 decimals, truncated (the front end only chooses powers of ten).
std::string FormatTime(Time ticks, Time resolution);

// As FormatTime, without trailing zeros after the point ("12.5", "60"): for messages.
std::string FormatTimeCompact(Time ticks, Time resolution);

// Parses a decimal ("12", "12.001", ".5", "+3.25") into ticks exactly. Errors (InvalidArgument)
// name the text: not a number, or not a whole number of ticks at this resolution, or too large.
absl::StatusOr<Time> ParseTime(std::string_view text, Time resolution);

// One line per action, in the plan's order: "60.001: (go auv1 vent1 vent2) [65.000]\n".
// Action ids must index task.actions (an id out of range prints "(<invalid action N>)").
std::string WritePlan(const Task& task, const IpcPlan& plan);

}  // namespace sextant::planner

#endif  // SEXTANT_PLANNER_PLAN_IPC_PLAN_H_
