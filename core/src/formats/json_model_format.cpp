// The project's own JSON model format, version 1 (docs/model-json.md).
#include "formats/json_model_format.hpp"

#include <proj.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "formats/rpc_text_support.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "util/json_document.hpp"

namespace rfm {

namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

constexpr const char* kFormatTag = "rfm-model";
constexpr int kFormatVersion = 1;
constexpr const char* kGroundCrs = "EPSG:4979";
/// The only image convention of version 1: (0,0) is the centre of the first
/// (top-left) pixel, as in NITF RPC00B. It applies to every image coordinate
/// in the file (line_off, samp_off and image_validity).
constexpr const char* kPixelConvention = "rpc00b-center";

/// One number of an object of the file and the member that holds it; the
/// tables below give the keys in the order they are read and written.
template <class Record>
struct NumberField {
  const char* key;
  double Record::*member;
};

constexpr std::array<NumberField<Normalization>, 10> kNormalizationFields{{
    {"line_off", &Normalization::line_off},
    {"samp_off", &Normalization::samp_off},
    {"lat_off", &Normalization::lat_off},
    {"lon_off", &Normalization::lon_off},
    {"height_off", &Normalization::height_off},
    {"line_scale", &Normalization::line_scale},
    {"samp_scale", &Normalization::samp_scale},
    {"lat_scale", &Normalization::lat_scale},
    {"lon_scale", &Normalization::lon_scale},
    {"height_scale", &Normalization::height_scale},
}};

constexpr std::array<NumberField<GroundBox>, 6> kGroundValidityFields{{
    {"min_lon", &GroundBox::min_lon},
    {"max_lon", &GroundBox::max_lon},
    {"min_lat", &GroundBox::min_lat},
    {"max_lat", &GroundBox::max_lat},
    {"min_height", &GroundBox::min_height},
    {"max_height", &GroundBox::max_height},
}};

/// Centre based in the file, GDAL's corner convention in ImageBox.
constexpr std::array<NumberField<ImageBox>, 4> kImageValidityFields{{
    {"min_col", &ImageBox::min_col},
    {"max_col", &ImageBox::max_col},
    {"min_row", &ImageBox::min_row},
    {"max_row", &ImageBox::max_row},
}};

/// The Brown-Conrady distortion (brown_conrady_distortion.hpp), RPC00B pixels.
constexpr std::array<NumberField<BrownConradyDistortion>, 9> kDistortionFields{{
    {"principal_col", &BrownConradyDistortion::principal_col},
    {"principal_row", &BrownConradyDistortion::principal_row},
    {"scale_col", &BrownConradyDistortion::scale_col},
    {"scale_row", &BrownConradyDistortion::scale_row},
    {"k1", &BrownConradyDistortion::k1},
    {"k2", &BrownConradyDistortion::k2},
    {"k3", &BrownConradyDistortion::k3},
    {"p1", &BrownConradyDistortion::p1},
    {"p2", &BrownConradyDistortion::p2},
}};

/// The numbers of the correction grid's lattice (correction_grid.hpp).
constexpr std::array<NumberField<CorrectionGrid>, 4> kGridLatticeFields{{
    {"row_origin", &CorrectionGrid::row_origin},
    {"col_origin", &CorrectionGrid::col_origin},
    {"row_spacing", &CorrectionGrid::row_spacing},
    {"col_spacing", &CorrectionGrid::col_spacing},
}};

template <class Record, std::size_t N>
ordered_json number_fields_json(const Record& record,
                                const std::array<NumberField<Record>, N>& fields) {
  ordered_json obj;
  for (const NumberField<Record>& f : fields) obj[f.key] = record.*f.member;
  return obj;
}

const char* type_name(const json& v) {
  return v.type_name();
}

class Reader {
 public:
  /// `kind` of every error: a document without the rfm-model tag is not a
  /// model of this format at all.
  Reader(const ErrorLocation& where, ErrorKind kind) : where_(where), kind_(kind) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(kind_, key.empty() ? where_ : where_.with_key(key), what);
  }

