sextant_test(plan_io_test
  SOURCES ipc_plan_test.cc plan_reader_test.cc validator_test.cc
  DEPS sextant_plan_io)
