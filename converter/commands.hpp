// The registry of `rfm` sub-commands. Each command lives in its own file and
// registers itself with RFM_REGISTER_COMMAND, so adding a command touches no
// other file.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rfm::cli {

/// Bad command-line usage: printed with a pointer to --help, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

/// All registered commands, sorted by name.
const std::vector<Command>& commands();

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary,
                   int (*run)(const std::vector<std::string>&));
};

#define RFM_REGISTER_COMMAND(ident, name, summary, fn) \
  static const ::rfm::cli::CommandRegistrar rfm_command_registrar_##ident(name, summary, fn)

}  // namespace rfm::cli
