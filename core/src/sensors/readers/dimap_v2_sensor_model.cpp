#include "sensors/readers/dimap_v2_sensor_model.hpp"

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
using detail::parse_numbers;
using detail::required_node;
using detail::required_number;
using detail::required_text;

std::vector<double> coefficients(const CPLXMLNode* node, const std::string& prefix,
                                 const std::string& where, const std::string& label) {
  std::vector<double> c;
  for (int i = 0;; ++i) {
    const std::string key = prefix + std::to_string(i);
    const char* v = detail::xml_text(node, key.c_str());
    if (!v) break;
    c.push_back(detail::parse_number(v, where, label + "." + key));
  }
  if (c.empty())
    throw Error(ErrorKind::InvalidContent, element_where(where, label + "." + prefix + "0"),
                "missing");
  return c;
}

}  // namespace

bool is_dimap_v2_physical(const std::string& text) {
  return text.find("<Dimap_Document") != std::string::npos &&
         text.find("<Refined_Model>") != std::string::npos &&
         text.find("<Polynomial_Look_Angles>") != std::string::npos;
}

OrbitalPushbroomData parse_dimap_v2_sensor_data(const std::string& text, const std::string& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* root = doc.root();
  if (!root || std::string(root->pszValue) != "Dimap_Document")
    throw Error(
        ErrorKind::NotAModel, where,
        std::string("expected a <Dimap_Document>, found <") + (root ? root->pszValue : "") + ">");
  const std::string base = "Geometric_Data.Refined_Model";
  const CPLXMLNode* model = required_node(root, base.c_str(), where, base);
  OrbitalPushbroomData d;
  d.where = where;
  d.ephemeris_element = base + ".Ephemeris.Point_List";
  d.attitude_element = base + ".Attitudes.Quaternion_List";
  d.line_time_element = base + ".Time";
  d.look_element = base + ".Geometric_Calibration";
  d.width = static_cast<int>(required_number(root, "Raster_Data.Raster_Dimensions.NCOLS", where,
                                             "Raster_Data.Raster_Dimensions.NCOLS"));
  d.height = static_cast<int>(required_number(root, "Raster_Data.Raster_Dimensions.NROWS", where,
                                              "Raster_Data.Raster_Dimensions.NROWS"));
  const std::string start_label = base + ".Time.Time_Range.START";
  const UtcTime start =
      parse_utc_time(required_text(model, "Time.Time_Range.START", where, start_label),
                     element_where(where, start_label));
  const double period_us = required_number(model, "Time.Time_Stamp.LINE_PERIOD", where,
                                           base + ".Time.Time_Stamp.LINE_PERIOD");
  if (!(period_us > 0.0))
    throw Error(ErrorKind::InvalidContent,
                element_where(where, base + ".Time.Time_Stamp.LINE_PERIOD"),
                "expected a positive line period (microseconds)");
  const double period = period_us * 1e-6;
  const double row0 = 0.5;  // line 1 (row centre) at START
  d.line_times = {{row0, 0.0}, {row0 + 1000.0, 1000.0 * period}};

  const auto points = children_named(
      required_node(model, "Ephemeris.Point_List", where, d.ephemeris_element), "Point");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string l = d.ephemeris_element + ".Point[" + std::to_string(i + 1) + "]";
    const auto p =
        parse_numbers(required_text(points[i], "LOCATION_XYZ", where, l + ".LOCATION_XYZ"), where,
                      l + ".LOCATION_XYZ");
    const auto v =
        parse_numbers(required_text(points[i], "VELOCITY_XYZ", where, l + ".VELOCITY_XYZ"), where,
                      l + ".VELOCITY_XYZ");
    if (p.size() != 3 || v.size() != 3)
      throw Error(ErrorKind::InvalidContent, element_where(where, l),
                  "expected 3 location and 3 velocity values");
    const double t =
        seconds_between(start, parse_utc_time(required_text(points[i], "TIME", where, l + ".TIME"),
                                              element_where(where, l + ".TIME")));
    d.ephemeris.push_back({t, {p[0], p[1], p[2]}, {v[0], v[1], v[2]}});
  }
  d.ephemeris_interpolation = EphemerisInterpolation::Hermite;

  const auto quats = children_named(
      required_node(model, "Attitudes.Quaternion_List", where, d.attitude_element), "Quaternion");
  for (std::size_t i = 0; i < quats.size(); ++i) {
    const std::string l = d.attitude_element + ".Quaternion[" + std::to_string(i + 1) + "]";
    const double t =
        seconds_between(start, parse_utc_time(required_text(quats[i], "TIME", where, l + ".TIME"),
                                              element_where(where, l + ".TIME")));
    d.attitude.push_back({t,
                          {required_number(quats[i], "Q0", where, l + ".Q0"),
                           required_number(quats[i], "Q1", where, l + ".Q1"),
                           required_number(quats[i], "Q2", where, l + ".Q2"),
                           required_number(quats[i], "Q3", where, l + ".Q3")}});
  }

  const std::string cal = d.look_element + ".Instrument_Calibration";
  const CPLXMLNode* ic =
      required_node(model, "Geometric_Calibration.Instrument_Calibration", where, cal);
  if (const CPLXMLNode* biases = detail::xml_child(ic, "Instrument_Biases"))
    for (const char* k : {"YAW", "PITCH", "ROLL"})
      if (detail::optional_number(biases, k, 0.0, where, cal + ".Instrument_Biases." + k) != 0.0)
        throw Error(ErrorKind::InvalidContent,
                    element_where(where, cal + ".Instrument_Biases." + k),
                    "non-zero instrument biases are not supported");
  const std::string bl = cal + ".Band_Calibration_List.Band_Calibration";
  const CPLXMLNode* band = required_node(ic, "Band_Calibration_List.Band_Calibration", where, bl);
  const double first =
      required_number(band, "Swath_Range.FIRST_COL", where, bl + ".Swath_Range.FIRST_COL");
  const double last =
      required_number(band, "Swath_Range.LAST_COL", where, bl + ".Swath_Range.LAST_COL");
  if (!(last > first))
    throw Error(ErrorKind::InvalidContent, element_where(where, bl + ".Swath_Range"),
                "expected LAST_COL > FIRST_COL");
  const CPLXMLNode* los =
      required_node(band, "Polynomial_Look_Angles", where, bl + ".Polynomial_Look_Angles");
  const auto xlos = coefficients(los, "XLOS_", where, bl + ".Polynomial_Look_Angles");
  const auto ylos = coefficients(los, "YLOS_", where, bl + ".Polynomial_Look_Angles");
  // Tangents of the 0-based detector: with tan() applied, or a 1-based
  // index, the SPOT 6 Dataset_Extent corners are off by 6 m or 1.5 m.
  for (double c = first; c <= last; c += 1.0) {
    const double idx = c - first;
    d.look_directions.push_back(
        {detail::evaluate_polynomial(ylos, idx), -detail::evaluate_polynomial(xlos, idx), 1.0});
  }
  d.first_detector_col = first - 0.5;
  d.velocity_aberration = false;
  d.atmospheric_refraction = false;
  return d;
}

std::unique_ptr<OrbitalPushbroom> read_dimap_v2_sensor_model(const std::string& path) {
  return std::make_unique<OrbitalPushbroom>(parse_dimap_v2_sensor_data(read_text_file(path), path));
}

}  // namespace rfm
