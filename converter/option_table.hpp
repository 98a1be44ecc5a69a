// The one grammar of every `rfm` sub-command. A command declares its options
// once, in a table (names, values, help); the parser and the --help text are
// both made from that table, so they cannot disagree.
//
// The conventions are GDAL's: an option may have several spellings
// (`-overwrite` and `--overwrite`, `-q` and `--quiet`); a value follows its
// option (`--gcps FILE`) or is attached with '=' (`--gcps=FILE`); an option
// may take several numbers (`-te XMIN YMIN XMAX YMAX`) or be repeated
// (`-co KEY=VALUE`); `--` ends the options, so a file named `-x.RPB` can come
// after it; `-` alone is a positional argument (standard input). Enumerated
// values are checked here, with the allowed list in the message.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace rfm::cli {

/// An option the table does not know (a UsageError naming it).
struct UnknownOptionError : UsageError {
  explicit UnknownOptionError(std::string spelled)
      : UsageError("unknown option '" + spelled + "'"), option(std::move(spelled)) {}
  std::string option;
};

enum class ValueKind {
  Flag,    ///< no value
  Text,    ///< any text (a path, a CRS, KEY=VALUE)
  Number,  ///< a finite number (locale-independent)
  Choice,  ///< one of a fixed list
};

/// One accepted value of an enumerated option, with other spellings that
/// mean the same (matched without regard to case).
struct Choice {
  std::string value;
  std::vector<std::string> aliases;
  Choice(const char* v) : value(v) {}  // NOLINT: a list of plain values reads best
  Choice(std::string v, std::vector<std::string> a) : value(std::move(v)), aliases(std::move(a)) {}
};

struct Option {
  std::vector<std::string> names;  ///< every spelling, e.g. {"-q", "--quiet"}
  ValueKind kind = ValueKind::Flag;
  std::string metavar;  ///< the values in the help, e.g. "XMIN YMIN XMAX YMAX"
  int count = 0;        ///< how many values follow the option
  bool repeatable = false;
  std::vector<Choice> choices;
  std::string help;

  /// The spelling used in messages: the first one.
  const std::string& name() const { return names.front(); }
  bool is_named(const std::string& spelling) const;
};

Option flag(std::vector<std::string> names, std::string help);
Option text(std::vector<std::string> names, std::string metavar, std::string help);
Option number(std::vector<std::string> names, std::string metavar, std::string help);
/// `count` numbers after the option; `metavar` names each, e.g. "MIN MAX".
Option numbers(std::vector<std::string> names, std::string metavar, int count, std::string help);
/// An enumerated value; `metavar` empty shows the choices as a|b|c.
Option choice(std::vector<std::string> names, std::string metavar, std::vector<Choice> choices,
              std::string help);
/// The same option, accepted any number of times (-o, -co, -wo).
Option repeated(Option o);

struct OptionGroup {
  std::string title;  ///< e.g. "Options", "GCP options"
  std::vector<Option> options;
};

/// Everything --help shows, and everything the parser accepts.
struct CommandSpec {
  std::string name;                ///< "ortho"
  std::vector<std::string> usage;  ///< what follows "rfm NAME " on each usage line
  std::string description;         ///< paragraphs, lines as written
  std::vector<OptionGroup> groups;
  std::string epilog;  ///< after the options (may be empty)
};

/// The options every command has besides its own: -h/--help, --version.
const OptionGroup& standard_options();

/// What the user gave, checked against the table.
class ParsedArgs {
 public:
  bool help() const { return help_; }
  bool version() const { return version_; }
  /// True when the flag or option (any spelling) was given.
  bool given(const std::string& name) const;
  bool flag(const std::string& name) const { return given(name); }
  /// The value of a one-value option; nullopt when absent. For a choice,
  /// the value as listed in the table (aliases and case resolved).
  std::optional<std::string> value(const std::string& name) const;
  /// Every value of a repeatable option, in order.
  std::vector<std::string> values(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;
  /// The numbers of a several-number option (-te: 4); empty when absent.
  std::vector<double> numbers(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  friend ParsedArgs parse_arguments(const CommandSpec&, const std::vector<std::string>&);
  struct Given {
    const Option* option;
    std::vector<std::string> values;
  };
  const Option& find(const std::string& name) const;
  std::vector<const Given*> all(const std::string& name) const;

  const CommandSpec* spec_ = nullptr;
  std::vector<Given> given_;
  std::vector<std::string> positionals_;
  bool help_ = false, version_ = false;
};

/// Parses `args` (the arguments after the command name) against `spec`;
/// UsageError for an unknown option, a missing or malformed value, a value
/// outside its choices, or an option given twice that is not repeatable.
/// -h/--help and --version anywhere before `--` win over everything else.
ParsedArgs parse_arguments(const CommandSpec& spec, const std::vector<std::string>& args);

/// The --help text: usage lines, description, every option of the table.
std::string format_help(const CommandSpec& spec);

/// True for an argument that is a number (a negative one is no option).
bool looks_like_number(const std::string& s);

/// Parses a finite number or throws UsageError naming `what`.
double parse_number(const std::string& text, const std::string& what);

}  // namespace rfm::cli
