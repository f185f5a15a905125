add_subdirectory(cli)
add_subdirectory(common)
add_subdirectory(python)
add_subdirectory(vehicle_sim)
add_subdirectory(web)
# The online subcommands against an in-process sextantd.
if(TARGET sextant AND TARGET sextant_server)
  sextant_test(sextant_online_cli_test SOURCES online_cli_test.cc cli/run_process.cc
    DEPS sextant_test_support sextant_server absl::strings)
  target_compile_definitions(sextant_online_cli_test PRIVATE
    SEXTANT_CLI_PATH="$<TARGET_FILE:sextant>"
    SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  target_include_directories(sextant_online_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(sextant_online_cli_test sextant)
endif()

# clients/common/retry.h: the retry loop, and request ids against an in-process sextantd.
if(TARGET sextant_server)
  sextant_test(sextant_client_retry_test SOURCES retry_test.cc
    DEPS sextant_client_common sextant_test_support sextant_server sextant_proto absl::strings)
endif()
