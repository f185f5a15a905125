# sextant_client_common: how Sextant's clients reach sextantd (TLS, bearer tokens, SEXTANT_*
# environment). Only gRPC, no protobuf; connection_flags.h adds CLI11 flags (header only).
find_package(CLI11 CONFIG REQUIRED)
sextant_library(sextant_client_common
  SOURCES connection.cc
  DEPS gRPC::grpc++ CLI11::CLI11 absl::status absl::statusor absl::strings)

# The two clients link it. Their CMakeLists belong to others, so until each names
# sextant_client_common in its own target_link_libraries, it is linked from here once clients/
# has defined them (a repeated link is harmless when they do).
function(sextant_link_client_common)
  foreach(client sextant sextant-vehicle-sim)
    if(TARGET ${client})
      target_link_libraries(${client} PRIVATE sextant_client_common)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR}/clients CALL sextant_link_client_common)