  /// Rejects keys of `obj` that are not in `allowed` (catches typos).
  void only_keys(const json& obj, const std::string& path,
                 std::initializer_list<const char*> allowed) const {
    only_keys_of<std::initializer_list<const char*>>(obj, path, allowed);
  }

  /// The object at KEY of OBJ, holding exactly the numbers of FIELDS.
  template <class Record, std::size_t N>
  Record number_fields(const json& obj, const char* key,
                       const std::array<NumberField<Record>, N>& fields) const {
    const json& o = object(obj, "", key);
    std::array<const char*, N> keys{};
    for (std::size_t i = 0; i < N; ++i) keys[i] = fields[i].key;
    only_keys_of(o, key, keys);
    Record record;
    for (const NumberField<Record>& f : fields) record.*f.member = number(o, key, f.key);
    return record;
  }

  template <class Keys>
  void only_keys_of(const json& obj, const std::string& path, const Keys& allowed) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(join(path, it.key()), "unknown key; expected one of: " + list);
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  const json& member(const json& obj, const std::string& path, const char* key,
                     const char* expected) const {
    const auto it = obj.find(key);
    if (it == obj.end())
      throw Error(kind_, where_.with_key_in_message(join(path, key)),
                  std::string("missing key ") + join(path, key) + " (" + expected + ")");
    return *it;
  }

  const json& object(const json& obj, const std::string& path, const char* key) const {
    const json& v = member(obj, path, key, "an object is required");
    if (!v.is_object())
      fail(join(path, key), std::string("expected an object, found ") + type_name(v));
    return v;
  }

  double number(const json& v, const std::string& key) const {
    if (!v.is_number())
      fail(key, std::string("expected a finite number, found ") + type_name(v) + " " +
                    excerpt(v.dump()));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "expected a finite number, found " + excerpt(v.dump()));
    return d;
  }

  double number(const json& obj, const std::string& path, const char* key) const {
    return number(member(obj, path, key, "a number is required"), join(path, key));
  }

  std::string string(const json& obj, const std::string& path, const char* key,
                     const char* expected) const {
    const json& v = member(obj, path, key, expected);
    if (!v.is_string())
      fail(join(path, key), std::string("expected a string (") + expected + "), found " +
                                type_name(v) + " " + excerpt(v.dump()));
    return v.get<std::string>();
  }

  Coefficients coefficients(const json& obj, const char* key) const {
    return coefficients(obj, "", key);
  }

  Coefficients coefficients(const json& obj, const std::string& path, const char* key) const {
    const std::string name = join(path, key);
    const json& v = member(obj, path, key, "an array of 20 numbers is required");
    if (!v.is_array())
      fail(name, std::string("expected an array of 20 numbers, found ") + type_name(v));
    if (v.size() != static_cast<std::size_t>(kTermCount))
      fail(name, "expected 20 coefficients (RPC00B term order), found " + std::to_string(v.size()));
    Coefficients c{};
    for (int i = 0; i < kTermCount; ++i)
      c[i] = number(v[static_cast<std::size_t>(i)], name + "[" + std::to_string(i) + "]");
    return c;
  }

  static std::string excerpt(const std::string& s) {
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
  }

 private:
  const ErrorLocation& where_;
  ErrorKind kind_;
};

/// "" when PROJ knows `crs` as a horizontal geographic or projected CRS,
/// otherwise what is wrong with it.
std::string check_ground_crs(const std::string& crs) {
  PJ_CONTEXT* ctx = proj_context_create();
  proj_log_level(ctx, PJ_LOG_NONE);
  PJ* pj = proj_create(ctx, crs.c_str());
  std::string problem;
  if (!pj) {
    problem = "is not a CRS PROJ knows";
  } else {
    const PJ_TYPE t = proj_get_type(pj);
    if (t != PJ_TYPE_GEOGRAPHIC_2D_CRS && t != PJ_TYPE_GEOGRAPHIC_3D_CRS &&
        t != PJ_TYPE_PROJECTED_CRS)
      problem = "is not a horizontal geographic or projected CRS";
    proj_destroy(pj);
  }
  proj_context_destroy(ctx);
  return problem;
}

