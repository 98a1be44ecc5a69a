// Errors of the rfm library: one exception type that always says where
// (file, line or key) and what was expected, so every front end can print it
// as it is and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace rfm {

class Error : public std::runtime_error {
 public:
  /// `where` names the file (and line or key when known); `what` says what is
  /// wrong and what was expected, e.g. Error("img.RPB, key lineOffset",
  /// "expected a finite number, found 'abc'").
  Error(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
  explicit Error(const std::string& what) : std::runtime_error(what) {}

  const std::string& where() const noexcept { return where_; }

 private:
  std::string where_;
};

}  // namespace rfm
