# sextant_client_common: how Sextant's clients reach sextantd (TLS, bearer tokens, SEXTANT_*
# environment) and retry calls without applying an input twice (request ids, retry.h), across
# several sextantd of which one serves (server_set.h). Only gRPC, no protobuf;
# connection_flags.h adds CLI11 flags (header only).
find_package(CLI11 CONFIG REQUIRED)
sextant_library(sextant_client_common
  SOURCES connection.cc retry.cc server_set.cc
  DEPS gRPC::grpc++ CLI11::CLI11 absl::status absl::statusor absl::strings)
