# sextant-vehicle-sim: a simulated vehicle bridge over the generated API.
find_package(CLI11 CONFIG REQUIRED)
add_executable(sextant-vehicle-sim main.cc ${PROJECT_SOURCE_DIR}/clients/cli/online_format.cc)
target_link_libraries(sextant-vehicle-sim PRIVATE sextant_proto CLI11::CLI11 absl::strings
                                                  absl::str_format absl::statusor
                                                  sextant_client_common sextant_task)
target_include_directories(sextant-vehicle-sim PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(sextant-vehicle-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
sextant_target_options(sextant-vehicle-sim)
