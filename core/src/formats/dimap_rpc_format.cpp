#include "formats/dimap_rpc_format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include "rfm/model/polynomial_terms.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "util/cpl_xml_document.hpp"

namespace rfm {

using detail::xml_child;
using detail::xml_text;
using detail::XmlDocument;

const char* to_string(DimapFlavour f) {
  switch (f) {
    case DimapFlavour::PhrDimapV1:
      return "PHR DIMAP v1";
    case DimapFlavour::DimapV2:
      return "DIMAP v2";
    case DimapFlavour::DimapV3:
      return "DIMAP v3";
  }
  return "DIMAP";
}

bool is_dimap_root_element(const std::string& name) {
  return name == "Dimap_Document" || name == "PHR_Dimap_Document";
}

namespace {

std::string excerpt(const char* s) {
  std::string e(s);
  if (e.size() > 40) e = e.substr(0, 40) + "...";
  for (char& c : e)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  return e;
}

// A required number at PATH below NODE; `context` names NODE in messages.
double required_number(const CPLXMLNode* node, const ErrorLocation& where,
                       const std::string& context, const std::string& path) {
  const char* v = xml_text(node, path.c_str());
  if (!v)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message(context + "." + path),
                "missing element " + context + "." + path + " (a number is required)");
  const std::optional<double> d = parse_double(v, false);
  if (!d)
    throw Error(ErrorKind::InvalidContent, where.with_element(context + "." + path),
                "expected a finite number, found '" + excerpt(v) + "'");
  return *d;
}

std::optional<double> optional_number(const CPLXMLNode* node, const ErrorLocation& where,
                                      const std::string& context, const std::string& path) {
  if (!xml_text(node, path.c_str())) return std::nullopt;
  return required_number(node, where, context, path);
}

// DIMAP v2/v3: twenty elements PREFIX_1 ... PREFIX_20.
Coefficients numbered_coefficients(const CPLXMLNode* node, const ErrorLocation& where,
                                   const std::string& context, const std::string& prefix) {
  Coefficients c{};
  for (int i = 0; i < kTermCount; ++i)
    c[i] = required_number(node, where, context, prefix + "_" + std::to_string(i + 1));
  return c;
}

bool has_numbered_coefficients(const CPLXMLNode* node, const std::string& prefix) {
  return xml_text(node, (prefix + "_1").c_str()) != nullptr;
}

// DIMAP v1: one element holding 40 numbers, 20 numerator then 20 denominator
// coefficients (RPC00B order; checked against the CNES location grid).
void forty_coefficients(const CPLXMLNode* node, const ErrorLocation& where,
                        const std::string& context, const char* name, Coefficients& num,
                        Coefficients& den) {
  const char* v = xml_text(node, name);
  if (!v)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message(context + "." + name),
                "missing element " + context + "." + name + " (40 numbers are required)");
  std::istringstream in(v);
  std::string token;
  std::vector<double> values;
  while (in >> token) {
    const std::optional<double> d = parse_double(token, false);
    if (!d)
      throw Error(ErrorKind::InvalidContent, where.with_element(context + "." + name),
                  "value " + std::to_string(values.size() + 1) + " is not a finite number: '" +
                      excerpt(token.c_str()) + "'");
    values.push_back(*d);
  }
  if (values.size() != 2 * kTermCount)
    throw Error(ErrorKind::InvalidContent, where.with_element(context + "." + name),
                "expected 40 numbers (20 numerator and 20 denominator coefficients), found " +
                    std::to_string(values.size()));
  std::copy(values.begin(), values.begin() + kTermCount, num.begin());
  std::copy(values.begin() + kTermCount, values.end(), den.begin());
}

