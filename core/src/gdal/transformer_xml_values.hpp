// Values of a serialized transformer (the XML a warped VRT holds), read and
// validated: any GDAL program opens a VRT from anywhere, so every value is
// checked for its type (finite number, integer, boolean) and its range before
// it reaches the transformer, and a bad one is an rfm::Error (invalid
// content) naming the transformer element and the child element.
#pragma once

#include <cpl_minixml.h>

#include <initializer_list>
#include <optional>

#include "rfm/util/error.hpp"

namespace rfm::gdal {

/// The serialized transformer `where` (an XML element of a VRT, which has no
/// file of its own here) and its child `element`.
ErrorLocation child_element(const char* where, const char* element);

/// The text of child `element` of `node`: "" when the element is empty,
/// nullptr when there is none (CPLGetXMLValue cannot tell these apart).
const char* xml_text(const CPLXMLNode* node, const char* element);

/// A closed interval of accepted values.
struct ValueRange {
  double min, max;
};

/// The number in child `element` of `node`; nullopt when there is no such
/// child. Throws when it is not a finite number or lies outside `range`:
/// "expected a number in [min, max], found 'TEXT'".
std::optional<double> xml_number(const CPLXMLNode* node, const char* element, const char* where,
                                 ValueRange range);
/// The same for an integer (no fraction, no exponent beyond the range):
/// "expected an integer MIN..MAX, found 'TEXT'".
std::optional<int> xml_integer(const CPLXMLNode* node, const char* element, const char* where,
                               int min, int max);
/// A boolean: 0/1, yes/no, true/false, on/off (any case); nullopt when absent.
std::optional<bool> xml_bool(const CPLXMLNode* node, const char* element, const char* where);
/// A text child that must be one of `choices` (case-insensitive; the index),
/// nullopt when absent.
std::optional<int> xml_choice(const CPLXMLNode* node, const char* element, const char* where,
                              std::initializer_list<const char*> choices);

}  // namespace rfm::gdal
