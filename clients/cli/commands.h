#ifndef SEXTANT_CLIENTS_CLI_COMMANDS_H_
#define SEXTANT_CLIENTS_CLI_COMMANDS_H_

// The subcommands of `sextant`. Each lives in its own <name>_command.cc and adds itself to the
// app with one Register call from main.cc. A command reports its exit status by calling
// ExitWith (task_loading.h); returning normally means success.

#include "CLI/CLI.hpp"

namespace sextant::cli {

// Exit statuses of the offline commands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;    // validate: the plan is invalid; solve: no plan found
inline constexpr int kExitBadInput = 2;  // unreadable or malformed input, bad usage

// sextant validate DOMAIN PROBLEM PLAN
void RegisterValidateCommand(CLI::App& app);
// sextant ground DOMAIN PROBLEM [--list facts|actions|all]
void RegisterGroundCommand(CLI::App& app);
// sextant solve DOMAIN PROBLEM [--time-limit S] (exit 3 unsolvable, 4 budget exhausted)
void RegisterSolveCommand(CLI::App& app);

}  // namespace sextant::cli

#endif  // SEXTANT_CLIENTS_CLI_COMMANDS_H_
