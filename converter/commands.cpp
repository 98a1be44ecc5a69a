#include "commands.hpp"

#include <algorithm>
#include <cstring>

namespace rfm::cli {

namespace {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}
}  // namespace

CommandRegistrar::CommandRegistrar(const char* name, const char* summary,
                                   int (*run)(const std::vector<std::string>&)) {
  registry().push_back({name, summary, run});
  std::sort(registry().begin(), registry().end(),
            [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
}

const std::vector<Command>& commands() {
  return registry();
}

}  // namespace rfm::cli
