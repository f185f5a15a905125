# sextantd end to end on loopback: goal-to-revised-plan latency, observation throughput, memory
# with 100 missions (Google Benchmark), and the load test (a program).
if(NOT TARGET sextant_server)
  return()
endif()
# The loopback scaffolding is shared with the tests (tests/support); built here too when the
# tests are not.
if(NOT TARGET sextant_test_support)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_BINARY_DIR}/bench/test_support)
endif()
sextant_library(sextant_bench_loopback
  SOURCES loopback.cc
  DEPS sextant_test_support sextant_server sextant_proto gRPC::grpc++ absl::status
       absl::statusor absl::strings)

sextant_benchmark(server_e2e_bench SOURCES e2e_bench.cc DEPS sextant_bench_loopback)
sextant_benchmark(server_memory_bench SOURCES memory_bench.cc DEPS sextant_bench_loopback)

add_executable(load_test load_test.cc)
target_link_libraries(load_test PRIVATE sextant_bench_loopback)
set_target_properties(load_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
sextant_target_options(load_test)
# Not yet a CTest: at its default pace the subscribers fall behind and are dropped past the
# event history (see the load test's output); to be registered once the load passes.

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/journal/CMakeLists.txt)
  add_subdirectory(journal)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/snapshot/CMakeLists.txt)
  add_subdirectory(snapshot)
endif()
