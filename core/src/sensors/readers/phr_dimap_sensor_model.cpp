#include "sensors/readers/phr_dimap_sensor_model.hpp"

#include <cmath>
#include <string>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "sensors/readers/sensor_metadata_support.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/utc_time.hpp"

namespace rfm {

namespace {

using detail::children_named;
using detail::element_where;
using detail::node_text;
using detail::parse_numbers;
using detail::required_node;
using detail::required_number;
using detail::required_text;

constexpr double kEarthRotationRate = 7.2921150e-5;  // rad/s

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

OrbitalPushbroomData parse_phr_dimap_sensor_data(const std::string& text,
                                                 const std::string& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* root = doc.root();
  if (!root || !is_phr_dimap_root_element(root->pszValue))
    throw Error(ErrorKind::NotAModel, where,
                std::string("expected a <PHR_Dimap_Document>, found <") +
                    (root ? root->pszValue : "") + ">");
  const std::string base = "Geometric_Data.Sensor_Model_Characteristics";
  const CPLXMLNode* smc = required_node(root, base.c_str(), where, base);
  OrbitalPushbroomData d;
  d.where = where;
  d.ephemeris_element = base + ".Sensor_Ephemeris.Point_List";
  d.attitude_element = base + ".Sensor_Attitudes";
  d.line_time_element = base + ".UTC_Sensor_Model_Range";
  d.look_element = base + ".Sensor_Viewing_Model";
  d.width = static_cast<int>(
      required_number(root, "Raster_Dimensions.NCOLS", where, "Raster_Dimensions.NCOLS"));
  d.height = static_cast<int>(
      required_number(root, "Raster_Dimensions.NROWS", where, "Raster_Dimensions.NROWS"));

  const std::string start_label = base + ".UTC_Sensor_Model_Range.START";
  const UtcTime start =
      parse_utc_time(required_text(smc, "UTC_Sensor_Model_Range.START", where, start_label),
                     element_where(where, start_label));
  const std::string end_label = base + ".UTC_Sensor_Model_Range.END";
  const UtcTime end =
      parse_utc_time(required_text(smc, "UTC_Sensor_Model_Range.END", where, end_label),
                     element_where(where, end_label));

  // Ephemeris.
  const CPLXMLNode* points =
      required_node(smc, "Sensor_Ephemeris.Point_List", where, d.ephemeris_element);
  const auto list = children_named(points, "Point");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string label = d.ephemeris_element + ".Point[" + std::to_string(i + 1) + "]";
    const auto p =
        parse_numbers(required_text(list[i], "LOCATION_VALUES", where, label + ".LOCATION_VALUES"),
                      where, label + ".LOCATION_VALUES");
    const auto v =
        parse_numbers(required_text(list[i], "VELOCITY_VALUES", where, label + ".VELOCITY_VALUES"),
                      where, label + ".VELOCITY_VALUES");
    if (p.size() != 3 || v.size() != 3)
      throw Error(ErrorKind::InvalidContent, element_where(where, label),
                  "expected 3 location and 3 velocity values");
    const UtcTime t = parse_utc_time(required_text(list[i], "UTC_TIME", where, label + ".UTC_TIME"),
                                     element_where(where, label + ".UTC_TIME"));
    // VELOCITY_VALUES are inertial velocities in ECEF axes (they differ from
    // the positions' rate of change by omega x P); store the ECEF velocity.
    const double w = kEarthRotationRate;
    d.ephemeris.push_back(
        {seconds_between(start, t), {p[0], p[1], p[2]}, {v[0] + w * p[1], v[1] - w * p[0], v[2]}});
  }
  d.ephemeris_interpolation = EphemerisInterpolation::Lagrange;
  d.lagrange_points = 8;
  if (d.ephemeris.size() < 8) d.ephemeris_interpolation = EphemerisInterpolation::Hermite;

  // Attitude polynomials, sampled.
  const std::string att = d.attitude_element;
  const CPLXMLNode* sa = required_node(smc, "Sensor_Attitudes", where, att);
  const double offset = required_number(sa, "OFFSET", where, att + ".OFFSET");
  const double scale = required_number(sa, "SCALE", where, att + ".SCALE");
  if (!(scale > 0.0))
    throw Error(ErrorKind::InvalidContent, element_where(where, att + ".SCALE"),
                "expected a positive scale");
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

  // Line dating.
  const double period_ms =
      required_number(smc, "SENSOR_LINE_PERIOD", where, base + ".SENSOR_LINE_PERIOD");
  if (!(period_ms > 0.0))
    throw Error(ErrorKind::InvalidContent, element_where(where, base + ".SENSOR_LINE_PERIOD"),
                "expected a positive line period (ms)");
  const double period = period_ms * 1e-3;
  const double row0 = 0.5;  // line 1 (centre of the first row) at START
  d.line_times = {{row0, 0.0}, {row0 + 1000.0, 1000.0 * period}};

  // Viewing directions.
  const std::string vm = d.look_element;
  const CPLXMLNode* svm = required_node(smc, "Sensor_Viewing_Model", where, vm);
  const double first = required_number(svm, "Position_In_Retina.FIRST_COL", where,
                                       vm + ".Position_In_Retina.FIRST_COL");
  const double last = required_number(svm, "Position_In_Retina.LAST_COL", where,
                                      vm + ".Position_In_Retina.LAST_COL");
  const auto psi_x = polynomial(required_node(svm, "Viewing_Directions.PsiX_Model", where,
                                              vm + ".Viewing_Directions.PsiX_Model"),
                                where, vm + ".Viewing_Directions.PsiX_Model");
  const auto psi_y = polynomial(required_node(svm, "Viewing_Directions.PsiY_Model", where,
                                              vm + ".Viewing_Directions.PsiY_Model"),
                                where, vm + ".Viewing_Directions.PsiY_Model");
  if (!(last > first))
    throw Error(ErrorKind::InvalidContent, element_where(where, vm + ".Position_In_Retina"),
                "expected LAST_COL > FIRST_COL");
  // The polynomials give the tangents of the angles, of the 0-based
  // detector index (FIRST_COL - 1 for the first): with tan() applied, or of
  // the 1-based column, the model leaves a cubic of +-1.35 px, or a 1 px
  // shift, against the vendor RFM and the CNES grid.
  for (double c = first; c <= last; c += 1.0) {
    const double index = c - 1.0;
    d.look_directions.push_back({detail::evaluate_polynomial(psi_y, index),
                                 -detail::evaluate_polynomial(psi_x, index), 1.0});
  }
  d.first_detector_col = first - 0.5;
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
