# libFuzzer targets for the server's mission layer (no gRPC service, no network):
#   request_fuzz: a byte-driven sequence of AddGoal / ChangeGoal / CancelGoal /
#                 ReportObservation / AdvanceClock requests applied to a Mission created from the
#                 AUV example (examples/auv/experiment-200.pddl); every refusal must leave the
#                 mission exactly as it was.
#   config_fuzz:  the mission configuration parser (protobuf text format, mission_file.h) on
#                 arbitrary bytes, and Mission::Create's checks of what it parsed.
# fuzz/server/run.sh configures this folder as a project of its own with clang++-14, so that
# our code and the generated protobuf code are instrumented (Debian's libprotobuf is linked as
# it is), and runs both targets.
cmake_minimum_required(VERSION 3.25)
project(sextant_server_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
option(SEXTANT_WERROR "Treat warnings in Sextant's own code as errors" ON)
get_filename_component(SEXTANT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=all)
add_link_options(-fsanitize=address,undefined)
find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED COMPONENTS graph)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)  # the generated sextant.grpc.pb.cc of sextant_proto
set(PROJECT_SOURCE_DIR ${SEXTANT_ROOT})
include(${SEXTANT_ROOT}/cmake/SextantTargets.cmake)
add_subdirectory(${SEXTANT_ROOT}/proto proto)
add_subdirectory(${SEXTANT_ROOT}/stn stn)
add_subdirectory(${SEXTANT_ROOT}/planner planner)
add_subdirectory(${SEXTANT_ROOT}/executive executive)

# The mission layer of server/ (its CMakeLists also builds the gRPC service and sextantd).
sextant_library(sextant_server_mission_fuzz
  SOURCES ${SEXTANT_ROOT}/server/time_codec.cc ${SEXTANT_ROOT}/server/proto_convert.cc
          ${SEXTANT_ROOT}/server/mission.cc ${SEXTANT_ROOT}/server/mission_snapshot.cc
          ${SEXTANT_ROOT}/server/snapshot.cc
          ${SEXTANT_ROOT}/server/plan_reviser.cc ${SEXTANT_ROOT}/server/mission_file.cc
  DEPS sextant_proto sextant_executive sextant_pddl sextant_pop sextant_plan_io sextant_replan
       absl::status absl::statusor absl::strings absl::int128)

foreach(target request_fuzz config_fuzz)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE sextant_server_mission_fuzz)
  target_compile_definitions(${target} PRIVATE SEXTANT_EXAMPLES_DIR="${SEXTANT_ROOT}/examples")
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  sextant_target_options(${target})
endforeach()
