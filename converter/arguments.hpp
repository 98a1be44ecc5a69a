// A small command-line reader shared by the sub-commands: options in GDAL's
// style (`--name value`, `-name value`, flags), positionals in order, and
// UsageError messages that name the option and what it expects.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace rfm::cli {

class Arguments {
 public:
  explicit Arguments(std::vector<std::string> args) : args_(std::move(args)) {}

  /// True (and consumed) when any of `names` is present as a flag.
  bool flag(std::initializer_list<const char*> names);
  /// The value after the option, consumed; nullopt when absent.
  std::optional<std::string> value(std::initializer_list<const char*> names);
  /// Every value of a repeatable option, consumed.
  std::vector<std::string> values(std::initializer_list<const char*> names);
  /// Like value(), parsed as a finite number.
  std::optional<double> number(std::initializer_list<const char*> names);
  /// The remaining arguments, after all options were consumed; an unknown
  /// option (starting with '-' and not a number) is a UsageError.
  std::vector<std::string> positionals();

 private:
  std::vector<std::string> args_;
};

/// Parses a finite number or throws UsageError naming `what`.
double parse_number(const std::string& text, const std::string& what);

}  // namespace rfm::cli
