# The Simple Temporal Network. No gRPC, no protobuf.
sextant_library(sextant_stn SOURCES time.cc DEPS absl::status absl::statusor absl::strings)
