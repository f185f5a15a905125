# clients/common/server_set.h: several sextantd addresses, against in-process servers, a port
# with no server and test-made standbys (health NOT_SERVING, UNAVAILABLE + sextant-leader).
if(TARGET sextant_server)
  sextant_test(sextant_client_server_set_test SOURCES server_set_test.cc
    DEPS sextant_client_common sextant_test_support sextant_server sextant_proto absl::strings)
endif()

# `sextant` and `sextant-vehicle-sim` given "A,B" against real sextantd processes: a dead first
# address; a kill -9 of A and B started on another port with the same data dir (no gap, no
# duplicate, an input applied once, the mission completed). Process handling in Python
# (tests/clients/python/support.py).
if(TARGET sextant AND TARGET sextant-vehicle-sim AND TARGET sextantd)
  add_test(NAME sextant_cli_failover
           COMMAND /usr/bin/python3 -m unittest -v test_failover_cli
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(sextant_cli_failover PROPERTIES TIMEOUT 300 LABELS python ENVIRONMENT
    "PYTHONDONTWRITEBYTECODE=1;SEXTANT_SOURCE_DIR=${PROJECT_SOURCE_DIR};SEXTANTD=$<TARGET_FILE:sextantd>;SEXTANT_CLI=$<TARGET_FILE:sextant>;SEXTANT_VEHICLE_SIM=$<TARGET_FILE:sextant-vehicle-sim>")
endif()
