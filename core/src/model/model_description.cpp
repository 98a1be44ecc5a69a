#include "rfm/model/model_description.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/easting_frame.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

namespace {

// Smallest denominator over a dense grid of the domain, relative to its
// value at the centre: below 0 the denominator changes sign (the model has a
// pole inside its own domain), near 0 it comes close to one.
void denominator_ratios(const RfmModel& model, const GroundBox& box, double& line_ratio,
                        double& samp_ratio) {
  const EastingFrame frame(model);
  const RfmModel& m = frame.eval;
  GroundBox b = box;
  b.min_lon = frame.to_eval(box.min_lon);
  b.max_lon = frame.to_eval(box.max_lon);
  double line_c = 0.0, samp_c = 0.0;
  denominators_at(m, {m.norm.lon_off, m.norm.lat_off, m.norm.height_off}, line_c, samp_c);
  line_ratio = samp_ratio = 1.0;
  constexpr int kN = 21, kNh = 11;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kNh; ++k) {
        const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * i / (kN - 1),
                            b.min_lat + (b.max_lat - b.min_lat) * j / (kN - 1),
                            b.min_height + (b.max_height - b.min_height) * k / (kNh - 1)};
        double ld = 0.0, sd = 0.0;
        denominators_at(m, g, ld, sd);
        line_ratio = std::min(line_ratio, ld / line_c);
        samp_ratio = std::min(samp_ratio, sd / samp_c);
      }
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A validity box that encloses no area, such as the all-zero MIN/MAX
// LAT/LONG some writers put in (GDAL autotest test_transformer_14).
bool degenerate(const GroundBox& b) {
  return !(b.max_lon > b.min_lon) || !(b.max_lat > b.min_lat);
}

// How far a point lies beyond a box, as a fraction of the box's extent on
// that axis (0 inside); longitudes relative to the offset, wrapped (so that
// a box across the antimeridian works) unless x is not a longitude (a model
// with a ground CRS).
double excess_beyond(const GroundBox& b, const RfmModel& m, const GroundPoint& g) {
  const double off = m.norm.lon_off;
  auto rel = [&](double x) {
    return m.ground_crs.empty() ? wrapped_longitude_difference(x, off) : x - off;
  };
  const double lon = rel(g.lon), lo = rel(b.min_lon), hi = rel(b.max_lon);
  const double ex = std::max({lo - lon, lon - hi, 0.0}) / (hi - lo);
  const double ey = std::max({b.min_lat - g.lat, g.lat - b.max_lat, 0.0}) / (b.max_lat - b.min_lat);
  return std::max(ex, ey);
}

GroundBox normalization_box(const RfmModel& m) {
  RfmModel plain = m;
  plain.ground_validity.reset();
  return plain.ground_domain();
}

}  // namespace

const char* to_string(ModelDescription::FootprintImage from) {
  switch (from) {
    case ModelDescription::FootprintImage::Image:
      return "image";
    case ModelDescription::FootprintImage::Validity:
      return "image validity box";
    case ModelDescription::FootprintImage::Normalization:
      return "normalization box";
  }
  return "unknown";
}