/// The document as JSON; a syntax error names the line and the key it is in,
/// a key that appears twice both lines.
json parse_json_document(const std::string& text, const ErrorLocation& where) {
  return detail::parse_json_text(text, where, "an rfm-model JSON document");
}

/// A JSON object with only the keys of version 1, "format" and "version".
void check_document_header(const Reader& r, const json& doc) {
  if (!doc.is_object())
    r.fail("",
           std::string("expected a JSON object (an rfm-model document), found ") + type_name(doc));
  r.only_keys(doc, "",
              {"format",           "version",         "comment",        "ground_crs",
               "pixel_convention", "normalization",   "variant",        "line_num_coeff",
               "line_den_coeff",   "samp_num_coeff",  "samp_den_coeff", "err_bias",
               "err_rand",         "ground_validity", "image_validity", "affine_correction",
               "distortion",       "correction_grid", "inverse",        "fit_report"});

  const std::string format = r.string(doc, "", "format", "\"rfm-model\"");
  if (format != kFormatTag)
    r.fail("format", "expected \"rfm-model\", found \"" + Reader::excerpt(format) + "\"");
  const json& version = r.member(doc, "", "version", "the integer 1");
  if (!version.is_number_integer() && !version.is_number_unsigned())
    r.fail("version", "expected the integer 1, found " + Reader::excerpt(version.dump()));
  if (version.get<long long>() != kFormatVersion)
    r.fail("version", "this reader knows version 1 only, found " + version.dump());

  if (doc.contains("comment") && !doc["comment"].is_string())
    r.fail("comment", std::string("expected a string, found ") + type_name(doc["comment"]));
}

/// "ground_crs": "" for the default EPSG:4979, else the CRS given.
std::string read_ground_crs(const Reader& r, const json& doc) {
  if (!doc.contains("ground_crs")) return "";
  const std::string crs = r.string(doc, "", "ground_crs", "\"EPSG:4979\"");
  if (crs == kGroundCrs) return "";
  // Another CRS is allowed when PROJ knows it as a horizontal geographic or
  // projected CRS (RfmTransformer converts; docs/plugin.md).
  const std::string problem = check_ground_crs(crs);
  if (!problem.empty())
    r.fail("ground_crs",
           "expected \"EPSG:4979\" (WGS84 longitude, latitude, ellipsoidal height) or a "
           "horizontal geographic or projected CRS PROJ knows; \"" +
               Reader::excerpt(crs) + "\" " + problem);
  return crs;
}

void check_pixel_convention(const Reader& r, const json& doc) {
  const std::string pixels =
      r.string(doc, "", "pixel_convention", "\"rpc00b-center\": (0,0) is the first pixel's centre");
  if (pixels != kPixelConvention)
    r.fail("pixel_convention",
           "expected \"rpc00b-center\" ((0,0) is the centre of the first pixel, as in NITF "
           "RPC00B), found \"" +
               Reader::excerpt(pixels) + "\"");
}

Normalization read_normalization(const Reader& r, const json& doc) {
  const Normalization norm = r.number_fields(doc, "normalization", kNormalizationFields);
  for (const auto& [key, value] :
       {std::pair{"line_scale", norm.line_scale}, std::pair{"samp_scale", norm.samp_scale},
        std::pair{"lat_scale", norm.lat_scale}, std::pair{"lon_scale", norm.lon_scale},
        std::pair{"height_scale", norm.height_scale}})
    if (value == 0.0) r.fail(std::string("normalization.") + key, "a scale must not be zero");
  return norm;
}

std::optional<GroundBox> read_ground_validity(const Reader& r, const json& doc) {
  if (!doc.contains("ground_validity")) return std::nullopt;
  return r.number_fields(doc, "ground_validity", kGroundValidityFields);
}

