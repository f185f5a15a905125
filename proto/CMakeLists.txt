# The public API (sextant.v1): generated protobuf and gRPC C++ code in the library
# `sextant_proto`. protoc runs through an explicit command (CMake's protobuf_generate derives
# output paths awkwardly on this CMake): outputs land in ${CMAKE_CURRENT_BINARY_DIR}, so that
# includes read "sextant/v1/sextant.pb.h".
set(SEXTANT_PROTOS sextant/v1/sextant.proto sextant/v1/snapshot.proto)
set(SEXTANT_PROTO_SRCS)
foreach(proto ${SEXTANT_PROTOS})
  get_filename_component(dir ${proto} DIRECTORY)
  get_filename_component(stem ${proto} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${dir}/${stem})
  add_custom_command(
    OUTPUT ${out}.pb.cc ${out}.pb.h ${out}.grpc.pb.cc ${out}.grpc.pb.h
    COMMAND protobuf::protoc
      -I ${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${CMAKE_CURRENT_BINARY_DIR}
      --grpc_out=${CMAKE_CURRENT_BINARY_DIR}
      --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
      ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${proto}"
    VERBATIM)
  list(APPEND SEXTANT_PROTO_SRCS ${out}.pb.cc ${out}.grpc.pb.cc)
endforeach()

add_library(sextant_proto STATIC ${SEXTANT_PROTO_SRCS})
# Generated files each define the same file-scope tables (schemas, file_default_instances):
# they cannot share a unity batch.
set_target_properties(sextant_proto PROPERTIES UNITY_BUILD OFF)
# SYSTEM: generated code is not held to our warning flags.
target_include_directories(sextant_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(sextant_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# The .proto files, for clients that load them at run time (reflection-less tools, Node).
set(SEXTANT_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
