#include "clients/common/connection.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/client_interceptor.h"

namespace sextant::clients {
namespace {

void FromEnv(const char* name, std::string* value) {
  if (const char* v = std::getenv(name); v != nullptr && *v != '\0') *value = v;
}

absl::StatusOr<std::string> ReadFile(const std::string& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(absl::StrCat(std::string(what), " '", path,
                                                   "': cannot read: ", std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    return absl::InvalidArgumentError(
        absl::StrCat(std::string(what), " '", path, "': cannot read"));
  }
  return text.str();
}

// Adds the bearer token to the initial metadata of every call on the channel.
class BearerInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit BearerInterceptor(std::shared_ptr<const std::string> value) : value_(std::move(value)) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      std::multimap<std::string, std::string>* metadata = methods->GetSendInitialMetadata();
      if (metadata->count("authorization") == 0) metadata->emplace("authorization", *value_);
    }
    methods->Proceed();
  }

 private:
  std::shared_ptr<const std::string> value_;
};

class BearerInterceptorFactory final
    : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerInterceptorFactory(std::shared_ptr<const std::string> value)
      : value_(std::move(value)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo*) override {
    return new BearerInterceptor(value_);
  }

 private:
  std::shared_ptr<const std::string> value_;
};

}  // namespace

Connection Connection::FromEnvironment() {
  Connection c;
  FromEnv("SEXTANT_SERVER", &c.server);
  FromEnv("SEXTANT_TOKEN", &c.token);
  FromEnv("SEXTANT_TOKEN_FILE", &c.token_file);
  FromEnv("SEXTANT_CA_CERT", &c.ca_file);
  FromEnv("SEXTANT_TLS_SERVER_NAME", &c.tls_server_name);
  return c;
}

absl::StatusOr<std::string> ResolveToken(const Connection& c) {
  if (!c.token.empty() && !c.token_file.empty()) {
    return absl::InvalidArgumentError(
        "a token (--token / SEXTANT_TOKEN) and a token file (--token-file / SEXTANT_TOKEN_FILE) "
        "are both given; give one");
  }
  if (c.token_file.empty()) return c.token;
  absl::StatusOr<std::string> text =
      ReadFile(c.token_file, "token file (--token-file / SEXTANT_TOKEN_FILE)");
  if (!text.ok()) return text.status();
  std::istringstream lines(*text);
  std::string line;
  while (std::getline(lines, line)) {
    absl::string_view t = absl::StripAsciiWhitespace(line);
    if (t.empty()) continue;
    if (t.find_first_of(" \t") != absl::string_view::npos) {
      // E.g. a line copied from the server's token file ("ROLE TOKEN"); never quoted.
      return absl::InvalidArgumentError(absl::StrCat(
          "token file (--token-file / SEXTANT_TOKEN_FILE) '", c.token_file,
          "': the first line holds more than one word; it must hold the token alone"));
    }
    return std::string(t);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "token file (--token-file / SEXTANT_TOKEN_FILE) '", c.token_file, "' is empty"));
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const Connection& c) {
  if (c.server.find(',') != std::string::npos) {
    // gRPC would take "a:1,b:2" as one (unresolvable) name and fail on every call.
    return absl::InvalidArgumentError(absl::StrCat(
        "server '", c.server, "' lists several addresses; this program takes one"));
  }
  absl::StatusOr<std::string> token = ResolveToken(c);
  if (!token.ok()) return token.status();
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  grpc::ChannelArguments args;
  // gRPC's defaults wait up to 20 s between reconnection attempts (and 30 s before resolving
  // the name again): a vehicle bridge would sit seconds behind a sextantd that restarted. Retry
  // the connection quickly and often instead (a loopback or ship LAN link).
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
  args.SetInt(GRPC_ARG_DNS_MIN_TIME_BETWEEN_RESOLUTIONS_MS, 500);
  if (!c.ca_file.empty()) {
    absl::StatusOr<std::string> ca = ReadFile(c.ca_file, "CA certificate (--ca-cert / SEXTANT_CA_CERT)");
    if (!ca.ok()) return ca.status();
    if (ca->find("-----BEGIN CERTIFICATE-----") == std::string::npos) {
      return absl::InvalidArgumentError(absl::StrCat(
          "CA certificate (--ca-cert / SEXTANT_CA_CERT) '", c.ca_file, "' holds no PEM certificate"));
    }
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = *ca;
    credentials = grpc::SslCredentials(ssl);
    if (!c.tls_server_name.empty()) args.SetSslTargetNameOverride(c.tls_server_name);
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  if (token->empty()) return grpc::CreateCustomChannel(c.server, credentials, args);
  auto value = std::make_shared<const std::string>(absl::StrCat("Bearer ", *token));
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<BearerInterceptorFactory>(std::move(value)));
  return grpc::experimental::CreateCustomChannelWithInterceptors(c.server, credentials, args,
                                                                 std::move(interceptors));
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannelFromEnvironment(
    const std::string& server) {
  Connection c = Connection::FromEnvironment();
  c.server = server;
  return MakeChannel(c);
}

void Authorize(grpc::ClientContext* context, std::string_view token) {
  if (!token.empty()) context->AddMetadata("authorization", absl::StrCat("Bearer ", std::string(token)));
}

}  // namespace sextant::clients
