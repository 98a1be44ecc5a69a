#include "rfm/model/rfm_model.hpp"

#include <cmath>

#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

const char* to_string(Denominator d) {
  switch (d) {
    case Denominator::Separate:
      return "separate";
    case Denominator::Common:
      return "common";
    case Denominator::None:
      return "none";
  }
  return "separate";
}

Denominator denominator_from_string(const std::string& s) {
  if (s == "separate") return Denominator::Separate;
  if (s == "common") return Denominator::Common;
  if (s == "none") return Denominator::None;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("FitOptions.denominator"),
              "expected 'separate', 'common' or 'none', found '" + s + "'");
}

namespace {

int polynomial_order(const Coefficients& c) {
  int order = 0;
  for (int i = 0; i < kTermCount; ++i)
    if (c[i] != 0.0 && kTermDegree[i] > order) order = kTermDegree[i];
  return order;
}

bool is_unit_polynomial(const Coefficients& c) {
  if (c[0] == 0.0) return false;
  for (int i = 1; i < kTermCount; ++i)
    if (c[i] != 0.0) return false;
  return true;
}

void require_finite(const ErrorLocation& where, const char* key, double v) {
  if (!std::isfinite(v))
    throw Error(ErrorKind::InvalidContent, where.with_key(key),
                "expected a finite number, found " + std::to_string(v));
}

void require_scale(const ErrorLocation& where, const char* key, double v) {
  require_finite(where, key, v);
  if (v == 0.0)
    throw Error(ErrorKind::InvalidContent, where.with_key(key), "a scale must not be zero");
}

// The range of a value, in the words of its message: "expected a latitude
// offset (degrees) in [-90, 90], found 200".
void require_range(const ErrorLocation& where, const char* key, double v, double lo, double hi,
                   const char* what) {
  if (!(v >= lo && v <= hi))
    throw Error(ErrorKind::InvalidContent, where.with_key(key),
                std::string("expected ") + what + " in [" + format_double(lo) + ", " +
                    format_double(hi) + "], found " + format_double(v));
}

// Offsets and scales no image on Earth has: a geographic ground (no ground
// CRS) has latitudes within the poles and longitudes within one turn (0..360
// as some vendors write them); heights within 100 km of the ellipsoid;
// pixel offsets and scales within 1e9 pixels. Wide enough for every real
// file, narrow enough that a typo (latOffset 200) or garbage (1e300) is
// refused instead of giving a model that is wrong everywhere.
void require_plausible(const RfmModel& m, const ErrorLocation& where) {
  const Normalization& n = m.norm;
  constexpr double kPixels = 1e9, kHeight = 1e5;
  require_range(where, "LINE_OFF", n.line_off, -kPixels, kPixels, "a line offset");
  require_range(where, "SAMP_OFF", n.samp_off, -kPixels, kPixels, "a sample offset");
  require_range(where, "LINE_SCALE", std::fabs(n.line_scale), 0.0, kPixels,
                "a line scale (absolute value)");
  require_range(where, "SAMP_SCALE", std::fabs(n.samp_scale), 0.0, kPixels,
                "a sample scale (absolute value)");
  require_range(where, "HEIGHT_OFF", n.height_off, -kHeight, kHeight, "a height offset (metres)");
  require_range(where, "HEIGHT_SCALE", std::fabs(n.height_scale), 0.0, kHeight,
                "a height scale (metres, absolute value)");
  if (!m.ground_crs.empty()) return;  // eastings and northings: no fixed range
  require_range(where, "LAT_OFF", n.lat_off, -90.0, 90.0, "a latitude offset (degrees)");
  require_range(where, "LONG_OFF", n.lon_off, -180.0, 360.0, "a longitude offset (degrees)");
  require_range(where, "LAT_SCALE", std::fabs(n.lat_scale), 0.0, 90.0,
                "a latitude scale (degrees, absolute value)");
  require_range(where, "LONG_SCALE", std::fabs(n.lon_scale), 0.0, 360.0,
                "a longitude scale (degrees, absolute value)");
}

// A validity box must not be the wrong way round.
void require_ordered(const ErrorLocation& where, const char* key, double lo, double hi) {
  if (!(lo <= hi))
    throw Error(ErrorKind::InvalidContent, where.with_key(key),
                "the minimum (" + format_double(lo) + ") is larger than the maximum (" +
                    format_double(hi) + ")");
}

}  // namespace

