#ifndef SEXTANT_CLIENTS_COMMON_RETRY_H_
#define SEXTANT_CLIENTS_COMMON_RETRY_H_

// Retrying a call to sextantd without ever applying an input twice. The link to a ship is
// fragile: a call may fail after the server took the input but before its answer came back,
// and the client cannot tell. So every mutating call carries the metadata
// `sextant-request-id: ID` and a retry resends the SAME id: sextantd answers a retry whose id it
// has already taken ALREADY_EXISTS ("request id 'ID' was already applied to mission M (a retry:
// not applied again)") instead of applying it again (docs/journal.md, "Retries").
//
//   const std::string id = sextant::clients::NewRequestId();
//   CallResult r = CallWithRetry(policy, id, [&](grpc::ClientContext* ctx) {
//     return stub->AddGoal(ctx, request, &response);
//   });
//   if (r.already_applied) ...;  // taken by an earlier attempt whose answer was lost
//
// Only UNAVAILABLE and DEADLINE_EXCEEDED are retried: every other answer is the server's
// verdict on the input and would be the same again. Shared by `sextant` and
// `sextant-vehicle-sim`; only gRPC, no protobuf.

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "clients/common/server_set.h"
#include "grpcpp/channel.h"
#include "grpcpp/client_context.h"
#include "grpcpp/support/status.h"

namespace sextant::clients {

// The metadata key sextantd reads (server/service.cc) and the longest id it accepts.
inline constexpr char kRequestIdKey[] = "sextant-request-id";
inline constexpr size_t kMaxRequestIdBytes = 128;

// A fresh id: `prefix` then 32 hex digits from std::random_device (128 random bits: ids of
// different clients and invocations do not collide).
std::string NewRequestId(std::string_view prefix = "");

// OK, or INVALID_ARGUMENT saying why `id` cannot be sent: empty, longer than
// kMaxRequestIdBytes, or with a character that is not printable ASCII (gRPC metadata values).
// The message is the reason only ("129 bytes; at most 128"): the caller names the id's source.
absl::Status CheckRequestId(std::string_view id);

struct RetryPolicy {
  int attempts = 5;  // in all, the first included (1: no retry)
  std::chrono::milliseconds first_backoff{500};  // before the first retry; doubled each time
  std::chrono::milliseconds max_backoff{4000};
  std::chrono::milliseconds timeout{60000};  // the deadline of each attempt
};

// UNAVAILABLE or DEADLINE_EXCEEDED: the call may or may not have reached the server.
bool IsRetryable(const grpc::Status& status);

// True when `status` is sextantd's answer to a request whose id `request_id` it had already
// taken (ALREADY_EXISTS naming that id). Other ALREADY_EXISTS answers (a mission id that is
// taken) are not.
bool IsAlreadyApplied(const grpc::Status& status, std::string_view request_id);

struct CallResult {
  grpc::Status status;  // the last attempt's
  int attempts = 0;
  // The server had already taken this request id (from an earlier attempt whose answer was lost,
  // or an earlier invocation given the same id): it was not applied again. `status` is then
  // the ALREADY_EXISTS answer and the response message is empty.
  bool already_applied = false;
};

// One attempt: make the call with `context` (which carries the deadline and the request id).
using Attempt = std::function<grpc::Status(grpc::ClientContext* context)>;
// Told before each retry: the attempt that failed (1-based), its status, the wait.
using RetryObserver =
    std::function<void(int failed_attempt, const grpc::Status& status,
                       std::chrono::milliseconds backoff)>;
using Sleeper = std::function<void(std::chrono::milliseconds)>;

// Calls `attempt` with a fresh ClientContext per attempt, each with the policy's deadline and,
// when `request_id` is not empty, metadata kRequestIdKey: request_id (the same on every retry).
// Retries while IsRetryable, at most policy.attempts in all, waiting first_backoff, then twice
// that, ... up to max_backoff between attempts. `sleep` defaults to std::this_thread::sleep_for.
CallResult CallWithRetry(const RetryPolicy& policy, std::string_view request_id,
                         const Attempt& attempt, const RetryObserver& on_retry = nullptr,
                         const Sleeper& sleep = nullptr);

// One attempt on the server a ServerSet chose: make the call on `channel` with `context`.
using ServerAttempt = std::function<grpc::Status(grpc::ClientContext* context,
                                                 const std::shared_ptr<grpc::Channel>& channel)>;

// CallWithRetry across several sextantd (server_set.h): each attempt goes to the server the
// set chose, with the SAME request id on every server (the servers share one journal, so the
// one that takes over knows the ids the old one took: the input is applied once). A failure
// that says its server does not serve (IsNotServing: also CANCELLED from a server shutting
// down, when there are several addresses) moves the set on; when it moved to a server that
// serves, the call is made again there at once (`on_retry` is told a zero backoff), else after
// the backoff as above, cut short as soon as a server answers SERVING (ServerSet::AwaitServing;
// not when `sleep` is given). policy.attempts counts the waits: moves within one round (at most one
// per address) are free, but with policy.attempts 1 (no retry) the call is not made again
// anywhere. With one address this is CallWithRetry itself.
CallResult CallWithRetry(ServerSet& servers, const RetryPolicy& policy, std::string_view request_id,
                         const ServerAttempt& attempt, const RetryObserver& on_retry = nullptr,
                         const Sleeper& sleep = nullptr);

}  // namespace sextant::clients

#endif  // SEXTANT_CLIENTS_COMMON_RETRY_H_
