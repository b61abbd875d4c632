#pragma once
// Subcommand registry: each <name>_command.cc registers itself with PROPSENSE_REGISTER_COMMAND,
// so adding a command touches no shared file. A command's setup adds its CLI11 subcommand and
// returns the function main() runs when that subcommand was chosen.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace propsense::app {

// Exit codes: 0 ok, 1 run failed, 2 bad usage or bad input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

using CommandRun = std::function<int()>;
using CommandSetup = CommandRun (*)(CLI::App& parent);

struct CommandEntry {
  const char* name;
  CommandSetup setup;
};

bool RegisterCommand(const char* name, CommandSetup setup);
const std::vector<CommandEntry>& RegisteredCommands();

// True when standard error is a terminal and --quiet was not given: show progress.
bool ShowProgress(bool quiet);

}  // namespace propsense::app

#define PROPSENSE_REGISTER_COMMAND(name, setup) \
  static const bool propsense_registered_##setup = ::propsense::app::RegisterCommand(name, setup)
