sextant_test(pop_test
  SOURCES
    path_stn_test.cc
    numeric_test.cc
    metric_test.cc
    plan_builder_test.cc
    search_test.cc
    relaxed_plan_test.cc
    compiled_task_test.cc
    auv_test.cc
    refine_test.cc
    ipc_style_test.cc
    rational_durations_test.cc
    coverage_test.cc
    timed_reach_test.cc
    required_concurrency_test.cc
    tie_breaking_test.cc
    zero_slack_test.cc
    differential_test.cc
    eliminate_test.cc
    compression_test.cc
    goal_order_test.cc
    makespan_order_test.cc
    test_util.cc
  DEPS sextant_pop sextant_pddl sextant_plan_io)
target_compile_definitions(pop_test PRIVATE SEXTANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# PDDL3 (issue 25 §3): each constraint of examples/features/pddl3-patrol changes the plan, the
# compiled plan meets it, preferences are met by weight.
if(TARGET sextant_pddl3)
  sextant_test(pddl3_test SOURCES pddl3_test.cc DEPS sextant_pddl3 sextant_pop sextant_pddl sextant_plan_io)
  target_compile_definitions(pddl3_test PRIVATE SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()
