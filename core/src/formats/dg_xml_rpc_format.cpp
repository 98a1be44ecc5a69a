#include "formats/dg_xml_rpc_format.hpp"

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/text.hpp"
#include "util/cpl_xml_document.hpp"

namespace rfm {

bool is_dg_xml_root_element(const std::string& name) {
  return name == "isd";
}

namespace {

// RPC domain key <- element below RPB.IMAGE, as GDAL's DG reader maps them.
struct KeyMap {
  const char* key;
  const char* element;
};
constexpr KeyMap kRpbElements[] = {
    {"ERR_BIAS", "ERRBIAS"},
    {"ERR_RAND", "ERRRAND"},
    {"LINE_OFF", "LINEOFFSET"},
    {"SAMP_OFF", "SAMPOFFSET"},
    {"LAT_OFF", "LATOFFSET"},
    {"LONG_OFF", "LONGOFFSET"},
    {"HEIGHT_OFF", "HEIGHTOFFSET"},
    {"LINE_SCALE", "LINESCALE"},
    {"SAMP_SCALE", "SAMPSCALE"},
    {"LAT_SCALE", "LATSCALE"},
    {"LONG_SCALE", "LONGSCALE"},
    {"HEIGHT_SCALE", "HEIGHTSCALE"},
    {"LINE_NUM_COEFF", "LINENUMCOEFList.LINENUMCOEF"},
    {"LINE_DEN_COEFF", "LINEDENCOEFList.LINEDENCOEF"},
    {"SAMP_NUM_COEFF", "SAMPNUMCOEFList.SAMPNUMCOEF"},
    {"SAMP_DEN_COEFF", "SAMPDENCOEFList.SAMPDENCOEF"},
};

const KeyMap* element_of(const std::string& rpc_key) {
  for (const KeyMap& k : kRpbElements)
    if (rpc_key == k.key) return &k;
  return nullptr;
}

// Child element lookup ignoring case, as GDAL's CSLFetchNameValue does on the
// flattened list (DG files spell LINENUMCOEFList with mixed case).
const CPLXMLNode* child_nocase(const CPLXMLNode* node, const std::string& name) {
  for (const CPLXMLNode* c = node ? node->psChild : nullptr; c; c = c->psNext) {
    if (c->eType != CXT_Element) continue;
    if (iequals(c->pszValue, name)) return c;
  }
  return nullptr;
}

const CPLXMLNode* path_nocase(const CPLXMLNode* node, const std::string& path) {
  std::size_t b = 0;
  while (node && b <= path.size()) {
    const std::size_t e = path.find('.', b);
    node = child_nocase(node, path.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return node;
}

std::string element_text(const CPLXMLNode* node) {
  std::string s;
  for (const CPLXMLNode* c = node ? node->psChild : nullptr; c; c = c->psNext)
    if (c->eType == CXT_Text) s += c->pszValue;
  return s;
}

}  // namespace

RfmModel parse_dg_xml_rpc(const std::string& text, const ErrorLocation& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* root = doc.root();
  const std::string name = root ? root->pszValue : "";
  if (!is_dg_xml_root_element(name))
    throw Error(ErrorKind::NotAModel, where,
                "root element is <" + name + ">, expected <isd> (DigitalGlobe/Maxar product XML)");
  const CPLXMLNode* image = path_nocase(root, "RPB.IMAGE");
  if (!image)
    throw Error(ErrorKind::NotAModel, where,
                "no RPB.IMAGE element: this DigitalGlobe XML holds no RPC (expected "
                "<isd><RPB><IMAGE>...)");
  // Every element of the RPC once: which of two LINEOFFSET the writer meant
  // is unknown.
  detail::require_unique_elements_below(image, text, where, "RPB.IMAGE");
  KeyValues items;
  for (const KeyMap& k : kRpbElements) {
    const CPLXMLNode* e = path_nocase(image, k.element);
    if (e)
      items.emplace_back(k.key, element_text(e));
    else if (std::string(k.key).rfind("ERR_", 0) != 0)
      throw Error(
          ErrorKind::InvalidContent,
          where.with_key_in_message(std::string("RPB.IMAGE.") + k.element),
          std::string("missing element RPB.IMAGE.") + k.element + " (RPC " + k.key + ", required)");
  }
  RfmModel m;
  try {
    m = model_from_rpc_metadata(items, where);
  } catch (const Error& e) {
    // Re-addressed to the element the value came from; the message keeps
    // the RPC key it maps to.
    const KeyMap* k = element_of(e.location().key);
    if (!k || e.location().key_label.empty()) throw;
    throw Error(e.kind(), where.with_element(std::string("RPB.IMAGE.") + k->element),
                e.message() + " (RPC " + k->key + ")");
  }
  m.source_path = where.file;
  m.source_format = "DG_XML";
  return m;
}

RfmModel read_dg_xml_rpc(const std::string& path) {
  return parse_dg_xml_rpc(read_text_file(path), path);
}

}  // namespace rfm
