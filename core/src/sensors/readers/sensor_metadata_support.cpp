#include "sensors/readers/sensor_metadata_support.hpp"

#include <algorithm>
#include <cstring>
#include <optional>
#include <string_view>

#include "rfm/util/number_text.hpp"

namespace rfm::detail {

const CPLXMLNode* required_node(const CPLXMLNode* node, const char* path,
                                const ErrorLocation& where, const std::string& label) {
  const CPLXMLNode* n = unique_xml_child(node, path, where, label);
  if (!n) throw Error(ErrorKind::InvalidContent, element_where(where, label), "missing");
  return n;
}

std::string required_text(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                          const std::string& label) {
  const char* v = unique_xml_text(node, path, where, label);
  if (!v) throw Error(ErrorKind::InvalidContent, element_where(where, label), "missing");
  std::string s(v);
  if (s.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(ErrorKind::InvalidContent, element_where(where, label), "empty; expected a value");
  return s;
}

double parse_number(const std::string& text, const ErrorLocation& where, const std::string& label) {
  return parse_finite_number(text, element_where(where, label));
}

double required_number(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                       const std::string& label) {
  return parse_number(required_text(node, path, where, label), where, label);
}

double required_positive_number(const CPLXMLNode* node, const char* path,
                                const ErrorLocation& where, const std::string& label,
                                const std::string& what) {
  const double v = required_number(node, path, where, label);
  if (!(v > 0.0))
    throw Error(ErrorKind::InvalidContent, element_where(where, label),
                "expected a positive " + what);
  return v;
}

UtcTime required_utc_time(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                          const std::string& label) {
  return parse_utc_time(required_text(node, path, where, label), element_where(where, label));
}

double optional_number(const CPLXMLNode* node, const char* path, double fallback,
                       const ErrorLocation& where, const std::string& label) {
  const char* v = unique_xml_text(node, path, where, label);
  if (!v) return fallback;
  return parse_number(v, where, label);
}

std::vector<double> parse_numbers(const std::string& text, const ErrorLocation& where,
                                  const std::string& label) {
  std::vector<double> out;
  const char* separators = " \t\r\n";
  std::size_t b = text.find_first_not_of(separators);
  while (b != std::string::npos) {
    std::size_t e = text.find_first_of(separators, b);
    if (e == std::string::npos) e = text.size();
    const std::optional<double> v = parse_double(std::string_view(text).substr(b, e - b));
    if (!v)
      throw Error(ErrorKind::InvalidContent, element_where(where, label),
                  "expected numbers separated by spaces, found '" +
                      text.substr(0, std::min<std::size_t>(text.size(), 80)) + "'");
    out.push_back(*v);
    b = text.find_first_not_of(separators, e);
  }
  return out;
}

std::vector<const CPLXMLNode*> children_named(const CPLXMLNode* node, const char* name) {
  std::vector<const CPLXMLNode*> out;
  if (!node) return out;
  for (const CPLXMLNode* c = node->psChild; c; c = c->psNext)
    if (c->eType == CXT_Element && std::strcmp(c->pszValue, name) == 0) out.push_back(c);
  return out;
}

const CPLXMLNode* optional_node(const CPLXMLNode* node, const char* path,
                                const ErrorLocation& where, const std::string& label) {
  return unique_xml_child(node, path, where, label);
}

const char* optional_text(const CPLXMLNode* node, const char* path, const ErrorLocation& where,
                          const std::string& label) {
  return unique_xml_text(node, path, where, label);
}

std::string node_text(const CPLXMLNode* node) {
  if (!node) return "";
  for (const CPLXMLNode* c = node->psChild; c; c = c->psNext)
    if (c->eType == CXT_Text) return c->pszValue;
  return "";
}

}  // namespace rfm::detail
