add_library(executive_test_fixtures STATIC auv_fixtures.cc random_plans.cc)
target_link_libraries(executive_test_fixtures PUBLIC sextant_mission_sim GTest::gtest)
sextant_target_options(executive_test_fixtures)

sextant_test(executive_test
  SOURCES
    auv_policy_test.cc
    differential_test.cc
    executive_test.cc
    policy_search_test.cc
    mission_sim_test.cc
  DEPS executive_test_fixtures sextant_mission_sim sextant_executive)
