# TLS credentials and bearer-token roles for sextantd (gRPC, no protobuf). OpenSSL (libcrypto,
# which gRPC already links) hashes tokens and checks the TLS key pair before gRPC sees it.
find_package(OpenSSL REQUIRED)
find_package(spdlog CONFIG REQUIRED)
sextant_library(sextant_server_auth
  SOURCES authorizer.cc credentials.cc listen_address.cc roles.cc token_file.cc
  DEPS gRPC::grpc++ OpenSSL::Crypto spdlog::spdlog absl::status absl::statusor absl::strings)
