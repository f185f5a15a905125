// sextant: Sextant's command-line client.
//
// Every subcommand lives in its own <name>_command.cc and registers itself here; to add one,
// declare its Register function in commands.h, add one line below and its source to
// clients/cli/CMakeLists.txt.

#include <iostream>

#include "CLI/CLI.hpp"
#include "clients/cli/commands.h"
#include "clients/cli/online_commands.h"

int main(int argc, char** argv) {
  CLI::App app{"sextant: temporal planning and plan execution"};
  app.require_subcommand(1);

  sextant::cli::RegisterValidateCommand(app);
  sextant::cli::RegisterGroundCommand(app);
  sextant::cli::RegisterSolveCommand(app);
  sextant::cli::RegisterOnlineCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    // A command's own exit status passes through; a usage error is bad input.
    if (e.get_name() == "RuntimeError" || code == 0) return code;
    return sextant::cli::kExitBadInput;
  }
  return sextant::cli::kExitOk;
}
