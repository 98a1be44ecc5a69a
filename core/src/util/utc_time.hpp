// UTC time stamps of sensor metadata ("2017-05-25T13:37:39.990312Z"), kept
// exact to the microsecond: whole seconds as an integer and the fraction
// apart, so that differences near the image are exact in a double.
#pragma once

#include <cstdint>
#include <string>

#include "rfm/util/error.hpp"

namespace rfm {

struct UtcTime {
  std::int64_t seconds = 0;  ///< whole seconds since 2000-01-01T00:00:00 (no leap seconds)
  double fraction = 0.0;     ///< [0, 1)
};

/// Parses "YYYY-MM-DDTHH:MM:SS[.fff...][Z]" (also with a space for the T).
/// Throws rfm::Error (invalid content at `where`) quoting the text otherwise.
UtcTime parse_utc_time(const std::string& text, const ErrorLocation& where);

/// b - a in seconds.
double seconds_between(const UtcTime& a, const UtcTime& b);

}  // namespace rfm
