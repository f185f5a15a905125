sextant_test(pddl_test
  SOURCES ground_test.cc ground_rules_test.cc errors_test.cc parse_test.cc names_test.cc files_test.cc lexer_test.cc rational_test.cc resolution_test.cc
  DEPS sextant_pddl)
target_compile_definitions(pddl_test PRIVATE SEXTANT_PDDL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
