#include "commands.hpp"

#include <cpl_conv.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "option_table.hpp"
#include "rfm/util/error.hpp"
#include "rfm/version.hpp"
#include "standard_input.hpp"

namespace rfm::cli {

namespace {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}

bool selects(const std::string& arg, const char* selector) {
  const std::size_t n = std::strlen(selector);
  return arg.compare(0, n, selector) == 0 && (arg.size() == n || arg[n] == '=');
}
}  // namespace

CommandRegistrar::CommandRegistrar(const char* name, const char* summary,
                                   std::initializer_list<CommandMode> modes) {
  registry().push_back({name, summary, modes});
  std::sort(registry().begin(), registry().end(),
            [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
}

const std::vector<Command>& commands() {
  return registry();
}

const CommandMode& mode_for(const Command& command, const std::vector<std::string>& args) {
  for (const CommandMode& m : command.modes) {
    if (!m.selector) continue;
    for (const std::string& a : args) {
      if (a == "--") break;
      if (selects(a, m.selector)) return m;
    }
  }
  for (const CommandMode& m : command.modes)
    if (!m.selector) return m;
  return command.modes.front();
}

/// Parses `args` for `mode`; an option of another mode of the command is
/// refused with the option that selects that other mode named.
ParsedArgs parse_for_mode(const Command& command, const CommandMode& mode,
                          const std::vector<std::string>& args) {
  try {
    return parse_arguments(mode.spec(), args);
  } catch (const UnknownOptionError& e) {
    for (const CommandMode& other : command.modes) {
      if (&other == &mode) continue;
      const std::string name = e.option.substr(0, e.option.find('=', 1));
      bool known = false;
      for (const OptionGroup& g : other.spec().groups)
        for (const Option& o : g.options) known = known || o.is_named(name);
      if (!known) continue;
      if (mode.selector)
        throw UsageError(name + " does not go with " + mode.selector + " (see 'rfm " +
                         command.name + " " + mode.selector + " --help')");
      throw UsageError(name + " goes with " + other.selector + " (see 'rfm " + command.name + " " +
                       other.selector + " --help')");
    }
    throw;
  }
}

int run_command(const Command& command, const std::vector<std::string>& args) {
  const CommandMode& mode = mode_for(command, args);
  const ParsedArgs parsed = parse_for_mode(command, mode, args);
  if (parsed.help()) {
    std::fputs(format_help(mode.spec()).c_str(), stdout);
    return 0;
  }
  if (parsed.version()) {
    std::printf("rfm %s\n", rfm::library_version());
    return 0;
  }
  // Reading a /vsigzip/ input must not leave a .gz.properties file beside it.
  if (!CPLGetConfigOption("CPL_VSIL_GZIP_WRITE_PROPERTIES", nullptr))
    CPLSetConfigOption("CPL_VSIL_GZIP_WRITE_PROPERTIES", "NO");
  // Standard input read into memory lives as long as the command runs;
  // messages name it "standard input", not its temporary path.
  const StandardInputScope standard_input;
  try {
    return mode.run(parsed);
  } catch (const rfm::Error& e) {
    if (!standard_input.used()) throw;
    ErrorLocation where = e.location();
    where.file = standard_input.named(where.file);
    throw e.restated(where, standard_input.named(e.message()));
  } catch (const UsageError& e) {
    if (!standard_input.used()) throw;
    throw UsageError(standard_input.named(e.what()));
  }
}

}  // namespace rfm::cli