ModelDescription describe_model(const RfmModel& m, const std::optional<ImageBox>& image) {
  ModelDescription d;
  d.order = m.order();
  d.denominator = m.denominator();
  d.norm = m.norm;
  d.ground_domain = m.ground_domain();
  if (m.ground_validity && degenerate(*m.ground_validity)) {
    d.degenerate_validity_box = true;
    d.ground_domain = normalization_box(m);
    const GroundBox& v = *m.ground_validity;
    d.warnings.push_back("the validity box (MIN_LONG " + format_double(v.min_lon) + ", MAX_LONG " +
                         format_double(v.max_lon) + ", MIN_LAT " + format_double(v.min_lat) +
                         ", MAX_LAT " + format_double(v.max_lat) +
                         ") encloses no area: it is ignored, the domain shown is the "
                         "normalization box (offset +- scale)");
  }
  d.image_domain = m.image_domain();
  d.err_bias = m.err_bias;
  d.err_rand = m.err_rand;
  d.source_path = m.source_path;
  d.source_format = m.source_format;
  d.affine_correction = m.affine_correction;
  d.ground_crs = m.ground_crs;
  d.has_inverse = m.inverse.has_value();
  if (!m.ground_crs.empty())
    d.warnings.push_back(
        "the footprint is in the model's ground CRS (" + m.ground_crs +
        "), not in WGS 84 lon/lat; rfm eval, rfm ortho and the GDAL plugin convert it");

  if (image) {
    d.footprint_from = ModelDescription::FootprintImage::Image;
    d.footprint_image = *image;
  } else if (m.image_validity) {
    d.footprint_from = ModelDescription::FootprintImage::Validity;
    d.footprint_image = *m.image_validity;
  } else {
    RfmModel plain = m;
    plain.image_validity.reset();
    d.footprint_image = plain.image_domain();
  }
  d.footprints = image_footprint(m, d.footprint_image,
                                 {d.ground_domain.min_height, d.ground_domain.max_height});
  static const char* const kCorner[4] = {"top-left", "top-right", "bottom-right", "bottom-left"};
  for (int c = 0; c < 4; ++c) {
    const Footprint &lo = d.footprints[0], &hi = d.footprints[1];
    d.footprint_low[c] = lo.ground[c];
    d.footprint_low_ok[c] = lo.corner_ok(c);
    d.footprint_high[c] = hi.ground[c];
    d.footprint_high_ok[c] = hi.corner_ok(c);
    if (!lo.corner_ok(c) || !hi.corner_ok(c))
      d.warnings.push_back(std::string("the image's ") + kCorner[c] +
                           " corner has no ground position at the domain's lowest or highest "
                           "height (" +
                           to_string(lo.corner_ok(c) ? hi.status[c] : lo.status[c]) + ")");
  }
  if (d.footprint_from == ModelDescription::FootprintImage::Image) {
    // An image beyond the box the RPC's coefficients were fitted over (its
    // normalization box; a validity box may be narrower, GDAL's NITF reader
    // makes one of offset +- scale/2): the model extrapolates there. Corners
    // at the extreme heights go a little beyond it by parallax alone (about
    // 1-2% for whole scenes): only more than 5% of its extent is told.
    const GroundBox fitted = normalization_box(m);
    double excess = 0.0;
    for (const Footprint& f : d.footprints)
      for (int c = 0; c < 4; ++c)
        if (f.corner_ok(c)) excess = std::max(excess, excess_beyond(fitted, m, f.ground[c]));
    if (excess > 0.05)
      d.warnings.push_back(
          "the image's footprint extends beyond the model's normalization box (offset +- "
          "scale) by up to " +
          fixed(100.0 * excess, 0) + "% of its extent: the RPC extrapolates there");
  }

  denominator_ratios(m, d.ground_domain, d.line_den_min_ratio, d.samp_den_min_ratio);
  for (const auto& [name, ratio] :
       {std::pair{"line", d.line_den_min_ratio}, std::pair{"sample", d.samp_den_min_ratio}}) {
    if (ratio <= 0.0)
      d.warnings.push_back(std::string("the ") + name +
                           " denominator changes sign inside the validity domain: the model has "
                           "a pole there and is unusable near it");
    else if (ratio < 0.05)
      d.warnings.push_back(std::string("the ") + name +
                           " denominator comes within 5% of zero inside the validity domain "
                           "(min/centre = " +
                           fixed(ratio, 4) + "): expect unstable results near it");
  }
  return d;
}

std::string description_to_text(const ModelDescription& d) {
  std::ostringstream o;
  const Normalization& n = d.norm;
  o << "Source: " << d.source_path << " (" << d.source_format << ")\n";
  o << "Variant: order " << d.order << ", " << to_string(d.denominator) << " denominator"
    << (d.denominator == Denominator::None ? "s (plain polynomial)\n" : "\n");
  if (!d.ground_crs.empty()) o << "Ground CRS: " << d.ground_crs << "\n";
  if (d.affine_correction) {
    const AffineCorrection& a = *d.affine_correction;
    o << "Affine correction (RPC00B pixels): RFM row = " << format_double(a.row[0]) << " r + "
      << format_double(a.row[1]) << " c + " << format_double(a.row[2])
      << ", RFM col = " << format_double(a.col[0]) << " r + " << format_double(a.col[1]) << " c + "
      << format_double(a.col[2]) << "\n";
  }
  if (d.has_inverse) o << "Fitted inverse RFM (eq. 4): present\n";
  o << "Normalization (offset, scale):\n";
  o << "  line    " << format_double(n.line_off) << ", " << format_double(n.line_scale)
    << "  (RPC convention: 0 = centre of the first pixel)\n";
  o << "  sample  " << format_double(n.samp_off) << ", " << format_double(n.samp_scale) << "\n";
  o << "  lat     " << format_double(n.lat_off) << ", " << format_double(n.lat_scale) << "\n";
  o << "  lon     " << format_double(n.lon_off) << ", " << format_double(n.lon_scale) << "\n";
  o << "  height  " << format_double(n.height_off) << ", " << format_double(n.height_scale) << "\n";
  const GroundBox& g = d.ground_domain;
  o << "Ground domain: lon " << fixed(g.min_lon, 6) << " .. " << fixed(g.max_lon, 6) << ", lat "
    << fixed(g.min_lat, 6) << " .. " << fixed(g.max_lat, 6) << ", height " << fixed(g.min_height, 2)
    << " .. " << fixed(g.max_height, 2) << " m\n";
  const ImageBox& i = d.image_domain;
  o << "Image domain (GDAL pixel convention): col " << fixed(i.min_col, 3) << " .. "
    << fixed(i.max_col, 3) << ", row " << fixed(i.min_row, 3) << " .. " << fixed(i.max_row, 3)
    << "\n";
  static const char* const kCorner[4] = {"top-left", "top-right", "bottom-right", "bottom-left"};
  for (int level = 0; level < 2; ++level) {
    const auto& fp = level == 0 ? d.footprint_low : d.footprint_high;
    const auto& ok = level == 0 ? d.footprint_low_ok : d.footprint_high_ok;
    const ImageBox& fb = d.footprint_image;
    o << "Footprint of the " << to_string(d.footprint_from) << " (col " << fixed(fb.min_col, 3)
      << " .. " << fixed(fb.max_col, 3) << ", row " << fixed(fb.min_row, 3) << " .. "
      << fixed(fb.max_row, 3) << ") at " << fixed(level == 0 ? g.min_height : g.max_height, 2)
      << " m:\n";
    for (int c = 0; c < 4; ++c) {
      o << "  " << kCorner[c] << ": ";
      if (ok[c])
        o << fixed(fp[c].lon, 8) << " " << fixed(fp[c].lat, 8) << "\n";
      else
        o << "(no solution)\n";
    }
  }
  o << "ERR_BIAS: " << (d.err_bias < 0 ? std::string("unknown") : format_double(d.err_bias) + " m")
    << ", ERR_RAND: "
    << (d.err_rand < 0 ? std::string("unknown") : format_double(d.err_rand) + " m") << "\n";
  for (const std::string& w : d.warnings) o << "Warning: " << w << "\n";
  return o.str();
}

