cmake_minimum_required(VERSION 3.25)
project(sextant VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEXTANT_SANITIZE "Build everything with ASan+UBSan" OFF)
option(SEXTANT_WERROR "Treat warnings in Sextant's own code as errors" ON)
option(SEXTANT_BUILD_TESTS "Build the tests" ON)
option(SEXTANT_BUILD_BENCH "Build the benchmarks" ON)
# Compiles each target's sources in batches (one compiler run per batch): the same headers
# (gRPC, protobuf, Abseil, GoogleTest) are parsed and their inline code generated once per
# batch instead of once per file. scripts/test.sh turns it on; editing one file then rebuilds
# its batch, so it stays off by default for day-to-day work.
option(SEXTANT_UNITY_BUILD "Compile sources in batches (faster full builds)" OFF)

if(SEXTANT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ (std::function in
  # std::regex) once the sanitizers instrument the code; the normal build keeps the warning.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

if(SEXTANT_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
  # In a batch every source is an included file, and GCC then warns about lambdas capturing
  # types of a source's anonymous namespace, which is fine in a .cc file.
  add_compile_options(-Wno-subobject-linkage)
endif()

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED COMPONENTS graph)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
if(SEXTANT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(SEXTANT_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()

include(cmake/SextantTargets.cmake)

# Dependencies point one way: stn <- planner <- executive <- server; clients use the API.
foreach(dir proto stn planner executive server clients)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(SEXTANT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SEXTANT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
