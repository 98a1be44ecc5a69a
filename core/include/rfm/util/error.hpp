// Errors of the rfm library: one exception type that says what kind of
// failure it is, where (file, line, key or element), and what was expected,
// so that every front end can print it as it is, map its kind to an exit
// code, or report it as JSON without reading the message text.
#pragma once

#include <stdexcept>
#include <string>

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

  ErrorLocation() = default;
  ErrorLocation(std::string file_, long line_ = 0, std::string key_ = {})
      : file(std::move(file_)), line(line_), key(std::move(key_)) {}
  ErrorLocation(const char* file_) : file(file_ ? file_ : "") {}

  ErrorLocation with_line(long l) const { return {file, l, key}; }
  ErrorLocation with_key(std::string k) const { return {file, line, std::move(k)}; }
  bool empty() const { return file.empty() && line == 0 && key.empty(); }
  /// "file, line 3, key X" (the parts that are known).
  std::string text() const;
};

class Error : public std::runtime_error {
 public:
  /// E.g. Error(ErrorKind::InvalidContent, {"img.RPB", 0, "lineOffset"},
  /// "expected a finite number, found 'abc'"); what() is
  /// "img.RPB, key lineOffset: expected a finite number, found 'abc'".
  Error(ErrorKind kind, ErrorLocation where, const std::string& message);

  /// Invalid content at a location given as text ("file, key K").
  Error(std::string where, const std::string& message);
  /// Invalid content, location unknown.
  explicit Error(const std::string& message);

  ErrorKind kind() const noexcept { return kind_; }
  const ErrorLocation& location() const noexcept { return location_; }
  /// The message without the location.
  const std::string& message() const noexcept { return message_; }
  /// The location as text (empty when unknown).
  const std::string& where() const noexcept { return where_; }

 private:
  ErrorKind kind_ = ErrorKind::InvalidContent;
  ErrorLocation location_;
  std::string where_;
  std::string message_;
};

}  // namespace rfm
