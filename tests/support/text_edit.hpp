// Crafting bad inputs from good ones: edit a file's text and find where an
// edit landed, so a test can expect the line an error message names.
#pragma once

#include <string>

namespace rfm::test {

/// `text` with the first occurrence of `from` replaced by `to`; a test
/// failure (and `text` unchanged) when `from` does not occur.
std::string replaced(std::string text, const std::string& from, const std::string& to);

/// The 1-based line of the first occurrence of `what` in `text`; a test
/// failure when it does not occur.
long line_of(const std::string& text, const std::string& what);

}  // namespace rfm::test
