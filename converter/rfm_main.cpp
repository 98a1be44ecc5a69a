// `rfm`: the command-line front end. Sub-commands register themselves in
// commands.hpp and parse their options with option_table.hpp; this file only
// dispatches and turns errors into exit codes.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "error_output.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/temporary_files.hpp"
#include "rfm/version.hpp"

namespace {

void print_usage(FILE* out) {
  std::fprintf(out,
               "Usage: rfm <command> [options]\n\n"
               "Commands:\n");
  for (const rfm::cli::Command& c : rfm::cli::commands())
    std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\nRun 'rfm <command> --help' for the options of a command. Options follow\n"
               "GDAL's conventions (-overwrite or --overwrite, --opt=value, -- ends the\n"
               "options, -q, --json); '-' reads standard input; /vsizip/, /vsicurl/ and the\n"
               "other GDAL virtual file systems work for every input (docs/cli.md).\n");
}

}  // namespace

int main(int argc, char** argv) {
  // No command is a usage error (exit 2), like an unknown one.
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_usage(stdout);
    return 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("rfm %s\n", rfm::library_version());
    return 0;
  }
  // A SIGTERM, SIGINT or SIGHUP removes the temporary outputs of the job.
  rfm::remove_temporary_files_on_signals();
  const std::string name = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const rfm::cli::Command& c : rfm::cli::commands()) {
    if (name != c.name) continue;
    try {
      return rfm::cli::run_command(c, args);
    } catch (const rfm::cli::UsageError& e) {
      return rfm::cli::report_usage_error(c.name, e, rfm::cli::wants_json(args));
    } catch (const rfm::Error& e) {
      return rfm::cli::report_error(c.name, e, rfm::cli::wants_json(args));
    } catch (const std::exception& e) {
      return rfm::cli::report_internal_error(c.name, e, rfm::cli::wants_json(args));
    }
  }
  std::fprintf(stderr, "rfm: unknown command '%s'\n\n", name.c_str());
  print_usage(stderr);
  return 2;
}
