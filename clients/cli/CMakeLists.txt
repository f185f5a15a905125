# `sextant`, the command-line client. Each subcommand lives in its own *_command.cc and is
# registered from main.cc (see commands.h).
find_package(CLI11 CONFIG REQUIRED)

if(NOT TARGET sextant_pddl)
  message(STATUS "sextant CLI: planner/pddl (sextant_pddl) is not there yet; not building it")
  return()
endif()

# What the online subcommands print (tables, Gantt, dot, SVG): protobuf messages in, text out.
# A library of its own so that its tests need no server and no gRPC.
sextant_library(sextant_cli_format
  SOURCES online_format.cc plan_svg.cc
  DEPS sextant_proto sextant_task absl::status absl::statusor absl::strings absl::str_format)

add_executable(sextant
  main.cc
  task_loading.cc
  validate_command.cc
  ground_command.cc
  solve_command.cc
  online_commands.cc
)
target_link_libraries(sextant PRIVATE sextant_pddl sextant_pddl3 sextant_plan_io sextant_pop CLI11::CLI11
                                      sextant_proto sextant_mission_file sextant_cli_format
                                      sextant_client_common
                                      absl::status absl::statusor absl::strings)
target_include_directories(sextant PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(sextant PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
sextant_target_options(sextant)
