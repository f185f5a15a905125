#ifndef SEXTANT_TESTS_CLIENTS_CLI_RUN_PROCESS_H_
#define SEXTANT_TESTS_CLIENTS_CLI_RUN_PROCESS_H_

#include <string>
#include <vector>

namespace sextant::cli::testing {

struct ProcessResult {
  int exit_code = -1;  // -1 if it did not exit normally
  std::string out;     // standard output
  std::string err;     // standard error
};

// Runs `argv` (argv[0] is the program path) with no shell, waits, and captures both streams.
ProcessResult RunProcess(const std::vector<std::string>& argv);

#ifdef SEXTANT_EXAMPLES_DIR
// The examples folder of the source tree.
inline const std::string kExamples = SEXTANT_EXAMPLES_DIR;
#endif

}  // namespace sextant::cli::testing

#endif  // SEXTANT_TESTS_CLIENTS_CLI_RUN_PROCESS_H_
