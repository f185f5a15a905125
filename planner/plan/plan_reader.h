#ifndef SEXTANT_PLANNER_PLAN_PLAN_READER_H_
#define SEXTANT_PLANNER_PLAN_PLAN_READER_H_

// Reads IPC-format temporal plans against a ground Task:
//
//   ; comments run to the end of a line
//   0.000: (go auv1 surface vent1) [60.000]
//   60.001: (GO auv1 vent1 vent2) [65]
//
// Names match the Task's ground actions case-insensitively. The duration may be left out only
// for an action whose duration is fixed. Every error is InvalidArgument and reads
// "FILE:LINE:COL: what is wrong", naming the unknown action or the bad number.

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "planner/plan/ipc_plan.h"
#include "planner/task.h"

namespace sextant::planner {

// Parses `text`; `filename` is only used in messages ("plan" if empty). The plan keeps the
// order of the text.
absl::StatusOr<IpcPlan> ReadPlan(const Task& task, std::string_view text,
                                 std::string_view filename = "");

// Reads the file at `path` and parses it (NotFound if it cannot be read).
absl::StatusOr<IpcPlan> ReadPlanFile(const Task& task, const std::string& path);

}  // namespace sextant::planner

#endif  // SEXTANT_PLANNER_PLAN_PLAN_READER_H_
