#ifndef SEXTANT_BENCH_SERVER_LOOPBACK_H_
#define SEXTANT_BENCH_SERVER_LOOPBACK_H_

// What the server benchmarks and the load test share: an in-process sextantd on 127.0.0.1 with
// an ephemeral port, missions from the example files, a subscriber that timestamps every event
// it receives, a vehicle that drives a SIMULATED mission, percentiles and the process's
// resident size. Clients use the generated stubs over real loopback TCP connections.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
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

namespace sextant::bench {

using Clock = std::chrono::steady_clock;

// examples/auv/<name>.
std::string AuvPath(const std::string& name);
std::string ReadFile(const std::string& path);  // "" when unreadable

// The request examples/auv/<textproto> describes, with id `id` and a SIMULATED clock.
absl::StatusOr<v1::CreateMissionRequest> MissionRequest(const std::string& textproto,
                                                        const std::string& id);

std::unique_ptr<v1::Sextant::Stub> NewStub(int port);
void SetDeadline(grpc::ClientContext* ctx, int seconds = 30);
absl::Status FromGrpc(const grpc::Status& st, const std::string& what);

// Resident set size of this process, bytes (VmRSS of /proc/self/status); 0 if unreadable.
int64_t ResidentBytes();

// The q-quantile (0..1) of `values` (nearest rank); 0 for none. Sorts a copy.
double Quantile(std::vector<double> values, double q);

// Reads one Watch stream on its own channel and thread; every event is kept with the time it
// was received.
class TimedSubscriber {
 public:
  struct Received {
    v1::MissionEvent event;
    Clock::time_point at;
  };

  TimedSubscriber(int port, const std::string& mission, int64_t from_sequence);
  ~TimedSubscriber();  // cancels and joins

  // Waits until `pred` holds for some event received at index >= `from`; returns its index,
  // or -1 when the stream ended or `seconds` passed first.
  int64_t WaitFor(size_t from, const std::function<bool(const v1::MissionEvent&)>& pred,
                  double seconds = 30);
  size_t size() const;
  Received at(size_t i) const;
  void Cancel();
  bool WaitDone(double seconds = 30);
  grpc::Status status() const;

 private:
  std::unique_ptr<v1::Sextant::Stub> stub_;
  grpc::ClientContext ctx_;
  v1::WatchRequest request_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Received> events_;
  bool done_ = false;
  grpc::Status status_;
  std::thread thread_;
};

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
