#include "sensors/readers/phr_dimap_sensor_model.hpp"

#include <cmath>
#include <string>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "sensors/readers/pushbroom_metadata.hpp"
#include "sensors/readers/sensor_metadata_support.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/utc_time.hpp"

namespace rfm {

namespace {

using detail::children_named;
using detail::element_where;
using detail::parse_numbers;
using detail::required_node;
using detail::required_number;
using detail::required_text;

using wgs84::kEarthRotationRate;

std::vector<double> polynomial(const CPLXMLNode* node, const std::string& where,
                               const std::string& label) {
  const double degree = required_number(node, "DEGREE", where, label + ".DEGREE");
  const auto c = parse_numbers(required_text(node, "COEFFICIENTS", where, label + ".COEFFICIENTS"),
                               where, label + ".COEFFICIENTS");
  if (c.size() != static_cast<std::size_t>(degree) + 1)
    throw Error(ErrorKind::InvalidContent, element_where(where, label + ".COEFFICIENTS"),
                "expected DEGREE + 1 = " + std::to_string(static_cast<int>(degree) + 1) +
                    " coefficients, found " + std::to_string(c.size()));
  return c;
}

}  // namespace

bool is_phr_dimap_root_element(const std::string& name) {
  return name == "PHR_Dimap_Document";
}

namespace {

const std::string kBase = "Geometric_Data.Sensor_Model_Characteristics";

// Ephemeris. VELOCITY_VALUES are inertial velocities in ECEF axes (they
// differ from the positions' rate of change by omega x P); the ECEF velocity
// is stored.
void read_ephemeris(const CPLXMLNode* smc, const UtcTime& start, const std::string& where,
                    OrbitalPushbroomData& d) {
  const CPLXMLNode* points =
      required_node(smc, "Sensor_Ephemeris.Point_List", where, d.ephemeris_element);
  d.ephemeris = detail::read_state_vectors(children_named(points, "Point"),
                                           {"LOCATION_VALUES", "VELOCITY_VALUES", "UTC_TIME"},
                                           start, where, d.ephemeris_element);
  const double w = kEarthRotationRate;
  for (EphemerisSample& e : d.ephemeris) {
    const CartesianPoint p = e.position;
    e.velocity = {e.velocity.x + w * p.y, e.velocity.y - w * p.x, e.velocity.z};
  }
  d.ephemeris_interpolation = EphemerisInterpolation::Lagrange;
  d.lagrange_points = 8;
  if (d.ephemeris.size() < 8) d.ephemeris_interpolation = EphemerisInterpolation::Hermite;
}

// Attitude polynomials of (UTC seconds of the day - OFFSET) / SCALE,
// sampled every 10 ms over the model's time range plus a second each side.
void read_attitudes(const CPLXMLNode* smc, const UtcTime& start, const UtcTime& end,
                    const std::string& where, OrbitalPushbroomData& d) {
  const std::string att = d.attitude_element;
  const CPLXMLNode* sa = required_node(smc, "Sensor_Attitudes", where, att);
  const double offset = required_number(sa, "OFFSET", where, att + ".OFFSET");
  const double scale =
      detail::required_positive_number(sa, "SCALE", where, att + ".SCALE", "scale");
  std::vector<double> q[4];
  for (int k = 0; k < 4; ++k) {
    const std::string name = "Q" + std::to_string(k);
    q[k] = polynomial(required_node(sa, ("Polynomial_Models." + name).c_str(), where,
                                    att + ".Polynomial_Models." + name),
                      where, att + ".Polynomial_Models." + name);
  }
  // Seconds of the day of START (the polynomials' time variable).
  const double start_of_day =
      static_cast<double>(((start.seconds % 86400) + 86400) % 86400) + start.fraction;
  const double duration = seconds_between(start, end);
  const double margin = 1.0, step = 0.01;
  const int samples = static_cast<int>(std::ceil((duration + 2 * margin) / step)) + 1;
  for (int i = 0; i < samples; ++i) {
    const double t = -margin + i * step;
    const double x = (start_of_day + t - offset) / scale;
    Quaternion qq{detail::evaluate_polynomial(q[0], x), detail::evaluate_polynomial(q[1], x),
                  detail::evaluate_polynomial(q[2], x), detail::evaluate_polynomial(q[3], x)};
    d.attitude.push_back({t, qq});
  }
}

// Viewing directions of detectors FIRST_COL..LAST_COL.
void read_viewing_model(const CPLXMLNode* smc, const std::string& where, OrbitalPushbroomData& d) {
  const std::string vm = d.look_element;
  const CPLXMLNode* svm = required_node(smc, "Sensor_Viewing_Model", where, vm);
  const detail::ColumnRange range = detail::read_column_range(svm, "Position_In_Retina", where, vm);
  const auto psi_x = polynomial(required_node(svm, "Viewing_Directions.PsiX_Model", where,
                                              vm + ".Viewing_Directions.PsiX_Model"),
                                where, vm + ".Viewing_Directions.PsiX_Model");
  const auto psi_y = polynomial(required_node(svm, "Viewing_Directions.PsiY_Model", where,
                                              vm + ".Viewing_Directions.PsiY_Model"),
                                where, vm + ".Viewing_Directions.PsiY_Model");
  detail::check_column_range(range, where, vm + ".Position_In_Retina");
  // The polynomials give the tangents of the angles, of the 0-based
  // detector index (FIRST_COL - 1 for the first): with tan() applied, or of
  // the 1-based column, the model leaves a cubic of +-1.35 px, or a 1 px
  // shift, against the vendor RFM and the CNES grid.
  d.look_directions = detail::polynomial_look_directions(psi_x, psi_y, range, 1.0);
  d.first_detector_col = range.first - 0.5;
}

}  // namespace

OrbitalPushbroomData parse_phr_dimap_sensor_data(const std::string& text,
                                                 const std::string& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* root =
      detail::required_root(doc, is_phr_dimap_root_element, "a <PHR_Dimap_Document>", where);
  const std::string& base = kBase;
  const CPLXMLNode* smc = required_node(root, base.c_str(), where, base);
  OrbitalPushbroomData d = detail::pushbroom_data(
      where, {base + ".Sensor_Ephemeris.Point_List", base + ".Sensor_Attitudes",
              base + ".UTC_Sensor_Model_Range", base + ".Sensor_Viewing_Model"});
  detail::read_raster_size(root, "Raster_Dimensions", where, d);

  const UtcTime start = detail::required_utc_time(smc, "UTC_Sensor_Model_Range.START", where,
                                                  base + ".UTC_Sensor_Model_Range.START");
  const UtcTime end = detail::required_utc_time(smc, "UTC_Sensor_Model_Range.END", where,
                                                base + ".UTC_Sensor_Model_Range.END");
  read_ephemeris(smc, start, where, d);
  read_attitudes(smc, start, end, where, d);

  // Line dating: line 1 (centre of the first row) at START.
  const double period_ms = detail::required_positive_number(
      smc, "SENSOR_LINE_PERIOD", where, base + ".SENSOR_LINE_PERIOD", "line period (ms)");
  d.line_times = detail::constant_rate_line_times(0.5, period_ms * 1e-3);

  read_viewing_model(smc, where, d);
  // The CNES model applies neither (the corrected attitudes absorb the
  // aberration): with it the model is 35 px off the vendor RFM and the grid.
  d.velocity_aberration = false;
  d.atmospheric_refraction = false;
  return d;
}

std::unique_ptr<OrbitalPushbroom> read_phr_dimap_sensor_model(const std::string& path) {
  return std::make_unique<OrbitalPushbroom>(
      parse_phr_dimap_sensor_data(read_text_file(path), path));
}

}  // namespace rfm
