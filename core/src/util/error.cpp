#include "rfm/util/error.hpp"

namespace rfm {

namespace {
std::string joined(const std::string& where, const std::string& message) {
  return where.empty() ? message : where + ": " + message;
}
}  // namespace

const char* to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::Usage:
      return "usage";
    case ErrorKind::NotAModel:
      return "not-a-model";
    case ErrorKind::InvalidContent:
      return "invalid-content";
    case ErrorKind::Unsupported:
      return "unsupported";
    case ErrorKind::Io:
      return "io";
    case ErrorKind::Numerical:
      return "numerical";
  }
  return "invalid-content";
}

std::string ErrorLocation::text() const {
  std::string out = file;
  const auto add = [&out](const std::string& part) {
    if (!out.empty()) out += ", ";
    out += part;
  };
  if (line > 0) add("line " + std::to_string(line));
  if (first_column > 0)
    add(last_column > first_column
            ? "columns " + std::to_string(first_column) + "-" + std::to_string(last_column)
            : "column " + std::to_string(first_column));
  if (!item.empty()) add(item);
  if (!key.empty() && !key_label.empty() && !names_remedy()) add(key_label + " " + key);
  return out;
}

Error::Error(ErrorKind kind, ErrorLocation where, const std::string& message)
    : Error(kind, std::move(where), message, ErrorSuggestion{}) {}

namespace {
// The field without the struct it belongs to: "FitOptions.order" -> "order".
std::string field_name(const std::string& field) {
  const std::size_t dot = field.rfind('.');
  return dot == std::string::npos ? field : field.substr(dot + 1);
}
}  // namespace

std::string ErrorSuggestion::text(
    const std::function<std::string(const std::string&)>& name) const {
  std::string out;
  for (std::size_t i = 0; i < alternatives.size(); ++i) {
    out += i ? " or " : "";
    for (std::size_t k = 0; k < alternatives[i].size(); ++k)
      out += (k ? " " : "") + name(alternatives[i][k].first) + " " + alternatives[i][k].second;
  }
  if (!otherwise.empty()) out += (out.empty() ? "" : " or ") + otherwise;
  return out.empty() ? out : "use " + out;
}

// what(): where, the message, the option that resolves it (a remedy) or the
// settings that would (a suggestion).
Error::Error(ErrorKind kind, ErrorLocation where, const std::string& message,
             ErrorSuggestion suggestion)
    : std::runtime_error(joined(where.text(), message) +
                         (where.names_remedy() ? " (option " + where.key + ")" : "") +
                         (suggestion.empty() ? "" : "; " + suggestion.text(field_name))),
      kind_(kind),
      location_(std::move(where)),
      message_(message),
      suggestion_(std::move(suggestion)) {}

}  // namespace rfm
