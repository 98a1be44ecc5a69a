// Numbers as text: the shortest decimal that reads back to the same double
// (so written models round-trip bit-exactly), and a strict reader that
// accepts what real RPC files contain (signs, zero padding, E exponents,
// unit suffixes such as "pixels", "degrees", "meters").
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rfm {

/// Shortest round-trip decimal, e.g. 0.1 -> "0.1", 1e-300 -> "1e-300".
std::string format_double(double v);

/// Parses a number followed by nothing but white space and, when
/// `allow_unit` is set, one unit word (pixels, degrees, meters, ...).
/// Returns nullopt for anything else, including NaN and Inf spelled out.
std::optional<double> parse_double(std::string_view text, bool allow_unit = false);

}  // namespace rfm
