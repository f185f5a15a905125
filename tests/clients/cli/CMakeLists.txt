# Runs the built `sextant` binary as a process on the examples.
if(NOT TARGET sextant)
  return()
endif()
sextant_test(sextant_cli_test SOURCES cli_test.cc examples_test.cc run_process.cc DEPS absl::strings)
target_compile_definitions(sextant_cli_test PRIVATE
  SEXTANT_CLI_PATH="$<TARGET_FILE:sextant>"
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_include_directories(sextant_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(sextant_cli_test sextant)
