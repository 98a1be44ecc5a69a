#include "option_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"

namespace rfm::cli {

namespace {

/// "a, b or c".
std::string spoken_list(const std::vector<Choice>& choices) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) out += i + 1 == choices.size() ? " or " : ", ";
    out += choices[i].value;
  }
  return out;
}

std::string metavar_of(const Option& o) {
  if (!o.metavar.empty() || o.kind != ValueKind::Choice) return o.metavar;
  std::string out;
  for (const Choice& c : o.choices) out += (out.empty() ? "" : "|") + c.value;
  return out;
}

/// What follows a missing value: "FILE", "4 values: XMIN YMIN XMAX YMAX".
std::string expected_values(const Option& o) {
  const std::string m = metavar_of(o);
  if (o.count == 1) return "a value (" + m + ")";
  return std::to_string(o.count) + " values: " + m;
}

const Option* find_option(const CommandSpec& spec, const std::string& spelling) {
  for (const OptionGroup& g : spec.groups)
    for (const Option& o : g.options)
      if (o.is_named(spelling)) return &o;
  for (const Option& o : standard_options().options)
    if (o.is_named(spelling)) return &o;
  return nullptr;
}

/// The option an argument names, and the value attached with '='.
const Option* match(const CommandSpec& spec, const std::string& arg,
                    std::optional<std::string>& attached) {
  attached.reset();
  if (const Option* o = find_option(spec, arg)) return o;
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos || eq < 2) return nullptr;
  const Option* o = find_option(spec, arg.substr(0, eq));
  if (o) attached = arg.substr(eq + 1);
  return o;
}

/// Checks one value of `o` as typed after `spelled`; returns it normalised.
std::string checked_value(const Option& o, const std::string& spelled, const std::string& v) {
  switch (o.kind) {
    case ValueKind::Number:
      parse_number(v, spelled);
      return v;
    case ValueKind::Choice:
      for (const Choice& c : o.choices) {
        if (iequals(v, c.value)) return c.value;
        for (const std::string& a : c.aliases)
          if (iequals(v, a)) return c.value;
      }
      throw UsageError(spelled + ": expected " + spoken_list(o.choices) + ", found '" + v + "'");
    case ValueKind::Flag:
    case ValueKind::Text:
      break;
  }
  return v;
}

/// Appends `text` wrapped to `width` columns, every line indented by
/// `indent` except the first, which continues at column `column`.
void append_wrapped(std::string& out, const std::string& text, std::size_t column,
                    std::size_t indent, std::size_t width) {
  std::size_t col = column;
  bool line_start = true;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '\n') {  // a line break the help asks for
      out += "\n" + std::string(indent, ' ');
      col = indent;
      line_start = true;
      ++i;
      continue;
    }
    if (text[i] == ' ') {
      ++i;
      continue;
    }
    const std::size_t end = text.find_first_of(" \n", i);
    const std::string word = text.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!line_start && col + 1 + word.size() > width) {
      out += "\n" + std::string(indent, ' ');
      col = indent;
      line_start = true;
    }
    if (!line_start) {
      out += ' ';
      ++col;
    }
    out += word;
    col += word.size();
    line_start = false;
    i += word.size();
  }
}

}  // namespace

bool Option::is_named(const std::string& spelling) const {
  return std::find(names.begin(), names.end(), spelling) != names.end();
}

Option flag(std::vector<std::string> names, std::string help) {
  Option o;
  o.names = std::move(names);
  o.help = std::move(help);
  return o;
}

Option text(std::vector<std::string> names, std::string metavar, std::string help) {
  Option o = flag(std::move(names), std::move(help));
  o.kind = ValueKind::Text;
  o.metavar = std::move(metavar);
  o.count = 1;
  return o;
}

Option number(std::vector<std::string> names, std::string metavar, std::string help) {
  Option o = text(std::move(names), std::move(metavar), std::move(help));
  o.kind = ValueKind::Number;
  return o;
}

Option numbers(std::vector<std::string> names, std::string metavar, int count, std::string help) {
  Option o = number(std::move(names), std::move(metavar), std::move(help));
  o.count = count;
  return o;
}

Option choice(std::vector<std::string> names, std::string metavar, std::vector<Choice> choices,
              std::string help) {
  Option o = text(std::move(names), std::move(metavar), std::move(help));
  o.kind = ValueKind::Choice;
  o.choices = std::move(choices);
  return o;
}

Option repeated(Option o) {
  o.repeatable = true;
  return o;
}

const OptionGroup& standard_options() {
  static const OptionGroup g{"General options",
                             {flag({"-h", "--help"}, "print this help and exit"),
                              flag({"--version"}, "print the version of rfm and exit")}};
  return g;
}

bool looks_like_number(const std::string& s) {
  return !s.empty() && rfm::parse_double(s).has_value();
}

double parse_number(const std::string& text, const std::string& what) {
  const std::optional<double> v = text.empty() ? std::nullopt : rfm::parse_double(text);
  if (!v || !std::isfinite(*v))
    throw UsageError(what + " expects a finite number, got '" + text + "'");
  return *v;
}

