// Subcommand registration: each cmd_*.cpp defines one subcommand and registers it with a
// static CommandRegistrar, so adding a subcommand touches only its own file and the build list.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

namespace qscope::cli {

// Bad command-line input: reported as "qscope <cmd>: <flag> <value>: <why>", exit code 2.
class UsageError : public std::runtime_error {
 public:
  UsageError(const std::string& flag, const std::string& value, const std::string& why)
      : std::runtime_error(flag + " " + value + ": " + why) {}
  explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// Adds a subcommand's options and callback to `parent`.
using CommandSetup = std::function<void(CLI::App& parent)>;

struct CommandRegistrar {
  CommandRegistrar(const char* name, CommandSetup setup);
};

// Calls every registered setup in name order.
void AddRegisteredCommands(CLI::App& app);

}  // namespace qscope::cli
