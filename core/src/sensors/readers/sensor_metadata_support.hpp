// Internal helpers of the sensor-metadata readers: required elements and
// numbers of a CPL XML tree, with errors that name the file and the element.
#pragma once

#include <cpl_minixml.h>

#include <string>
#include <vector>

#include "rfm/util/error.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/utc_time.hpp"

namespace rfm::detail {

/// The file and the element PATH.
inline ErrorLocation element_where(const ErrorLocation& where, const std::string& path) {
  return where.with_element(path);
}

// Every lookup by PATH refuses an element of the path that appears twice
// (naming both lines), except the items of a "...List" element.

/// The child element at PATH (dotted) below NODE; throws naming `label`
/// (the full path shown to the user) when absent.
const CPLXMLNode* required_node(const CPLXMLNode* node, const char* path,
                                const ErrorLocation& where, const std::string& label);

/// The text at PATH below NODE; throws when absent or empty.
std::string required_text(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                          const std::string& label);

/// A finite number parsed from all of TEXT; throws naming `label`.
double parse_number(const std::string& text, const ErrorLocation& where, const std::string& label);

/// The number at PATH below NODE.
double required_number(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                       const std::string& label);

/// The number at PATH, which must be > 0; throws "expected a positive WHAT".
double required_positive_number(const CPLXMLNode* node, const char* path,
                                const ErrorLocation& where, const std::string& label,
                                const std::string& what);

/// The UTC time stamp at PATH below NODE.
UtcTime required_utc_time(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                          const std::string& label);

/// The number at PATH, or `fallback` when the element is absent.
double optional_number(const CPLXMLNode* node, const char* path, double fallback,
                       const ErrorLocation& where, const std::string& label);

/// Whitespace-separated finite numbers of TEXT.
std::vector<double> parse_numbers(const std::string& text, const ErrorLocation& where,
                                  const std::string& label);

/// The element children of NODE named NAME, in order.
std::vector<const CPLXMLNode*> children_named(const CPLXMLNode* node, const char* name);

/// The child element at PATH below NODE, nullptr when absent.
const CPLXMLNode* optional_node(const CPLXMLNode* node, const char* path,
                                const ErrorLocation& where, const std::string& label);

/// The text at PATH below NODE, nullptr when absent.
const char* optional_text(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                          const std::string& label);

/// The direct text of an element (its first text child), "" when none.
std::string node_text(const CPLXMLNode* node);

/// The polynomial c[0] + c[1] x + c[2] x^2 + ... at x (Horner), as the
/// DIMAP look-angle and attitude polynomials are given.
inline double evaluate_polynomial(const std::vector<double>& c, double x) {
  double v = 0.0;
  for (std::size_t i = c.size(); i-- > 0;) v = v * x + c[i];
  return v;
}

}  // namespace rfm::detail