std::optional<ImageBox> read_image_validity(const Reader& r, const json& doc) {
  if (!doc.contains("image_validity")) return std::nullopt;
  ImageBox b = r.number_fields(doc, "image_validity", kImageValidityFields);
  // The file is centre based; RfmModel's box uses GDAL's corner convention.
  for (const NumberField<ImageBox>& f : kImageValidityFields) b.*f.member += kRpcToGdalPixelShift;
  return b;
}

/// The variant is informational, but it must agree with the coefficients.
void check_variant(const Reader& r, const json& doc, const RfmModel& m) {
  if (!doc.contains("variant")) return;
  const json& v = r.object(doc, "", "variant");
  r.only_keys(v, "variant", {"order", "denominator"});
  if (v.contains("order")) {
    const json& o = v["order"];
    if (!o.is_number_integer() && !o.is_number_unsigned())
      r.fail("variant.order", "expected an integer 1, 2 or 3, found " + Reader::excerpt(o.dump()));
    if (o.get<long long>() != m.order())
      r.fail("variant.order", "says " + o.dump() + " but the coefficients are of order " +
                                  std::to_string(m.order()));
  }
  if (v.contains("denominator")) {
    const std::string d =
        r.string(v, "variant", "denominator", "\"separate\", \"common\" or \"none\"");
    if (d != "separate" && d != "common" && d != "none")
      r.fail("variant.denominator",
             "expected \"separate\", \"common\" or \"none\", found \"" + Reader::excerpt(d) + "\"");
    if (d != to_string(m.denominator()))
      r.fail("variant.denominator",
             "says \"" + d + "\" but the coefficients give \"" + to_string(m.denominator()) + "\"");
  }
}

/// The affine-corrected RFM (affine_correction.hpp, docs/plugin.md):
/// {"row": [u1, v1, w1], "col": [u2, v2, w2]}, RPC00B pixels.
std::optional<AffineCorrection> read_affine_correction(const Reader& r, const json& doc) {
  if (!doc.contains("affine_correction")) return std::nullopt;
  const json& a = r.object(doc, "", "affine_correction");
  r.only_keys(a, "affine_correction", {"row", "col"});
  AffineCorrection c;
  for (const auto& [key, target] : {std::pair{"row", &c.row}, std::pair{"col", &c.col}}) {
    const std::string path = std::string("affine_correction.") + key;
    const json& v = r.member(a, "affine_correction", key, "an array of 3 numbers");
    if (!v.is_array() || v.size() != 3)
      r.fail(path, "expected an array of 3 numbers [u, v, w] (RFM = u*row + v*col + w), found " +
                       Reader::excerpt(v.dump()));
    for (std::size_t i = 0; i < 3; ++i)
      (*target)[i] = r.number(v[i], path + "[" + std::to_string(i) + "]");
  }
  if (!(std::fabs(c.determinant()) > 1e-12))
    r.fail("affine_correction", "the 2x2 part [[u1, v1], [u2, v2]] is singular (determinant " +
                                    std::to_string(c.determinant()) + ")");
  return c;
}

/// The lens distortion (docs/model-json.md): exactly the numbers of
/// kDistortionFields; finite, positive scales (validate()).
std::optional<BrownConradyDistortion> read_distortion(const Reader& r, const json& doc,
                                                      const ErrorLocation& where) {
  if (!doc.contains("distortion")) return std::nullopt;
  const BrownConradyDistortion d = r.number_fields(doc, "distortion", kDistortionFields);
  d.validate(where);
  return d;
}

