# sextant_client, the Python client package, in the build tree for the tests
# (tests/clients/python): its sources copied to ${SEXTANT_PYTHON_CLIENT_DIR}/sextant_client and
# the gRPC stubs generated next to them from the proto with Debian's protoc and
# grpc_python_plugin (build_stubs.py, what `pip install clients/python` runs too). Put
# ${SEXTANT_PYTHON_CLIENT_DIR} on PYTHONPATH to import it.
set(SEXTANT_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python with grpcio and protobuf (Debian's python3-grpcio, python3-protobuf)")
set(SEXTANT_PYTHON_CLIENT_DIR ${CMAKE_CURRENT_BINARY_DIR}/site CACHE INTERNAL "")

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sextant_client/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/sextant_client/py.typed)
set(package ${SEXTANT_PYTHON_CLIENT_DIR}/sextant_client)
set(stubs ${package}/v1/__init__.py ${package}/v1/sextant_pb2.py ${package}/v1/sextant_pb2_grpc.py)
add_custom_command(
  OUTPUT ${stubs} ${package}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${package}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${package}
  COMMAND ${CMAKE_COMMAND} -E copy ${sources} ${package}
  COMMAND ${SEXTANT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/build_stubs.py ${package}
    --proto-dir ${PROJECT_SOURCE_DIR}/proto
    --protoc $<TARGET_FILE:protobuf::protoc>
    --plugin $<TARGET_FILE:gRPC::grpc_python_plugin>
  DEPENDS ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/build_stubs.py
          ${PROJECT_SOURCE_DIR}/proto/sextant/v1/sextant.proto
  COMMENT "sextant_client: Python package and gRPC stubs"
  VERBATIM)
add_custom_target(sextant_python_client ALL DEPENDS ${stubs})
