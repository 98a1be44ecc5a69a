// The registry of `rfm` sub-commands. Each command lives in its own file,
// declares its options in a table (option_table.hpp) and registers itself
// with RFM_REGISTER_COMMAND, so adding a command touches no other file.
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace rfm::cli {

/// Bad command-line usage: printed with a pointer to --help, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CommandSpec;
class ParsedArgs;

/// One way of calling a command, with its own option table. A command has
/// one mode, or several told apart by an option (`rfm fit --gcps` fits to
/// GCPs, `rfm fit --model` to a rigorous model).
struct CommandMode {
  const CommandSpec& (*spec)();
  int (*run)(const ParsedArgs& args);
  /// The option that selects this mode; nullptr for the default mode.
  const char* selector = nullptr;
};

struct Command {
  const char* name;
  const char* summary;
  std::vector<CommandMode> modes;
};

/// All registered commands, sorted by name.
const std::vector<Command>& commands();

/// The mode `args` select: the first whose selector is among the options
/// (before `--`), else the default one.
const CommandMode& mode_for(const Command& command, const std::vector<std::string>& args);

/// Parses `args` with the table of the selected mode and runs it; --help and
/// --version print to standard output and return 0. Errors propagate, with
/// the temporary name of standard input replaced by "standard input".
int run_command(const Command& command, const std::vector<std::string>& args);

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary, std::initializer_list<CommandMode> modes);
};

#define RFM_REGISTER_COMMAND(ident, name, summary, ...)                                  \
  static const ::rfm::cli::CommandRegistrar rfm_command_registrar_##ident(name, summary, \
                                                                          {__VA_ARGS__})

}  // namespace rfm::cli