// The two corners of a validity domain, FIRST_<A>, FIRST_<B>, LAST_<A>,
// LAST_<B> in that order; std::nullopt without the domain or any of them.
std::optional<std::array<double, 4>> corner_numbers(const CPLXMLNode* domain,
                                                    const ErrorLocation& where,
                                                    const std::string& context,
                                                    const std::string& a, const std::string& b) {
  if (!domain) return std::nullopt;
  std::array<double, 4> out{};
  const std::string names[4] = {"FIRST_" + a, "FIRST_" + b, "LAST_" + a, "LAST_" + b};
  bool all = true;
  for (int i = 0; i < 4; ++i) {
    const auto v = optional_number(domain, where, context, names[i]);
    if (v) out[i] = *v;
    all = all && v.has_value();
  }
  if (!all) return std::nullopt;
  return out;
}

// Ground validity from FIRST_LON/FIRST_LAT/LAST_LON/LAST_LAT; heights from
// offset +- scale (DIMAP gives no height range).
std::optional<GroundBox> ground_validity(const CPLXMLNode* domain, const ErrorLocation& where,
                                         const std::string& context, const Normalization& n) {
  const auto corners = corner_numbers(domain, where, context, "LON", "LAT");
  if (!corners) return std::nullopt;
  const auto [lon0, lat0, lon1, lat1] = *corners;
  GroundBox b;
  b.min_lon = std::min(lon0, lon1);
  b.max_lon = std::max(lon0, lon1);
  b.min_lat = std::min(lat0, lat1);
  b.max_lat = std::max(lat0, lat1);
  b.min_height = n.height_off - std::fabs(n.height_scale);
  b.max_height = n.height_off + std::fabs(n.height_scale);
  return b;
}

// Image validity: FIRST_/LAST_ROW/COL are indices of the first and last pixel
// in the file's own convention; pixel i (after subtracting SHIFT) covers
// [i, i+1] in GDAL's corner convention.
std::optional<ImageBox> image_validity(const CPLXMLNode* domain, const ErrorLocation& where,
                                       const std::string& context, double shift) {
  const auto corners = corner_numbers(domain, where, context, "ROW", "COL");
  if (!corners) return std::nullopt;
  const auto [r0, c0, r1, c1] = *corners;
  ImageBox b;
  b.min_row = std::min(r0, r1) - shift;
  b.max_row = std::max(r0, r1) - shift + 1.0;
  b.min_col = std::min(c0, c1) - shift;
  b.max_col = std::max(c0, c1) - shift + 1.0;
  return b;
}

// GDAL reads the children of Global_RFM (or of Rational_Function_Model).
const CPLXMLNode* find_global_rfm(const XmlDocument& doc, const ErrorLocation& where) {
  const CPLXMLNode* rfm = doc.find("Global_RFM");
  if (!rfm) rfm = doc.find("Rational_Function_Model");
  if (!rfm)
    throw Error(ErrorKind::NotAModel, where,
                "no Global_RFM element: this DIMAP document holds no RPC (expected an "
                "RPC_*.XML file of the product, not the DIM_*.XML)");
  return rfm;
}

// The ground-to-image RPC: Inverse_Model in DIMAP v2, GroundtoImage_Values
// in v3; sets the flavour and the element's name for messages.
const CPLXMLNode* find_ground_to_image(const CPLXMLNode* rfm, const std::string& ctx,
                                       const ErrorLocation& where, DimapFlavour& flavour,
                                       std::string& inverse_ctx) {
  const CPLXMLNode* inverse = xml_child(rfm, "Inverse_Model");
  inverse_ctx = ctx + ".Inverse_Model";
  flavour = DimapFlavour::DimapV2;
  if (!inverse) {
    inverse = xml_child(rfm, "GroundtoImage_Values");
    inverse_ctx = ctx + ".GroundtoImage_Values";
    flavour = DimapFlavour::DimapV3;
  }
  if (!inverse)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message(ctx + ".Inverse_Model"),
                "missing element " + ctx +
                    ".Inverse_Model (DIMAP v2) or .GroundtoImage_Values (DIMAP v3): the "
                    "ground-to-image RPC is required");
  return inverse;
}