int RfmModel::order() const {
  int o = 1;
  for (const Coefficients* c : {&line_num, &line_den, &samp_num, &samp_den}) {
    const int oc = polynomial_order(*c);
    if (oc > o) o = oc;
  }
  return o;
}

Denominator RfmModel::denominator() const {
  // A denominator that is a constant c (not only 1) is still "none": the
  // constant divides the numerator out.
  if (is_unit_polynomial(line_den) && is_unit_polynomial(samp_den)) return Denominator::None;
  if (line_den == samp_den) return Denominator::Common;
  return Denominator::Separate;
}

GroundBox RfmModel::ground_domain() const {
  if (ground_validity) return *ground_validity;
  GroundBox b;
  b.min_lon = norm.lon_off - std::fabs(norm.lon_scale);
  b.max_lon = norm.lon_off + std::fabs(norm.lon_scale);
  b.min_lat = norm.lat_off - std::fabs(norm.lat_scale);
  b.max_lat = norm.lat_off + std::fabs(norm.lat_scale);
  b.min_height = norm.height_off - std::fabs(norm.height_scale);
  b.max_height = norm.height_off + std::fabs(norm.height_scale);
  return b;
}

ImageBox RfmModel::image_domain() const {
  if (image_validity) return *image_validity;
  ImageBox b;
  b.min_col = norm.samp_off - std::fabs(norm.samp_scale) + kRpcToGdalPixelShift;
  b.max_col = norm.samp_off + std::fabs(norm.samp_scale) + kRpcToGdalPixelShift;
  b.min_row = norm.line_off - std::fabs(norm.line_scale) + kRpcToGdalPixelShift;
  b.max_row = norm.line_off + std::fabs(norm.line_scale) + kRpcToGdalPixelShift;
  return b;
}

void RfmModel::validate(const ErrorLocation& where) const {
  require_finite(where, "LINE_OFF", norm.line_off);
  require_finite(where, "SAMP_OFF", norm.samp_off);
  require_finite(where, "LAT_OFF", norm.lat_off);
  require_finite(where, "LONG_OFF", norm.lon_off);
  require_finite(where, "HEIGHT_OFF", norm.height_off);
  require_scale(where, "LINE_SCALE", norm.line_scale);
  require_scale(where, "SAMP_SCALE", norm.samp_scale);
  require_scale(where, "LAT_SCALE", norm.lat_scale);
  require_scale(where, "LONG_SCALE", norm.lon_scale);
  require_scale(where, "HEIGHT_SCALE", norm.height_scale);
  require_plausible(*this, where);
  if (ground_validity) {
    const GroundBox& g = *ground_validity;
    require_ordered(where, "ground_validity.lon", g.min_lon, g.max_lon);
    require_ordered(where, "ground_validity.lat", g.min_lat, g.max_lat);
    require_ordered(where, "ground_validity.height", g.min_height, g.max_height);
  }
  if (image_validity) {
    const ImageBox& b = *image_validity;
    require_ordered(where, "image_validity.col", b.min_col, b.max_col);
    require_ordered(where, "image_validity.row", b.min_row, b.max_row);
  }
  const std::pair<const char*, const Coefficients*> polys[] = {{"LINE_NUM_COEFF", &line_num},
                                                               {"LINE_DEN_COEFF", &line_den},
                                                               {"SAMP_NUM_COEFF", &samp_num},
                                                               {"SAMP_DEN_COEFF", &samp_den}};
  for (const auto& [key, c] : polys) {
    for (int i = 0; i < kTermCount; ++i) {
      if (!std::isfinite((*c)[i]))
        throw Error(ErrorKind::InvalidContent, where.with_key(key + ("_" + std::to_string(i + 1))),
                    "expected a finite number, found " + std::to_string((*c)[i]));
    }
  }
  double line_d = 0.0, samp_d = 0.0;
  denominators_at(*this, {norm.lon_off, norm.lat_off, norm.height_off}, line_d, samp_d);
  if (line_d == 0.0)
    throw Error(ErrorKind::InvalidContent, where.with_key("LINE_DEN_COEFF"),
                "the line denominator is zero at the domain centre");
  if (samp_d == 0.0)
    throw Error(ErrorKind::InvalidContent, where.with_key("SAMP_DEN_COEFF"),
                "the sample denominator is zero at the domain centre");
  if (distortion) distortion->validate(where);
  if (correction_grid) correction_grid->validate(where);
}

bool is_plain_rpc00b(const RfmModel& model) {
  return !model.affine_correction && !model.distortion && !model.correction_grid &&
         model.ground_crs.empty();
}

}  // namespace rfm
