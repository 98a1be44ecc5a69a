// Reading and validating the values of serialized transformers
// (transformer_xml_values.hpp).
#include "gdal/transformer_xml_values.hpp"

#include <cpl_string.h>

#include <cmath>
#include <string>

#include "rfm/util/number_text.hpp"

namespace rfm::gdal {

namespace {

// Long enough to quote what was found, short enough for one line when a
// crafted file puts megabytes into an element.
std::string quoted(const char* text) {
  std::string s(text);
  if (s.size() > 40) s = s.substr(0, 40) + "...";
  return "'" + s + "'";
}

// A range bound as people write it: 1000000, not 1e+06.
std::string bound(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return CPLSPrintf("%.0f", v);
  return format_double(v);
}

}  // namespace

const char* xml_text(const CPLXMLNode* node, const char* element) {
  if (!CPLGetXMLNode(const_cast<CPLXMLNode*>(node), element)) return nullptr;
  return CPLGetXMLValue(node, element, "");  // "" for an empty element
}

ErrorLocation child_element(const char* where, const char* element) {
  return ErrorLocation().with_item(where).with_element(element);
}

std::optional<double> xml_number(const CPLXMLNode* node, const char* element, const char* where,
                                 ValueRange range) {
  const char* text = xml_text(node, element);
  if (!text) return std::nullopt;
  const std::optional<double> v = parse_double(text);
  if (!v || !(*v >= range.min && *v <= range.max))
    throw Error(ErrorKind::InvalidContent, child_element(where, element),
                "expected a number in [" + bound(range.min) + ", " + bound(range.max) +
                    "], found " + quoted(text));
  return v;
}

std::optional<int> xml_integer(const CPLXMLNode* node, const char* element, const char* where,
                               int min, int max) {
  const char* text = xml_text(node, element);
  if (!text) return std::nullopt;
  const std::optional<double> v = parse_double(text);
  // Range first: converting a double outside int's range is undefined.
  if (!v || !(*v >= min && *v <= max) || *v != std::floor(*v))
    throw Error(ErrorKind::InvalidContent, child_element(where, element),
                "expected an integer " + std::to_string(min) + ".." + std::to_string(max) +
                    ", found " + quoted(text));
  return static_cast<int>(*v);
}

std::optional<bool> xml_bool(const CPLXMLNode* node, const char* element, const char* where) {
  const char* text = xml_text(node, element);
  if (!text) return std::nullopt;
  const std::optional<int> i =
      xml_choice(node, element, where, {"0", "no", "false", "off", "1", "yes", "true", "on"});
  return *i >= 4;
}

std::optional<int> xml_choice(const CPLXMLNode* node, const char* element, const char* where,
                              std::initializer_list<const char*> choices) {
  const char* text = xml_text(node, element);
  if (!text) return std::nullopt;
  int i = 0;
  std::string list;
  for (const char* c : choices) {
    if (EQUAL(text, c)) return i;
    list += (i++ ? ", " : "") + std::string(c);
  }
  throw Error(ErrorKind::InvalidContent, child_element(where, element),
              "expected one of " + list + ", found " + quoted(text));
}

}  // namespace rfm::gdal
