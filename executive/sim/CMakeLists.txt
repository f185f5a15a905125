# The mission simulator (library + program) and the hand-built AUV plans it runs.
sextant_library(sextant_mission_sim
  SOURCES plan_builder.cc auv_plans.cc mission_sim.cc
  DEPS sextant_executive absl::flat_hash_map absl::status absl::statusor absl::strings absl::str_format)

# Planner missions and the replanner's hooks (goal insertion, off-plan end repair): apart, so
# that the simulator library itself does not link the planner.
sextant_library(sextant_mission_sim_pddl
  SOURCES pddl_mission.cc
  DEPS sextant_mission_sim sextant_replan sextant_pop sextant_pddl sextant_task)

find_package(CLI11 CONFIG QUIET)
add_executable(sextant-mission-sim main.cc)
target_link_libraries(sextant-mission-sim PRIVATE sextant_mission_sim_pddl)
if(CLI11_FOUND)
  target_link_libraries(sextant-mission-sim PRIVATE CLI11::CLI11)
endif()
set_target_properties(sextant-mission-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                     ${PROJECT_BINARY_DIR}/bin)
sextant_target_options(sextant-mission-sim)
