#include "cli/command.h"

#include <map>

namespace qscope::cli {
namespace {

std::map<std::string, CommandSetup>& Registry() {
  static std::map<std::string, CommandSetup> registry;
  return registry;
}

}  // namespace

CommandRegistrar::CommandRegistrar(const char* name, CommandSetup setup) {
  Registry()[name] = std::move(setup);
}

void AddRegisteredCommands(CLI::App& app) {
  for (auto& [name, setup] : Registry()) setup(app);
}

}  // namespace qscope::cli