/// The correction grid (docs/model-json.md): the lattice, the node counts
/// and rows x cols coefficients per component; validate() bounds its slope.
std::optional<CorrectionGrid> read_correction_grid(const Reader& r, const json& doc,
                                                   const ErrorLocation& where) {
  if (!doc.contains("correction_grid")) return std::nullopt;
  const char* key = "correction_grid";
  const json& o = r.object(doc, "", key);
  r.only_keys(
      o, key,
      {"row_origin", "col_origin", "row_spacing", "col_spacing", "rows", "cols", "d_row", "d_col"});
  CorrectionGrid g;
  for (const NumberField<CorrectionGrid>& f : kGridLatticeFields)
    g.*f.member = r.number(o, key, f.key);
  for (const auto& [name, target] : {std::pair{"rows", &g.rows}, std::pair{"cols", &g.cols}}) {
    const json& v = r.member(o, key, name, "a positive integer");
    if (!v.is_number_integer() && !v.is_number_unsigned())
      r.fail(Reader::join(key, name),
             "expected a positive integer, found " + Reader::excerpt(v.dump()));
    const long long n = v.get<long long>();
    if (n < 1 || n > (1 << 22))
      r.fail(Reader::join(key, name), "expected 1 to 4194304 nodes, found " + v.dump());
    *target = static_cast<int>(n);
  }
  const double count = static_cast<double>(g.rows) * static_cast<double>(g.cols);
  if (count > static_cast<double>(1 << 22))
    r.fail(Reader::join(key, "rows"), "rows x cols exceeds 4194304 nodes");
  const std::size_t n = static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols);
  for (const auto& [name, target] : {std::pair{"d_row", &g.d_row}, std::pair{"d_col", &g.d_col}}) {
    const std::string path = Reader::join(key, name);
    const json& v = r.member(o, key, name, "an array of rows x cols numbers");
    if (!v.is_array() || v.size() != n)
      r.fail(path,
             "expected an array of rows x cols = " + std::to_string(n) + " numbers, found " +
                 (v.is_array() ? std::to_string(v.size()) + " values" : std::string(type_name(v))));
    target->resize(n);
    for (std::size_t i = 0; i < n; ++i)
      (*target)[i] = r.number(v[i], path + "[" + std::to_string(i) + "]");
  }
  g.validate(where);
  return g;
}

/// The fitted inverse RFM (inverse_rfm.hpp, docs/plugin.md), 4 x 20
/// coefficients; an empty object is accepted as "none".
std::optional<InverseRfm> read_inverse(const Reader& r, const json& doc) {
  if (!doc.contains("inverse")) return std::nullopt;
  const json& v = r.object(doc, "", "inverse");
  if (v.empty()) return std::nullopt;
  r.only_keys(v, "inverse", {"lon_num_coeff", "lon_den_coeff", "lat_num_coeff", "lat_den_coeff"});
  InverseRfm inv;
  inv.lon_num = r.coefficients(v, "inverse", "lon_num_coeff");
  inv.lon_den = r.coefficients(v, "inverse", "lon_den_coeff");
  inv.lat_num = r.coefficients(v, "inverse", "lat_num_coeff");
  inv.lat_den = r.coefficients(v, "inverse", "lat_den_coeff");
  return inv;
}

// The model of the document (docs/model-json.md). A document without the
// rfm-model tag is not a model of this format at all.
RfmModel model_of_document(const json& doc, const ErrorLocation& where) {
  const bool tagged = doc.is_object() && doc.contains("format") && doc["format"] == kFormatTag;
  const Reader r(where, tagged ? ErrorKind::InvalidContent : ErrorKind::NotAModel);
  check_document_header(r, doc);
  RfmModel m;
  m.ground_crs = read_ground_crs(r, doc);
  check_pixel_convention(r, doc);
  m.norm = read_normalization(r, doc);
  m.line_num = r.coefficients(doc, "line_num_coeff");
  m.line_den = r.coefficients(doc, "line_den_coeff");
  m.samp_num = r.coefficients(doc, "samp_num_coeff");
  m.samp_den = r.coefficients(doc, "samp_den_coeff");
  if (doc.contains("err_bias")) m.err_bias = r.number(doc, "", "err_bias");
  if (doc.contains("err_rand")) m.err_rand = r.number(doc, "", "err_rand");
  m.ground_validity = read_ground_validity(r, doc);
  m.image_validity = read_image_validity(r, doc);
  check_variant(r, doc, m);
  m.affine_correction = read_affine_correction(r, doc);
  m.distortion = read_distortion(r, doc, where);
  m.correction_grid = read_correction_grid(r, doc, where);
  m.inverse = read_inverse(r, doc);
  // "fit_report" is reserved for later versions of this reader and ignored.

  m.validate(where);
  m.source_path = where.file;
  m.source_format = "JSON";
  return m;
}

}  // namespace

