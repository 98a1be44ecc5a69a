// `rfm`: the command-line front end. Sub-commands register themselves in
// commands.hpp; this file only dispatches and turns errors into exit codes.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"
#include "error_output.hpp"
#include "rfm/util/error.hpp"
#include "rfm/version.hpp"

namespace {

void print_usage(FILE* out) {
  std::fprintf(out,
               "Usage: rfm <command> [options]\n\n"
               "Commands:\n");
  for (const rfm::cli::Command& c : rfm::cli::commands())
    std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out, "\nRun 'rfm <command> --help' for the options of a command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 1 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("rfm %s\n", rfm::library_version());
    return 0;
  }
  const std::string name = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const rfm::cli::Command& c : rfm::cli::commands()) {
    if (name != c.name) continue;
    try {
      return c.run(args);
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
