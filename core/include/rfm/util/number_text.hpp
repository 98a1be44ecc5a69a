// Numbers as text, the one way rfm reads and writes them: the shortest
// decimal that reads back to the same double (so written models round-trip
// bit-exactly), and a strict, locale-independent reader that accepts what
// real RPC files contain (signs, zero padding, E exponents, unit suffixes
// such as "pixels", "degrees", "meters") and nothing else.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "rfm/util/error.hpp"

namespace rfm {

/// Shortest round-trip decimal, e.g. 0.1 -> "0.1", 1e-300 -> "1e-300".
std::string format_double(double v);

/// The whole of `text` as one finite number: white space around it, an
/// optional sign, digits with an optional decimal point, an optional
/// exponent ("1e3", " 5", "+003754.00", "-.5E-2"), and, when `allow_unit` is
/// set, one unit word after it ("3754 pixels"). The decimal separator is
/// '.', whatever the C or C++ locale says. Returns nullopt for anything
/// else: empty text, trailing characters ("5x"), "nan", "inf", hexadecimal,
/// a decimal comma, values out of the double range.
std::optional<double> parse_double(std::string_view text, bool allow_unit = false);

/// parse_double(text), or rfm::Error (invalid content) at `where`:
/// "expected a finite number, found 'TEXT'".
double parse_finite_number(std::string_view text, const ErrorLocation& where);

}  // namespace rfm
