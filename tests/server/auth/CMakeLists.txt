# Tests of server/auth (TLS credentials, bearer tokens and roles) and clients/common.
if(NOT TARGET sextant_server)
  return()
endif()
# Imported targets are visible only below the directory that found them (server/ does).
find_package(spdlog CONFIG REQUIRED)
sextant_test(server_auth_test
  SOURCES token_file_test.cc roles_test.cc listen_address_test.cc
  DEPS sextant_server_auth sextant_proto)
# An in-process sextantd over TLS with a test CA made by the openssl command at test time.
# Leak detection off: this test has not yet been run under LeakSanitizer (the other in-process
# server tests run with it since the MissionHost shutdown leak was fixed).
sextant_test(server_auth_tls_test
  SOURCES tls_server_test.cc test_pki.cc
  DEPS sextant_server sextant_client_common sextant_proto spdlog::spdlog
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
target_compile_definitions(server_auth_tls_test PRIVATE
  SEXTANT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
