// Internal helper (not installed): a parsed XML document owned RAII-style on
// top of GDAL's CPL minixml, with errors turned into rfm::Error, and a cheap
// root-element sniffer used for format detection.
#pragma once

#include <cpl_error.h>
#include <cpl_minixml.h>
#include <cpl_string.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rfm/util/error.hpp"

namespace rfm::detail {

/// The name of the first element of an XML text ("" when TEXT does not start
/// like XML): skips a UTF-8 BOM, white space, <?...?>, <!--...--> and
/// <!DOCTYPE ...>. Reads no further than the root's start tag.
inline std::string xml_root_element(std::string_view text) {
  std::size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  for (;;) {
    while (i < text.size() &&
           (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n'))
      ++i;
    if (i >= text.size() || text[i] != '<') return "";
    if (text.substr(i, 2) == "<?") {
      const std::size_t e = text.find("?>", i);
      if (e == std::string_view::npos) return "";
      i = e + 2;
    } else if (text.substr(i, 4) == "<!--") {
      const std::size_t e = text.find("-->", i);
      if (e == std::string_view::npos) return "";
      i = e + 3;
    } else if (text.substr(i, 2) == "<!") {
      const std::size_t e = text.find('>', i);
      if (e == std::string_view::npos) return "";
      i = e + 1;
    } else {
      std::size_t e = i + 1;
      while (e < text.size() && text[e] != ' ' && text[e] != '>' && text[e] != '/' &&
             text[e] != '\t' && text[e] != '\r' && text[e] != '\n')
        ++e;
      return std::string(text.substr(i + 1, e - i - 1));
    }
  }
}

class XmlDocument;

/// The documents alive on this thread, newest last: an element's line is
/// looked up in the text of the document that holds it (CPL minixml keeps
/// no line numbers), so that the readers' helpers need no extra argument.
inline std::vector<const XmlDocument*>& live_xml_documents() {
  thread_local std::vector<const XmlDocument*> documents;
  return documents;
}

/// A parsed document. CPLParseXMLString reports syntax errors through
/// CPLError; they are captured (not printed) and rethrown as rfm::Error.
class XmlDocument {
 public:
  XmlDocument(const std::string& text, const ErrorLocation& where) : text_(text) {
    CPLErrorReset();
    {
      CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
      tree_.reset(CPLParseXMLString(text.c_str()));
    }
    if (!tree_) {
      const std::string msg = CPLGetLastErrorMsg();
      throw Error(ErrorKind::InvalidContent, where,
                  "not well-formed XML" + (msg.empty() ? std::string() : ": " + msg));
    }
    live_xml_documents().push_back(this);
  }
  ~XmlDocument() {
    auto& live = live_xml_documents();
    live.erase(std::remove(live.begin(), live.end(), this), live.end());
  }
  XmlDocument(const XmlDocument&) = delete;
  XmlDocument& operator=(const XmlDocument&) = delete;

  /// The first top-level element (skipping <?xml ...?> and comments).
  const CPLXMLNode* root() const {
    for (const CPLXMLNode* n = tree_.get(); n; n = n->psNext)
      if (n->eType == CXT_Element && n->pszValue[0] != '?') return n;
    return nullptr;
  }

  /// The first element named NAME anywhere below (and including) the root.
  const CPLXMLNode* find(const char* name) const {
    const CPLXMLNode* r = root();
    if (!r) return nullptr;
    const std::string pattern = std::string("=") + name;
    return CPLSearchXMLNode(const_cast<CPLXMLNode*>(r), pattern.c_str());
  }

  /// The 1-based line of NODE's start tag, 0 when NODE is not in this
  /// document. The k-th element named N in document order is the k-th
  /// start tag <N in the text, comments and CDATA sections skipped.
  long line_of(const CPLXMLNode* node) const {
    long index = 0;
    if (!node || node->eType != CXT_Element || !count_before(tree_.get(), node, index)) return 0;
    return start_tag_line(node->pszValue, index);
  }

 private:
  // Counts the elements named like TARGET before it (preorder); true when found.
  static bool count_before(const CPLXMLNode* n, const CPLXMLNode* target, long& index) {
    for (; n; n = n->psNext) {
      if (n == target) return true;
      if (n->eType != CXT_Element) continue;
      if (std::strcmp(n->pszValue, target->pszValue) == 0) ++index;
      if (count_before(n->psChild, target, index)) return true;
    }
    return false;
  }

  long start_tag_line(const char* name, long index) const {
    const std::string_view text(text_);
    const std::size_t length = std::strlen(name);
    long line = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        continue;
      }
      if (text[i] != '<') continue;
      const std::string_view rest = text.substr(i);
      const char* close = rest.substr(0, 4) == "<!--"        ? "-->"
                          : rest.substr(0, 9) == "<![CDATA[" ? "]]>"
                                                             : nullptr;
      if (close) {  // skip, counting its lines
        const std::size_t e = text.find(close, i);
        const std::size_t stop = e == std::string_view::npos ? text.size() : e;
        line += static_cast<long>(std::count(text.begin() + static_cast<long>(i),
                                             text.begin() + static_cast<long>(stop), '\n'));
        i = stop;
        continue;
      }
      if (rest.substr(1, length) != name) continue;
      const char after = rest.size() > length + 1 ? rest[length + 1] : '\0';
      if (after != '>' && after != '/' && after != ' ' && after != '\t' && after != '\r' &&
          after != '\n')
        continue;
      if (index-- == 0) return line;
    }
    return 0;
  }

  std::string text_;
  CPLXMLTreeCloser tree_{nullptr};
};

/// The line of NODE's start tag in the live document that holds it, 0 when
/// unknown.
inline long xml_line_of(const CPLXMLNode* node) {
  const auto& live = live_xml_documents();
  for (auto d = live.rbegin(); d != live.rend(); ++d)
    if (const long line = (*d)->line_of(node)) return line;
  return 0;
}

/// The single child element of NODE at the dotted PATH ("A.B.C"), nullptr
/// when absent. An element of the path that appears twice among its
/// siblings is refused naming both lines (which one the writer meant is
/// unknown: GDAL takes the first), except the items of a list (a parent
/// named "..._List" or "...List"), whose repetition is the list; `label`
/// is the full path the user is shown.
inline const CPLXMLNode* unique_xml_child(const CPLXMLNode* node, std::string_view path,
                                          const ErrorLocation& where, const std::string& label) {
  const CPLXMLNode* at = node;
  while (at && !path.empty()) {
    const std::size_t dot = path.find('.');
    const std::string name(path.substr(0, dot));
    path = dot == std::string_view::npos ? std::string_view() : path.substr(dot + 1);
    const std::string_view parent(at->pszValue);
    const bool list = parent.size() >= 4 && parent.substr(parent.size() - 4) == "List";
    const CPLXMLNode* found = nullptr;
    for (const CPLXMLNode* c = at->psChild; c; c = c->psNext) {
      if (c->eType != CXT_Element || !EQUAL(name.c_str(), c->pszValue)) continue;
      if (!found) {
        found = c;
        if (list) break;
        continue;
      }
      const long first = xml_line_of(found), second = xml_line_of(c);
      ErrorLocation here = where.with_element(label);
      if (second > 0) here = here.with_line(second);
      throw Error(
          ErrorKind::InvalidContent, here,
          "<" + name + "> appears twice" +
              (first > 0 ? " (first on line " + std::to_string(first) + ")" : std::string()) +
              "; expected it once");
    }
    at = found;
  }
  return at;
}

/// The text of unique_xml_child(NODE, PATH) as CPLGetXMLValue reads it:
/// nullptr when absent or when the element holds anything but one text.
inline const char* unique_xml_text(const CPLXMLNode* node, std::string_view path,
                                   const ErrorLocation& where, const std::string& label) {
  const CPLXMLNode* n = unique_xml_child(node, path, where, label);
  if (!n) return nullptr;
  return CPLGetXMLValue(const_cast<CPLXMLNode*>(n), "", nullptr);
}

/// The text of the element at PATH ("A.B.C") below NODE, nullptr when absent.
inline const char* xml_text(const CPLXMLNode* node, const char* path) {
  if (!node) return nullptr;
  return CPLGetXMLValue(const_cast<CPLXMLNode*>(node), path, nullptr);
}

/// The child element at PATH below NODE, nullptr when absent.
inline const CPLXMLNode* xml_child(const CPLXMLNode* node, const char* path) {
  if (!node) return nullptr;
  return CPLGetXMLNode(const_cast<CPLXMLNode*>(node), path);
}

/// The 1-based lines of the first two start tags <NAME ...> of `text` (0
/// when there are fewer): where a repeated element is.
inline std::pair<long, long> start_tag_lines(std::string_view text, const std::string& name) {
  long found[2] = {0, 0};
  int n = 0;
  long line = 1;
  std::size_t counted = 0;
  const std::string tag = "<" + name;
  for (std::size_t at = text.find(tag); at != std::string_view::npos && n < 2;
       at = text.find(tag, at + 1)) {
    const std::size_t after = at + tag.size();
    if (after < text.size() && text[after] != '>' && text[after] != '/' && text[after] != ' ' &&
        text[after] != '\t' && text[after] != '\r' && text[after] != '\n')
      continue;
    for (; counted < at; ++counted)
      if (text[counted] == '\n') ++line;
    found[n++] = line;
  }
  return {found[0], found[1]};
}

/// Refuses a child element of PARENT that appears twice (GDAL and most
/// readers take the first, some the last: which one the writer meant is
/// unknown), naming both lines of `text`. For elements whose children are
/// distinct keys (an RPC's LINE_OFF, ..., LINE_NUM_COEFF_1, ...); `context`
/// names PARENT in the message.
inline void require_unique_children(const CPLXMLNode* parent, std::string_view text,
                                    const ErrorLocation& where, const std::string& context) {
  if (!parent) return;
  for (const CPLXMLNode* a = parent->psChild; a; a = a->psNext) {
    if (a->eType != CXT_Element) continue;
    for (const CPLXMLNode* b = a->psNext; b; b = b->psNext) {
      if (b->eType != CXT_Element || !EQUAL(a->pszValue, b->pszValue)) continue;
      const auto [first, second] = start_tag_lines(text, b->pszValue);
      ErrorLocation at = where.with_element(context + "." + b->pszValue);
      if (second > 0) at = at.with_line(second);
      throw Error(
          ErrorKind::InvalidContent, at,
          "the element appears twice" +
              (first > 0 ? " (first on line " + std::to_string(first) + ")" : std::string()) +
              "; expected each element once");
    }
  }
}

/// require_unique_children for PARENT and every element below it.
inline void require_unique_elements_below(const CPLXMLNode* parent, std::string_view text,
                                          const ErrorLocation& where, const std::string& context) {
  if (!parent) return;
  require_unique_children(parent, text, where, context);
  for (const CPLXMLNode* c = parent->psChild; c; c = c->psNext)
    if (c->eType == CXT_Element)
      require_unique_elements_below(c, text, where, context + "." + c->pszValue);
}

}  // namespace rfm::detail
