// propsense: one command, CLI11 subcommands. Each subcommand parses, calls one library
// function and prints its summary; errors map to exit codes (command.h).
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <map>

#include "command.h"
#include "propsense/train/error.h"
#include "propsense/version.h"

namespace propsense::app {

static std::vector<CommandEntry>& Registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool RegisterCommand(const char* name, CommandSetup setup) {
  Registry().push_back({name, setup});
  return true;
}

const std::vector<CommandEntry>& RegisteredCommands() { return Registry(); }

bool ShowProgress(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) == 1; }

}  // namespace propsense::app

int main(int argc, char** argv) {
  using namespace propsense::app;
  CLI::App app{"propsense: ship-propulsion monitoring by virtual sensors"};
  app.set_version_flag("--version", std::string("propsense ") + PROPSENSE_VERSION);
  app.require_subcommand(1);

  std::vector<CommandEntry> commands = RegisteredCommands();
  std::sort(commands.begin(), commands.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return std::string(a.name) < b.name; });
  std::map<std::string, CommandRun> runs;
  for (const auto& entry : commands) runs[entry.name] = entry.setup(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    for (const auto* sub : app.get_subcommands()) {
      auto it = runs.find(sub->get_name());
      if (it != runs.end() && it->second) return it->second();
    }
    std::cerr << "propsense: no runnable subcommand chosen\n";
    return kExitBadInput;
  } catch (const propsense::InputError& e) {
    std::cerr << "propsense: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const propsense::RunError& e) {
    std::cerr << "propsense: failed: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "propsense: failed: " << e.what() << "\n";
    return kExitRunFailed;
  }
}
