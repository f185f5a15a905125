#ifndef SEXTANT_TESTS_SERVER_JOURNAL_CLIENT_H_
#define SEXTANT_TESTS_SERVER_JOURNAL_CLIENT_H_

// gRPC helpers of the journal tests: send a scripted input, read a mission's state and its
// whole event stream.

#include <chrono>
#include <string>
#include <vector>

#include "grpcpp/grpcpp.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/server/journal/mission_script.h"

namespace sextant::server::journal_test {

inline constexpr std::chrono::seconds kRpcDeadline(20);

// Sends `in` with the idempotency key `request_id` (metadata sextant-request-id).
grpc::Status Send(v1::Sextant::Stub& stub, const Input& in, const std::string& request_id);
grpc::Status SendCreate(v1::Sextant::Stub& stub, const v1::CreateMissionRequest& request);

struct State {
  v1::MissionInfo mission;
  v1::PlanInfo plan;
  v1::ListGoalsResponse goals;
};
grpc::Status ReadState(v1::Sextant::Stub& stub, const std::string& id, State* state);

// Events from..last (serialized), read from a Watch stream started at `from`.
grpc::Status ReadEvents(v1::Sextant::Stub& stub, const std::string& id, int64_t from,
                        int64_t last, std::vector<std::string>* events);

}  // namespace sextant::server::journal_test

#endif  // SEXTANT_TESTS_SERVER_JOURNAL_CLIENT_H_
