// Text written into JSON by hand (the CLI's summaries): one string escaper,
// so that a path or a name with a quote, a backslash or a control character
// still gives valid JSON that reads back to the same text.
#pragma once

#include <string>
#include <string_view>

namespace rfm {

/// `text` as a JSON string literal, quotes included: '"' and '\' escaped,
/// control characters (U+0000..U+001F) as \b \f \n \r \t or \u00XX; every
/// other byte (UTF-8 included) as it is.
std::string json_quoted(std::string_view text);

}  // namespace rfm
