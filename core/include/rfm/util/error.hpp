// Errors of the rfm library: one exception type that says what kind of
// failure it is, where (file, line, key or element), and what was expected,
// so that every front end can print it as it is, map its kind to an exit
// code, or report it as JSON without reading the message text.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rfm {

/// What went wrong, for callers that react differently (exit codes, skipping
/// files that are not models, retrying I/O).
enum class ErrorKind {
  Usage,           ///< contradictory or missing options passed to the library
  NotAModel,       ///< the file is not in any format rfm reads for this purpose
  InvalidContent,  ///< a format rfm knows, with content that breaks its rules
  Unsupported,     ///< valid input that rfm does not handle (yet)
  Io,              ///< a file cannot be opened, read, written or renamed
  Numerical,       ///< the computation cannot deliver (singular, no convergence)
};

/// "usage", "not-a-model", "invalid-content", "unsupported", "io", "numerical".
const char* to_string(ErrorKind kind) noexcept;

/// Where an error is: any part may be empty (line 0 = unknown).
struct ErrorLocation {
  std::string file;  ///< path as the user gave it (or "standard input")
  long line = 0;     ///< 1-based line of a text file
  std::string key;   ///< key, column, XML element or option field, e.g. "LINE_OFF"
  /// How text() introduces `key`: "key", "element" (XML), "column" (CSV),
  /// "option" (a field of an options struct whose value is wrong, e.g.
  /// "FitOptions.order"); "remedy" for the option that would resolve the
  /// error (an output exists: "overwrite"), which Error::what() names after
  /// the message; empty when the message itself names the key ("missing key
  /// LINE_OFF ..."), so that the text does not say it twice.
  std::string key_label = "key";
  /// 1-based character columns of a fixed-width field (0 = unknown).
  long first_column = 0, last_column = 0;
  /// A part of the input that has no line: a record ("feature 3" of a
  /// GeoJSON, "GCP 7" of a dataset), an element serialized in a VRT
  /// ("RFMTransformer"), or what options belong to ("terrain-independent
  /// points").
  std::string item;

  ErrorLocation() = default;
  ErrorLocation(std::string file_, long line_ = 0, std::string key_ = {},
                std::string key_label_ = "key")
      : file(std::move(file_)),
        line(line_),
        key(std::move(key_)),
        key_label(std::move(key_label_)) {}
  ErrorLocation(const char* file_) : file(file_ ? file_ : "") {}

  ErrorLocation with_file(std::string f) const {
    return copy([&](ErrorLocation& c) { c.file = std::move(f); });
  }
  ErrorLocation with_line(long l) const {
    return copy([&](ErrorLocation& c) { c.line = l; });
  }
  ErrorLocation with_key(std::string k) const { return labelled(std::move(k), "key"); }
  ErrorLocation with_element(std::string e) const { return labelled(std::move(e), "element"); }
  ErrorLocation with_column(std::string c) const { return labelled(std::move(c), "column"); }
  ErrorLocation with_option(std::string o) const { return labelled(std::move(o), "option"); }
  /// The option that would resolve the error: "already exists; refusing to
  /// replace it (option overwrite)".
  ErrorLocation with_remedy(std::string o) const { return labelled(std::move(o), "remedy"); }
  bool names_remedy() const { return key_label == "remedy" && !key.empty(); }
  /// A fixed-width field: "columns 67-78, field LINE_NUM_COEFF_1".
  ErrorLocation with_field(long first, long last, std::string name) const {
    return copy([&](ErrorLocation& c) {
      c.first_column = first;
      c.last_column = last;
      c.key = std::move(name);
      c.key_label = "field";
    });
  }
  ErrorLocation with_item(std::string i) const {
    return copy([&](ErrorLocation& c) { c.item = std::move(i); });
  }
  /// The key that the message names itself ("missing key K"): kept for
  /// callers, left out of text().
  ErrorLocation with_key_in_message(std::string k) const { return labelled(std::move(k), ""); }
  bool empty() const {
    return file.empty() && line == 0 && key.empty() && first_column == 0 && item.empty();
  }
  /// "file, line 3, columns 6-9, item, key X" (the parts that are known; a
  /// remedy is not a place and is left out).
  std::string text() const;

 private:
  template <class Change>
  ErrorLocation copy(Change change) const {
    ErrorLocation c = *this;
    change(c);
    return c;
  }
  ErrorLocation labelled(std::string k, const char* label) const {
    return copy([&](ErrorLocation& c) {
      c.key = std::move(k);
      c.key_label = label;
    });
  }
};

/// Settings of option fields that would resolve an error, for a front end to
/// name in its own terms: alternatives, each a set of (field, value), e.g.
/// {{{"FitOptions.order", "2"}}, {{"FitOptions.denominator", "common"}}},
/// and what else helps ("add points").
struct ErrorSuggestion {
  using Settings = std::vector<std::pair<std::string, std::string>>;
  std::vector<Settings> alternatives;
  std::string otherwise;

  bool empty() const { return alternatives.empty() && otherwise.empty(); }
  /// "use order 2 or denominator common, or add points", each field named by
  /// `name` (the library's own names: the part after the struct's name).
  std::string text(const std::function<std::string(const std::string&)>& name) const;
};

/// Every error says its kind deliberately: there is no constructor without
/// one, so that a front end can rely on kind() for exit codes and for
/// skipping files that are not models.
class Error : public std::runtime_error {
 public:
  /// E.g. Error(ErrorKind::InvalidContent, {"img.RPB", 0, "lineOffset"},
  /// "expected a finite number, found 'abc'"); what() is
  /// "img.RPB, key lineOffset: expected a finite number, found 'abc'", and
  /// with a remedy "out.RPB: already exists; ... (option overwrite)".
  Error(ErrorKind kind, ErrorLocation where, const std::string& message);
  /// With settings that would resolve it: what() ends with "; use ...".
  Error(ErrorKind kind, ErrorLocation where, const std::string& message,
        ErrorSuggestion suggestion);

  ErrorKind kind() const noexcept { return kind_; }
  const ErrorLocation& location() const noexcept { return location_; }
  /// The message without the location.
  const std::string& message() const noexcept { return message_; }
  /// What would resolve the error (empty when nothing is known).
  const ErrorSuggestion& suggestion() const noexcept { return suggestion_; }

  /// The same error (kind and suggestion) at another location or in other
  /// words: for callers that know the file an error is about, or the name the
  /// user knows it by.
  Error restated(ErrorLocation where, const std::string& message) const {
    return Error(kind_, std::move(where), message, suggestion_);
  }

 private:
  ErrorKind kind_;
  ErrorLocation location_;
  std::string message_;
  ErrorSuggestion suggestion_;
};

}  // namespace rfm
