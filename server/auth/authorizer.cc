#include "server/auth/authorizer.h"

namespace sextant::server {
namespace {

class AllowAll final : public Authorizer {
 public:
  absl::Status Check(const grpc::ServerContextBase&, std::string_view) const override {
    return absl::OkStatus();
  }
};

}  // namespace

absl::StatusOr<std::shared_ptr<const Authorizer>> Authorizer::FromOptions(
    const ServerOptions& options) {
  if (!options.token_file.empty()) {
    return absl::UnimplementedError("--token-file: tokens are not supported yet");
  }
  return std::make_shared<AllowAll>();
}

}  // namespace sextant::server