const Option& ParsedArgs::find(const std::string& name) const {
  const Option* o = find_option(*spec_, name);
  // A name missing from the table is a mistake in the command's code.
  if (!o)
    throw std::logic_error("rfm " + spec_->name + ": option " + name + " is not in its table");
  return *o;
}

std::vector<const ParsedArgs::Given*> ParsedArgs::all(const std::string& name) const {
  const Option& o = find(name);
  std::vector<const Given*> out;
  for (const Given& g : given_)
    if (g.option == &o) out.push_back(&g);
  return out;
}

bool ParsedArgs::given(const std::string& name) const {
  return !all(name).empty();
}

std::optional<std::string> ParsedArgs::value(const std::string& name) const {
  const std::vector<const Given*> g = all(name);
  if (g.empty() || g.front()->values.empty()) return std::nullopt;
  return g.front()->values.front();
}

std::vector<std::string> ParsedArgs::values(const std::string& name) const {
  std::vector<std::string> out;
  for (const Given* g : all(name)) out.insert(out.end(), g->values.begin(), g->values.end());
  return out;
}

std::optional<double> ParsedArgs::number(const std::string& name) const {
  const std::optional<std::string> v = value(name);
  if (!v) return std::nullopt;
  return parse_number(*v, name);
}

std::vector<double> ParsedArgs::numbers(const std::string& name) const {
  std::vector<double> out;
  for (const std::string& v : values(name)) out.push_back(parse_number(v, name));
  return out;
}

ParsedArgs parse_arguments(const CommandSpec& spec, const std::vector<std::string>& args) {
  ParsedArgs parsed;
  parsed.spec_ = &spec;
  // --help and --version answer even when the rest is wrong.
  for (const std::string& a : args) {
    if (a == "--") break;
    if (a == "-h" || a == "--help") parsed.help_ = true;
    if (a == "--version") parsed.version_ = true;
  }
  if (parsed.help_ || parsed.version_) return parsed;

  bool options_ended = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (options_ended || a.size() < 2 || a[0] != '-' || looks_like_number(a)) {
      parsed.positionals_.push_back(a);  // "-" (standard input) included
      continue;
    }
    if (a == "--") {
      options_ended = true;
      continue;
    }
    std::optional<std::string> attached;
    const Option* o = match(spec, a, attached);
    if (!o) throw UnknownOptionError(a);
    const std::string spelled = attached ? a.substr(0, a.find('=')) : a;
    ParsedArgs::Given given{o, {}};
    if (o->kind == ValueKind::Flag) {
      if (attached) throw UsageError(spelled + " takes no value, got '" + *attached + "'");
    } else if (attached) {
      if (o->count != 1)
        throw UsageError(spelled + " expects " + expected_values(*o) +
                         ", as separate arguments after it");
      given.values.push_back(checked_value(*o, spelled, *attached));
    } else {
      for (int k = 1; k <= o->count; ++k) {
        const std::size_t at = i + static_cast<std::size_t>(k);
        // Another option where the value should be: the value is missing
        // (a negative number is a value, not an option).
        std::optional<std::string> ignored;
        if (at >= args.size() ||
            (!looks_like_number(args[at]) && match(spec, args[at], ignored) != nullptr))
          throw UsageError(spelled + " expects " + expected_values(*o) +
                           (at < args.size() ? ", found the option " + args[at] : ""));
        given.values.push_back(checked_value(*o, spelled, args[at]));
      }
      i += static_cast<std::size_t>(o->count);
    }
    if (!o->repeatable && o->kind != ValueKind::Flag) {
      for (const ParsedArgs::Given& g : parsed.given_)
        if (g.option == o) throw UsageError(spelled + " given more than once");
    }
    parsed.given_.push_back(std::move(given));
  }
  return parsed;
}

std::string format_help(const CommandSpec& spec) {
  constexpr std::size_t kWidth = 80, kHelpColumn = 28;
  std::string out;
  for (std::size_t i = 0; i < spec.usage.size(); ++i)
    out += std::string(i == 0 ? "Usage: " : "       ") + "rfm " + spec.name + " " + spec.usage[i] +
           "\n";
  if (!spec.description.empty()) out += "\n" + spec.description + "\n";
  std::vector<OptionGroup> groups = spec.groups;
  groups.push_back(standard_options());
  for (const OptionGroup& g : groups) {
    out += "\n" + g.title + ":\n";
    for (const Option& o : g.options) {
      std::string left = "  ";
      for (std::size_t k = 0; k < o.names.size(); ++k) left += (k ? ", " : "") + o.names[k];
      const std::string m = metavar_of(o);
      if (!m.empty()) left += " " + m;
      if (o.repeatable) left += " ...";
      out += left;
      std::size_t column = left.size();
      if (column + 2 > kHelpColumn) {
        out += "\n" + std::string(kHelpColumn, ' ');
      } else {
        out += std::string(kHelpColumn - column, ' ');
      }
      column = kHelpColumn;
      append_wrapped(out, o.help, column, kHelpColumn, kWidth);
      out += "\n";
    }
  }
  if (!spec.epilog.empty()) out += "\n" + spec.epilog + "\n";
  return out;
}

}  // namespace rfm::cli
