#ifndef SEXTANT_BENCH_SERVER_LOOPBACK_H_
#define SEXTANT_BENCH_SERVER_LOOPBACK_H_

// What the server benchmarks and the load test share: an in-process sextantd on 127.0.0.1 with
// an ephemeral port, missions from the example files and a subscriber that timestamps every
// event it receives (all from tests/support/loopback.h), a vehicle that drives a SIMULATED
// mission, percentiles and the process's resident size. Clients use the generated stubs over
// real loopback TCP connections.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "grpcpp/grpcpp.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/support/loopback.h"

namespace sextant::bench {

// The shared loopback helpers (tests/support/loopback.h) under the names the benchmarks use.
using test_support::AuvPath;
using test_support::Clock;
using test_support::FromGrpc;
using test_support::ReadFile;
using test_support::SetDeadline;
// Reads one Watch stream on its own channel and thread; every event is kept with the time it
// was received (received(i)).
using TimedSubscriber = test_support::Subscriber;

// The request examples/auv/<textproto> describes, with id `id` and a SIMULATED clock.
inline absl::StatusOr<v1::CreateMissionRequest> MissionRequest(const std::string& textproto,
                                                               const std::string& id) {
  return test_support::SimulatedMission(textproto, id);
}

// A stub to 127.0.0.1:<port> on a connection of its own: a separate client.
inline std::unique_ptr<v1::Sextant::Stub> NewStub(int port) {
  return test_support::NewStub(test_support::LoopbackAddress(port));
}

// Resident set size of this process, bytes (VmRSS of /proc/self/status); 0 if unreadable.
int64_t ResidentBytes();

// The q-quantile (0..1) of `values` (nearest rank); 0 for none. Sorts a copy.
double Quantile(std::vector<double> values, double q);

// Drives a SIMULATED mission one tick at a time from its plan, reporting each started action's
// end stamped start + min_duration once that falls before the next tick (as
// sextant-vehicle-sim does), so that the mission executes as planned.
class PlanVehicle {
 public:
  PlanVehicle(v1::Sextant::Stub* stub, std::string mission) : stub_(stub), mission_(std::move(mission)) {}
  absl::Status Init();
  // One tick and the reports that follow it. `report_latencies`, if given, receives each
  // ReportObservation's round trip, seconds.
  absl::Status Step(std::vector<double>* report_latencies = nullptr);
  absl::Status RunUntil(int64_t until, std::vector<double>* report_latencies = nullptr);
  // Times are nanoseconds since the mission origin; resolution() is nanoseconds per PDDL time
  // unit (RunUntil(210 * resolution()) is time 210 of the problem).
  int64_t now() const { return now_; }
  int64_t resolution() const { return resolution_; }
  bool executing() const { return state_ == v1::EXECUTING; }
  int64_t reported() const { return reported_; }

 private:
  absl::Status ReportDue(std::vector<double>* latencies, bool* any);

  v1::Sextant::Stub* stub_;
  std::string mission_;
  int64_t now_ = 0;
  int64_t tick_period_ = 1;
  int64_t resolution_ = 1;
  v1::MissionState state_ = v1::MISSION_STATE_UNSPECIFIED;
  std::map<int32_t, bool> reported_steps_;
  int64_t reported_ = 0;
};

}  // namespace sextant::bench

#endif  // SEXTANT_BENCH_SERVER_LOOPBACK_H_
