# sextant_client (clients/python) with `python -m unittest`: the package as built into the build
# tree (target sextant_python_client) against a real sextantd, the example bridge on the paper
# mission, the type check (mypy), and `pip install` into a venv. Debian's Python with python3-grpcio / python3-protobuf.
if(NOT TARGET sextant_python_client)
  return()
endif()
execute_process(COMMAND ${SEXTANT_PYTHON} -c "import grpc, google.protobuf"
                RESULT_VARIABLE python_has_grpc OUTPUT_QUIET ERROR_QUIET)
if(NOT python_has_grpc EQUAL 0)
  message(STATUS "Python client tests skipped: ${SEXTANT_PYTHON} cannot import grpc "
                 "(install python3-grpcio python3-protobuf: scripts/setup.sh)")
  return()
endif()

set(environment
  PYTHONPATH=${SEXTANT_PYTHON_CLIENT_DIR}
  PYTHONDONTWRITEBYTECODE=1
  SEXTANT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  SEXTANT_PYTHON=${SEXTANT_PYTHON}
  SEXTANTD=$<TARGET_FILE:sextantd>)
# NAME MODULE [TIMEOUT]: one CTest per test module, so that ctest -j runs them side by side.
function(sextant_python_test name module timeout)
  add_test(NAME ${name} COMMAND ${SEXTANT_PYTHON} -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${environment}" TIMEOUT ${timeout}
                       LABELS python)
endfunction()

sextant_python_test(python_client_offline test_offline 60)
# mypy --strict on the package and examples/python (clients/python/pyproject.toml), and on a
# user's script. mypy is Debian's package mypy (scripts/setup.sh): required, not skipped.
sextant_python_test(python_client_types test_types 300)
if(TARGET sextantd)
  sextant_python_test(python_client_server test_server 120)
  sextant_python_test(python_client_bridge test_bridge 300)
  sextant_python_test(python_client_failover test_failover 300)
endif()
sextant_python_test(python_client_pip_install test_pip_install 300)
