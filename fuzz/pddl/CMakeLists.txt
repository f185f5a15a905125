# libFuzzer target for the PDDL front end (LoadTask on arbitrary bytes). OFF by default; it needs
# clang. fuzz/pddl/run.sh configures this folder as a project of its own with clang++-14 (so
# that the library is instrumented too and no other part of the tree is needed) and runs it.
# It also works as a subdirectory of the main project when SEXTANT_PDDL_FUZZ is ON.
if(NOT DEFINED PROJECT_NAME)
  cmake_minimum_required(VERSION 3.25)
  project(sextant_pddl_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  option(SEXTANT_WERROR "Treat warnings in Sextant's own code as errors" ON)
  option(SEXTANT_PDDL_FUZZ "Build the PDDL fuzz target" ON)
  get_filename_component(SEXTANT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  # Instrument everything of ours (coverage for the fuzzer, ASan + UBSan for the bugs).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  find_package(Threads REQUIRED)
  find_package(absl CONFIG REQUIRED)
  set(PROJECT_SOURCE_DIR ${SEXTANT_ROOT})
  include(${SEXTANT_ROOT}/cmake/SextantTargets.cmake)
  add_subdirectory(${SEXTANT_ROOT}/stn stn)
  sextant_library(sextant_task SOURCES ${SEXTANT_ROOT}/planner/task.cc ${SEXTANT_ROOT}/planner/time_text.cc
                  DEPS sextant_stn absl::int128 absl::strings)
  add_subdirectory(${SEXTANT_ROOT}/planner/pddl pddl)
else()
  option(SEXTANT_PDDL_FUZZ "Build the PDDL fuzz target (needs clang)" OFF)
endif()

if(SEXTANT_PDDL_FUZZ)
  add_executable(pddl_fuzz load_fuzz.cc)
  target_link_libraries(pddl_fuzz PRIVATE sextant_pddl)
  target_compile_options(pddl_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(pddl_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  sextant_target_options(pddl_fuzz)
endif()
