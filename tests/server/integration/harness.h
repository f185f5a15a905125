#ifndef SEXTANT_TESTS_SERVER_INTEGRATION_HARNESS_H_
#define SEXTANT_TESTS_SERVER_INTEGRATION_HARNESS_H_

// What the integration tests share: an in-process sextantd on 127.0.0.1 with an ephemeral port,
// missions from the example configuration files, a recorder that reads one dispatch stream on
// its own connection and thread, and a simulated vehicle that drives a SIMULATED mission the
// way sextant-vehicle-sim drives a live one. Everything goes through the generated client
// stubs, as a real client would.

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "grpcpp/grpcpp.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"

namespace sextant::server::integration {

// examples/auv/<name>.
std::string AuvPath(const std::string& name);
std::string ReadFile(const std::string& path);

// The request the configuration file describes (examples/auv/<textproto>), with id `id` and
// its clock switched to SIMULATED so that runs are reproducible.
v1::CreateMissionRequest SimulatedMission(const std::string& textproto, const std::string& id);

// ServerOptions field by field (designated initializers would have to name every field).
ServerOptions LoopbackOptions();

// A fresh channel and stub to `address` (each its own connection: a separate client).
std::unique_ptr<v1::Sextant::Stub> NewStub(const std::string& address,
                                           const grpc::ChannelArguments& args = {});

// A deadline a few seconds away: a call that does not come back is a hang, not a slow call.
void SetDeadline(grpc::ClientContext* ctx, int seconds = 20);

// Reads one Watch stream on its own channel and thread and keeps every event.
class StreamRecorder {
 public:
  StreamRecorder(const std::string& address, const std::string& mission, int64_t from_sequence,
                 const grpc::ChannelArguments& args = {});
  ~StreamRecorder();  // cancels the stream if still open and joins

  // Blocks until an event with sequence >= `sequence` arrived (true), the stream ended or
  // `seconds` passed (false).
  bool WaitFor(int64_t sequence, double seconds = 20);
  // Blocks until the stream ended (true) or `seconds` passed (false).
  bool WaitDone(double seconds = 20);
  void Cancel();

  std::vector<v1::MissionEvent> events() const;
  size_t size() const;
  // The event at index i (copy: the reader appends concurrently).
  v1::MissionEvent at(size_t i) const;
  int64_t last_sequence() const;  // 0 when none
  bool done() const;
  grpc::Status status() const;  // meaningful once done()

 private:
  void ReadLoop();

  std::unique_ptr<v1::Sextant::Stub> stub_;
  grpc::ClientContext ctx_;
  v1::WatchRequest request_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<v1::MissionEvent> events_;
  bool done_ = false;
  grpc::Status status_;
  std::thread thread_;
};

// Plays the vehicle on a SIMULATED mission, exactly as sextant-vehicle-sim does on a live one:
// every dispatched action start begins the action at the decision's `at`; its end is reported
// stamped `at + min_duration` as soon as that falls before the next tick (the server holds an
// observation stamped ahead of its clock until the clock reaches it). The clock is moved one
// tick period at a time with AdvanceClock.
class SimulatedVehicle {
 public:
  // `stream` must record the mission's events from sequence 1.
  SimulatedVehicle(v1::Sextant::Stub* stub, std::string mission, StreamRecorder* stream);

  // Reads the mission (tick period, state). Call once before Step.
  absl::Status Init();
  // One tick: AdvanceClock by one tick period, then report every end due before the next
  // tick, each once and in time order, until none is left.
  absl::Status Step();
  // Steps until the mission is no longer EXECUTING or its time reaches `until`.
  absl::Status RunUntil(int64_t until);

  int64_t now() const { return now_; }
  int64_t tick_period() const { return tick_period_; }
  v1::MissionState state() const { return state_; }
  int reports() const { return reports_; }
  // Brings the vehicle up to date with every event published so far (after an RPC of
  // someone else, e.g. AddGoal).
  absl::Status Sync();

 private:
  struct Running {
    int32_t step = -1;
    int64_t end = 0;
  };
  // Waits until the recorder holds every event published so far, then takes in the new ones.
  absl::Status Barrier();
  void Take(const v1::MissionEvent& e);
  absl::Status ReportDueEnds(bool* reported);

  v1::Sextant::Stub* stub_;
  std::string mission_;
  StreamRecorder* stream_;
  size_t seen_ = 0;
  int64_t now_ = 0;
  int64_t tick_period_ = 1;
  v1::MissionState state_ = v1::MISSION_STATE_UNSPECIFIED;
  std::map<int32_t, Running> running_;
  std::map<int32_t, bool> started_;
  int reports_ = 0;
};

// The mission's MissionInfo as the server last published it (ListMissions: it carries
// last_sequence). Call after a GetMission on the same mission has returned so that the snapshot
// includes everything before it.
absl::StatusOr<v1::MissionInfo> PublishedInfo(v1::Sextant::Stub* stub, const std::string& id);

// The steps of the mission's plan not yet finished, one per line ("12 (go auv1 ...) PLANNED
// start [lb, ub]"), and its goals' statuses: what a failure message needs.
std::string Unfinished(v1::Sextant::Stub* stub, const std::string& id);

// Checks that `events` are numbered from `first` on, one by one. Empty string when they are;
// else what is wrong ("event 12 has sequence 14").
std::string CheckContiguous(const std::vector<v1::MissionEvent>& events, int64_t first);

}  // namespace sextant::server::integration

#endif  // SEXTANT_TESTS_SERVER_INTEGRATION_HARNESS_H_
