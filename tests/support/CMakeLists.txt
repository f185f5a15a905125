# sextant_test_support: what the tests and benchmarks against an in-process sextantd share
# (loopback.h: server options, example missions, stubs, a stream subscriber).
if(NOT TARGET sextant_server)
  return()
endif()
sextant_library(sextant_test_support
  SOURCES loopback.cc
  DEPS sextant_server sextant_mission_file sextant_proto gRPC::grpc++ absl::status
       absl::statusor absl::strings)
target_compile_definitions(sextant_test_support PRIVATE
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
