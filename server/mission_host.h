#ifndef SEXTANT_SERVER_MISSION_HOST_H_
#define SEXTANT_SERVER_MISSION_HOST_H_

// A hosted mission: the Mission, the SerialExecutor that owns it (every operation on it runs
// there, one at a time), its EventLog, and its clock. Missions on ACCELERATED or REAL_TIME
// clocks tick themselves from wall time; SIMULATED ones only move through AdvanceBy.
//
// Ticks are scheduled from the wall time at which the clock started, not from the previous
// tick, so a late wake-up catches up (each overdue tick still runs, in order) and the
// mission's time never drifts from the configured rate.
//
// No gRPC here: the gRPC service (service.cc) posts work with Run and answers from it.

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "server/event_log.h"
#include "server/mission.h"
#include "server/plan_reviser.h"
#include "server/serial_executor.h"

namespace sextant::server {

class MissionHost : public std::enable_shared_from_this<MissionHost> {
 public:
  // `history`: events kept for resuming streams; `queue`: a subscriber's queue bound.
  MissionHost(std::string id, size_t history, size_t queue);
  ~MissionHost();

  // Creates the mission on its own thread (parse, plan, tick 0) and then calls `done` there
  // with the outcome. On success a self-ticking clock starts.
  void Start(v1::CreateMissionRequest request, std::shared_ptr<PlanReviser> reviser,
             std::function<void(const absl::Status&)> done, const MissionLimits& limits = {});

  // Runs `fn` on the mission's thread with the mission (null when its creation failed). False
  // when the host is stopped (fn is not run). After fn, a mission that stopped running closes
  // its event stream (subscribers drain and end with OK).
  bool Run(std::function<void(Mission* mission)> fn);

  // Stops the clock and the thread; ends every stream at once with `status`.
  void Stop(const absl::Status& status);

  const std::string& id() const { return id_; }
  // The mission's MissionInfo as of its last operation, serialized (empty while planning):
  // readable from any thread without waiting for the mission.
  std::string InfoSnapshot() const;
  EventLog& log() { return log_; }
  size_t subscriber_queue() const { return queue_; }
  SerialExecutor& executor() { return executor_; }

 private:
  void ScheduleTick();
  void AfterOperation();
  // Self-ticking clocks: the mission time the wall clock has reached, and the wall time at
  // which the mission reaches `t`.
  stn::Time WallNow() const;
  std::chrono::steady_clock::time_point WallTimeOf(stn::Time t) const;
  // Self-ticking clocks: applies the observations whose time the wall clock has reached (a
  // reaction round each, between ticks) and wakes up again for the next one due before the
  // next tick.
  void ReactToObservations();

  const std::string id_;
  const size_t queue_;
  EventLog log_;
  mutable std::mutex info_mu_;
  std::string info_;
  // Touched only on the executor's thread:
  std::unique_ptr<Mission> mission_;
  std::chrono::steady_clock::time_point epoch_;
  stn::Time epoch_time_ = 0;
  // Declared last: destroyed (and joined) first, while the members above still exist.
  SerialExecutor executor_;
};

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_MISSION_HOST_H_
