# Restart time with and without mission snapshots (a program: prints its figures).
add_executable(restart_bench restart_bench.cc)
target_link_libraries(restart_bench PRIVATE sextant_server sextant_server_journal sextant_proto
  spdlog::spdlog absl::strings)
target_compile_definitions(restart_bench PRIVATE
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
set_target_properties(restart_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
sextant_target_options(restart_bench)