// Pixel convention, as GDAL 3.6.2 (reader_pleiades.cpp): Pleiades 1A/1B and
// SPOT 6/7 DIMAP v2 count pixels from 1 (first pixel centre = 1,1), so 1 is
// subtracted. When an ImagetoGround_Validity_Domain exists (DIMAP v3,
// Pleiades Neo), GDAL 3.6.2 subtracts its FIRST_COL instead, from BOTH
// LINE_OFF and SAMP_OFF (0 in the known samples, so no shift).
// DOUBT: Airbus documents PNEO as 0-based pixel centre, which matches GDAL,
// but CNES shareloc treats DIMAP v3 as corner-based (subtracts 0.5); and
// using FIRST_COL for the line offset is GDAL's simplification. We replicate
// GDAL 3.6.2 so that our model equals what gdalwarp -rpc uses. (GDAL also
// prints the shifted offsets with %.15g; we keep the exact difference, so
// e.g. Ventoux's 21110.49999999999 - 1 differs from GDAL's 21109.5 by 1e-11.)
double v2_v3_offset_shift(const XmlDocument& doc, const ErrorLocation& where) {
  const CPLXMLNode* i2g_domain = doc.find("ImagetoGround_Validity_Domain");
  if (i2g_domain) {
    if (const auto fc =
            optional_number(i2g_domain, where, "ImagetoGround_Validity_Domain", "FIRST_COL"))
      return *fc;
  }
  return 1.0;
}

// One element of RFM_Validity and the normalization member it gives.
struct NormalizationElement {
  const char* path;
  double Normalization::*member;
};
using NormalizationElements = std::array<NormalizationElement, 10>;

// In document order, so that the first missing element is the one reported.
constexpr NormalizationElements kV2V3NormalizationElements{{
    {"LINE_OFF", &Normalization::line_off},
    {"SAMP_OFF", &Normalization::samp_off},
    {"LAT_OFF", &Normalization::lat_off},
    {"LONG_OFF", &Normalization::lon_off},
    {"HEIGHT_OFF", &Normalization::height_off},
    {"LINE_SCALE", &Normalization::line_scale},
    {"SAMP_SCALE", &Normalization::samp_scale},
    {"LAT_SCALE", &Normalization::lat_scale},
    {"LONG_SCALE", &Normalization::lon_scale},
    {"HEIGHT_SCALE", &Normalization::height_scale},
}};

// DIMAP v1 gives each normalization as x = (X - B) / A.
constexpr NormalizationElements kV1NormalizationElements{{
    {"Lon.A", &Normalization::lon_scale},
    {"Lon.B", &Normalization::lon_off},
    {"Lat.A", &Normalization::lat_scale},
    {"Lat.B", &Normalization::lat_off},
    {"Alt.A", &Normalization::height_scale},
    {"Alt.B", &Normalization::height_off},
    {"Col.A", &Normalization::samp_scale},
    {"Col.B", &Normalization::samp_off},
    {"Row.A", &Normalization::line_scale},
    {"Row.B", &Normalization::line_off},
}};

// The offsets and scales of RFM_Validity, image offsets shifted by `shift`.
Normalization read_normalization(const CPLXMLNode* validity, const ErrorLocation& where,
                                 const std::string& vctx, const NormalizationElements& elements,
                                 double shift) {
  Normalization n;
  for (const NormalizationElement& e : elements) {
    const bool image_offset =
        e.member == &Normalization::line_off || e.member == &Normalization::samp_off;
    n.*e.member = required_number(validity, where, vctx, e.path) - (image_offset ? shift : 0.0);
  }
  return n;
}

