// Case-insensitive comparison of ASCII keys (RPC keys, XML element names are
// matched the way GDAL matches them). Internal header.
#pragma once

#include <cctype>
#include <string>

namespace rfm::detail {

inline bool iequals(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::toupper(static_cast<unsigned char>(a[i])) !=
        std::toupper(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

}  // namespace rfm::detail
