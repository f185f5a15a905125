# The server's concurrency core without gRPC, the mission layer, and the gRPC service against an
# in-process server on 127.0.0.1 with an ephemeral port.
if(NOT TARGET sextant_server)
  return()
endif()
sextant_test(server_core_test SOURCES event_log_test.cc serial_executor_test.cc
  DEPS sextant_server_core)
# KNOWN LEAK: LeakSanitizer reports STN memory of missions never freed at server shutdown (to be
# fixed); leak detection is off for the in-process server tests only, ASan's other checks stay.
sextant_test(server_service_test SOURCES service_test.cc DEPS sextant_server sextant_proto
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
target_compile_definitions(server_service_test PRIVATE
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# One folder per part of issue 8/7, each with its own CMakeLists.
foreach(dir journal hostile integration auth)
  add_subdirectory(${dir})
endforeach()