// The direct model: v2 tags its outputs SAMP_* (= longitude) and LINE_*
// (= latitude); v3 says LON_* / LAT_*. GDAL ignores it; we keep it when it
// is complete and well formed.
void read_v2_v3_direct_model(const CPLXMLNode* rfm, const std::string& ctx, bool v3,
                             const ErrorLocation& where, DimapRpc& out) {
  const CPLXMLNode* direct = xml_child(rfm, v3 ? "ImagetoGround_Values" : "Direct_Model");
  if (!direct) return;
  const std::string dctx = ctx + "." + direct->pszValue;
  const std::string lon = v3 ? "LON" : "SAMP";
  const std::string lat = v3 ? "LAT" : "LINE";
  out.direct_present = has_numbered_coefficients(direct, lon + "_NUM_COEFF");
  if (!out.direct_present) return;
  try {
    InverseRfm d;
    d.lon_num = numbered_coefficients(direct, where, dctx, lon + "_NUM_COEFF");
    d.lon_den = numbered_coefficients(direct, where, dctx, lon + "_DEN_COEFF");
    d.lat_num = numbered_coefficients(direct, where, dctx, lat + "_NUM_COEFF");
    d.lat_den = numbered_coefficients(direct, where, dctx, lat + "_DEN_COEFF");
    out.direct = d;
  } catch (const Error& e) {
    out.direct_problem = e.what();
  }
}

DimapRpc parse_v2_v3(const XmlDocument& doc, const ErrorLocation& where) {
  DimapRpc out;
  if (const char* p = xml_text(doc.root(), "Metadata_Identification.METADATA_PROFILE"))
    out.profile = p;
  const CPLXMLNode* rfm = find_global_rfm(doc, where);
  const std::string ctx = rfm->pszValue;
  std::string inverse_ctx;
  const CPLXMLNode* inverse = find_ground_to_image(rfm, ctx, where, out.flavour, inverse_ctx);
  const CPLXMLNode* validity = xml_child(rfm, "RFM_Validity");
  if (!validity)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message(ctx + ".RFM_Validity"),
                "missing element " + ctx + ".RFM_Validity");
  const std::string vctx = ctx + ".RFM_Validity";
  out.offset_shift = v2_v3_offset_shift(doc, where);

  RfmModel& m = out.model;
  m.norm = read_normalization(validity, where, vctx, kV2V3NormalizationElements, out.offset_shift);
  m.line_num = numbered_coefficients(inverse, where, inverse_ctx, "LINE_NUM_COEFF");
  m.line_den = numbered_coefficients(inverse, where, inverse_ctx, "LINE_DEN_COEFF");
  m.samp_num = numbered_coefficients(inverse, where, inverse_ctx, "SAMP_NUM_COEFF");
  m.samp_den = numbered_coefficients(inverse, where, inverse_ctx, "SAMP_DEN_COEFF");

  const bool v3 = out.flavour == DimapFlavour::DimapV3;
  const char* g_domain_name =
      v3 ? "GroundtoImage_Validity_Domain" : "Inverse_Model_Validity_Domain";
  const char* i_domain_name = v3 ? "ImagetoGround_Validity_Domain" : "Direct_Model_Validity_Domain";
  m.ground_validity = ground_validity(xml_child(validity, g_domain_name), where,
                                      vctx + "." + g_domain_name, m.norm);
  m.image_validity = image_validity(xml_child(validity, i_domain_name), where,
                                    vctx + "." + i_domain_name, out.offset_shift);
  read_v2_v3_direct_model(rfm, ctx, v3, where, out);
  return out;
}