RfmModel parse_json_model(const std::string& text, const ErrorLocation& where) {
  detail::require_text(text, where, "an rfm-model JSON document");
  const json doc = parse_json_document(text, where);
  try {
    return model_of_document(doc, where);
  } catch (const json::exception& e) {
    // Every access is checked first; a value nlohmann still refuses is
    // bad content, never an exception of its own reaching the caller.
    throw Error(ErrorKind::InvalidContent, where,
                std::string("unexpected content in the JSON model: ") + e.what());
  }
}

RfmModel read_json_model(const std::string& path) {
  RfmModel model = parse_json_model(read_text_file(path), path);
  model.source_path = path;
  return model;
}

std::string format_json_model(const RfmModel& m) {
  m.validate(m.source_path);
  ordered_json doc;
  doc["format"] = kFormatTag;
  doc["version"] = kFormatVersion;
  doc["ground_crs"] = m.ground_crs.empty() ? std::string(kGroundCrs) : m.ground_crs;
  doc["pixel_convention"] = kPixelConvention;
  doc["normalization"] = number_fields_json(m.norm, kNormalizationFields);
  doc["variant"] = {{"order", m.order()}, {"denominator", to_string(m.denominator())}};
  auto array = [](const Coefficients& c) {
    ordered_json a = ordered_json::array();
    for (double v : c) a.push_back(v);
    return a;
  };
  doc["line_num_coeff"] = array(m.line_num);
  doc["line_den_coeff"] = array(m.line_den);
  doc["samp_num_coeff"] = array(m.samp_num);
  doc["samp_den_coeff"] = array(m.samp_den);
  if (m.err_bias >= 0.0) doc["err_bias"] = m.err_bias;
  if (m.err_rand >= 0.0) doc["err_rand"] = m.err_rand;
  if (m.ground_validity)
    doc["ground_validity"] = number_fields_json(*m.ground_validity, kGroundValidityFields);
  if (m.image_validity) {
    ImageBox centred = *m.image_validity;
    for (const NumberField<ImageBox>& f : kImageValidityFields)
      centred.*f.member -= kRpcToGdalPixelShift;
    doc["image_validity"] = number_fields_json(centred, kImageValidityFields);
  }
  if (m.inverse) {
    doc["inverse"] = {{"lon_num_coeff", array(m.inverse->lon_num)},
                      {"lon_den_coeff", array(m.inverse->lon_den)},
                      {"lat_num_coeff", array(m.inverse->lat_num)},
                      {"lat_den_coeff", array(m.inverse->lat_den)}};
  }
  if (m.affine_correction) {
    const AffineCorrection& c = *m.affine_correction;
    doc["affine_correction"] = {{"row", {c.row[0], c.row[1], c.row[2]}},
                                {"col", {c.col[0], c.col[1], c.col[2]}}};
  }
  if (m.distortion) doc["distortion"] = number_fields_json(*m.distortion, kDistortionFields);
  if (m.correction_grid) {
    const CorrectionGrid& g = *m.correction_grid;
    ordered_json o = number_fields_json(g, kGridLatticeFields);
    o["rows"] = g.rows;
    o["cols"] = g.cols;
    o["d_row"] = g.d_row;
    o["d_col"] = g.d_col;
    doc["correction_grid"] = std::move(o);
  }
  return doc.dump(2) + "\n";
}

}  // namespace rfm
