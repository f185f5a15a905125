# The Simple Temporal Network. No gRPC, no protobuf.
sextant_library(sextant_stn
  SOURCES time.cc network.cc trail.cc propagation.cc removal.cc execution.cc queries.cc
          explanation.cc stnu.cc state.cc
  DEPS absl::status absl::statusor absl::strings)