DimapRpc parse_v1(const XmlDocument& doc, const ErrorLocation& where) {
  DimapRpc out;
  out.flavour = DimapFlavour::PhrDimapV1;
  if (const char* p = xml_text(doc.root(), "Metadata_Identification.METADATA_PROFILE"))
    out.profile = p;
  const CPLXMLNode* rfm = xml_child(doc.root(), "Geoposition.Rational_Sensor_Model.Global_RFM");
  if (!rfm) rfm = doc.find("Global_RFM");
  if (!rfm)
    throw Error(ErrorKind::NotAModel, where,
                "missing element Geoposition.Rational_Sensor_Model.Global_RFM: this PHR DIMAP "
                "document holds no rational function model");
  const std::string ctx = "Global_RFM";
  const CPLXMLNode* inverse = xml_child(rfm, "Inverse_Model");
  if (!inverse)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message("Global_RFM.Inverse_Model"),
                "missing element Global_RFM.Inverse_Model (F_COL and F_ROW are required)");
  const CPLXMLNode* validity = xml_child(rfm, "RFM_Validity");
  if (!validity)
    throw Error(ErrorKind::InvalidContent, where.with_key_in_message("Global_RFM.RFM_Validity"),
                "missing element Global_RFM.RFM_Validity");
  const std::string vctx = ctx + ".RFM_Validity";

  // DIMAP v1 counts pixels from 1 like v2 (Col.B = 20000.5 for 40000
  // columns, Direct_Model_Validity_Domain FIRST_COL = 1); confirmed against
  // the CNES location grid (tests/all_shared_rpc_test.cpp).
  out.offset_shift = 1.0;
  RfmModel& m = out.model;
  m.norm = read_normalization(validity, where, vctx, kV1NormalizationElements, out.offset_shift);
  const Normalization& n = m.norm;
  forty_coefficients(inverse, where, ctx + ".Inverse_Model", "F_COL", m.samp_num, m.samp_den);
  forty_coefficients(inverse, where, ctx + ".Inverse_Model", "F_ROW", m.line_num, m.line_den);
  m.ground_validity = ground_validity(xml_child(validity, "Inverse_Model_Validity_Domain"), where,
                                      vctx + ".Inverse_Model_Validity_Domain", n);
  m.image_validity = image_validity(xml_child(validity, "Direct_Model_Validity_Domain"), where,
                                    vctx + ".Direct_Model_Validity_Domain", out.offset_shift);
  const CPLXMLNode* direct = xml_child(rfm, "Direct_Model");
  out.direct_present = direct && (xml_text(direct, "F_LON") || xml_text(direct, "F_LAT"));
  if (out.direct_present) {
    try {
      InverseRfm d;
      forty_coefficients(direct, where, ctx + ".Direct_Model", "F_LON", d.lon_num, d.lon_den);
      forty_coefficients(direct, where, ctx + ".Direct_Model", "F_LAT", d.lat_num, d.lat_den);
      out.direct = d;
    } catch (const Error& e) {
      out.direct_problem = e.what();
    }
  }
  return out;
}

}  // namespace

DimapRpc parse_dimap_rpc(const std::string& text, const ErrorLocation& where) {
  const XmlDocument doc(text, where);
  const CPLXMLNode* root = doc.root();
  const std::string name = root ? root->pszValue : "";
  // Every element of the model once: which of two LINE_OFF the writer
  // meant is unknown (GDAL takes the first).
  const CPLXMLNode* rfm = doc.find("Global_RFM");
  if (!rfm) rfm = doc.find("Rational_Function_Model");
  if (rfm) detail::require_unique_elements_below(rfm, text, where, rfm->pszValue);
  DimapRpc out;
  if (name == "Dimap_Document")
    out = parse_v2_v3(doc, where);
  else if (name == "PHR_Dimap_Document")
    out = parse_v1(doc, where);
  else
    throw Error(ErrorKind::NotAModel, where,
                "root element is <" + name +
                    ">, expected <Dimap_Document> (DIMAP v2/v3 RPC_*.XML) or "
                    "<PHR_Dimap_Document> (CNES PHR DIMAP v1)");
  out.model.validate(where);
  out.model.source_path = where.file;
  out.model.source_format = out.flavour == DimapFlavour::PhrDimapV1 ? "DIMAP_V1"
                            : out.flavour == DimapFlavour::DimapV3  ? "DIMAP_V3"
                                                                    : "DIMAP_V2";
  return out;
}

DimapRpc read_dimap_rpc_file(const std::string& path) {
  return parse_dimap_rpc(read_text_file(path), path);
}

RfmModel read_dimap_rpc(const std::string& path) {
  return read_dimap_rpc_file(path).model;
}

}  // namespace rfm
