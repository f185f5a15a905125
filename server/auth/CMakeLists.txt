# TLS credentials and bearer-token roles for sextantd (gRPC, no protobuf).
sextant_library(sextant_server_auth
  SOURCES authorizer.cc credentials.cc
  DEPS gRPC::grpc++ absl::status absl::statusor absl::strings)