std::string description_to_json(const ModelDescription& d) {
  using nlohmann::json;
  const Normalization& n = d.norm;
  json j;
  j["source"] = {{"path", d.source_path}, {"format", d.source_format}};
  j["variant"] = {{"order", d.order}, {"denominator", to_string(d.denominator)}};
  j["normalization"] = {{"line_off", n.line_off},     {"samp_off", n.samp_off},
                        {"lat_off", n.lat_off},       {"long_off", n.lon_off},
                        {"height_off", n.height_off}, {"line_scale", n.line_scale},
                        {"samp_scale", n.samp_scale}, {"lat_scale", n.lat_scale},
                        {"long_scale", n.lon_scale},  {"height_scale", n.height_scale}};
  const GroundBox& g = d.ground_domain;
  j["ground_domain"] = {{"min_lon", g.min_lon},       {"max_lon", g.max_lon},
                        {"min_lat", g.min_lat},       {"max_lat", g.max_lat},
                        {"min_height", g.min_height}, {"max_height", g.max_height}};
  const ImageBox& i = d.image_domain;
  j["image_domain"] = {{"min_col", i.min_col},
                       {"max_col", i.max_col},
                       {"min_row", i.min_row},
                       {"max_row", i.max_row},
                       {"pixel_convention", "gdal (0,0 = top-left corner)"}};
  for (int level = 0; level < 2; ++level) {
    const auto& fp = level == 0 ? d.footprint_low : d.footprint_high;
    const auto& ok = level == 0 ? d.footprint_low_ok : d.footprint_high_ok;
    json corners = json::array();
    for (int c = 0; c < 4; ++c)
      corners.push_back(ok[c] ? json::array({fp[c].lon, fp[c].lat}) : json(nullptr));
    j["footprint"][level == 0 ? "low" : "high"] = {
        {"height", level == 0 ? g.min_height : g.max_height}, {"corners", corners}};
  }
  const ImageBox& fb = d.footprint_image;
  j["footprint"]["from"] = to_string(d.footprint_from);
  j["footprint"]["image_box"] = {{"min_col", fb.min_col},
                                 {"max_col", fb.max_col},
                                 {"min_row", fb.min_row},
                                 {"max_row", fb.max_row}};
  j["degenerate_validity_box"] = d.degenerate_validity_box;
  j["err_bias"] = d.err_bias < 0 ? json(nullptr) : json(d.err_bias);
  j["err_rand"] = d.err_rand < 0 ? json(nullptr) : json(d.err_rand);
  j["denominator_min_ratio"] = {{"line", d.line_den_min_ratio}, {"sample", d.samp_den_min_ratio}};
  j["ground_crs"] = d.ground_crs.empty() ? json("EPSG:4979") : json(d.ground_crs);
  if (d.affine_correction)
    j["affine_correction"] = {{"row", d.affine_correction->row}, {"col", d.affine_correction->col}};
  else
    j["affine_correction"] = nullptr;
  j["has_inverse"] = d.has_inverse;
  j["warnings"] = d.warnings;
  return j.dump(2) + "\n";
}

}  // namespace rfm
