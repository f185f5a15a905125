#include "clients/common/retry.h"

#include <algorithm>
#include <random>
#include <thread>

#include "absl/strings/str_cat.h"

namespace sextant::clients {

std::string NewRequestId(std::string_view prefix) {
  // random_device, not a seeded engine: two invocations started in the same instant (two
  // operators' scripts) must not draw the same id.
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id(prefix);
  for (int word = 0; word < 4; ++word) {
    uint32_t bits = device();
    for (int i = 0; i < 8; ++i) {
      id.push_back(kHex[bits & 0xf]);
      bits >>= 4;
    }
  }
  return id;
}

absl::Status CheckRequestId(std::string_view id) {
  if (id.empty()) return absl::InvalidArgumentError("empty");
  if (id.size() > kMaxRequestIdBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(id.size(), " bytes; at most ", kMaxRequestIdBytes));
  }
  for (size_t i = 0; i < id.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(id[i]);
    if (c < 0x20 || c > 0x7e) {
      return absl::InvalidArgumentError(
          absl::StrCat("character ", i + 1, " is not printable ASCII (gRPC metadata)"));
    }
  }
  return absl::OkStatus();
}

bool IsRetryable(const grpc::Status& status) {
  return status.error_code() == grpc::StatusCode::UNAVAILABLE ||
         status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
}

bool IsAlreadyApplied(const grpc::Status& status, std::string_view request_id) {
  // The server's message names the id: "request id 'ID' was already applied to mission M".
  return !request_id.empty() && status.error_code() == grpc::StatusCode::ALREADY_EXISTS &&
         status.error_message().find(absl::StrCat("request id '", std::string(request_id),
                                                  "' was already applied")) != std::string::npos;
}

CallResult CallWithRetry(const RetryPolicy& policy, std::string_view request_id,
                         const Attempt& attempt, const RetryObserver& on_retry,
                         const Sleeper& sleep) {
  CallResult result;
  std::chrono::milliseconds backoff = policy.first_backoff;
  const int attempts = std::max(1, policy.attempts);
  while (true) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + policy.timeout);
    if (!request_id.empty()) {
      context.AddMetadata(kRequestIdKey, std::string(request_id));
    }
    ++result.attempts;
    result.status = attempt(&context);
    result.already_applied = IsAlreadyApplied(result.status, request_id);
    if (!IsRetryable(result.status) || result.attempts >= attempts) return result;
    if (on_retry) on_retry(result.attempts, result.status, backoff);
    if (sleep) {
      sleep(backoff);
    } else {
      std::this_thread::sleep_for(backoff);
    }
    backoff = std::min(policy.max_backoff, backoff * 2);
  }
}

CallResult CallWithRetry(ServerSet& servers, const RetryPolicy& policy, std::string_view request_id,
                         const ServerAttempt& attempt, const RetryObserver& on_retry,
                         const Sleeper& sleep) {
  CallResult result;
  std::chrono::milliseconds backoff = policy.first_backoff;
  const int rounds = std::max(1, policy.attempts);
  int round = 1;
  size_t moves = 0;  // in this round
  while (true) {
    servers.Choose();
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + policy.timeout);
    if (!request_id.empty()) context.AddMetadata(kRequestIdKey, std::string(request_id));
    ++result.attempts;
    result.status = attempt(&context, servers.Channel());
    result.already_applied = IsAlreadyApplied(result.status, request_id);
    const bool retryable =
        IsRetryable(result.status) || (servers.size() > 1 && IsNotServing(result.status));
    if (!retryable) return result;
    // Moved or not, the next call goes to the server the set now names; but a call that may
    // not be retried at all (policy.attempts 1: e.g. a CreateMission without an id, which a
    // server that died after taking it could not recognize) is not made again elsewhere either.
    const bool moved = servers.MoveOn(result.status, context);
    if (moved && rounds > 1 && moves + 1 < servers.size()) {
      ++moves;
      if (on_retry) on_retry(result.attempts, result.status, std::chrono::milliseconds(0));
      continue;
    }
    moves = 0;
    if (round >= rounds) return result;
    ++round;
    if (on_retry) on_retry(result.attempts, result.status, backoff);
    if (sleep) {
      sleep(backoff);
    } else {
      servers.AwaitServing(backoff);  // cut short when a server serves (several addresses)
    }
    backoff = std::min(policy.max_backoff, backoff * 2);
  }
}

}  // namespace sextant::clients
