# The journal's costs: durable append latency (p50/p99) and restart (replay) time.
if(NOT TARGET sextant_server)
  return()
endif()
sextant_benchmark(journal_bench SOURCES journal_bench.cc
  DEPS sextant_server sextant_server_journal sextant_proto absl::strings)
target_compile_definitions(journal_bench PRIVATE
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
