// Reading a JSON document the way every rfm reader should: a UTF-8 byte
// order mark is skipped, a syntax error or a number out of the double range
// (1e400, or 1e-400 that would read as 0) names the line and the key it is
// in, and a key that appears twice in one object is refused naming both
// lines (nlohmann keeps the last one silently; which one the writer meant is
// unknown). Internal header.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "rfm/util/error.hpp"

namespace rfm::detail {

/// The document; rfm::Error (invalid content) at `where` otherwise, saying
/// "not valid JSON (expected WHAT): ...".
nlohmann::json parse_json_text(const std::string& text, const ErrorLocation& where,
                               const std::string& what);

/// Throws when an object of `text` (valid JSON) has a key twice:
/// "line 9, key lat_off: the key appears twice in one object (first on line
/// 4); expected each key once". Also refuses a number that underflows.
void require_unique_json_keys(std::string_view text, const ErrorLocation& where);

}  // namespace rfm::detail
