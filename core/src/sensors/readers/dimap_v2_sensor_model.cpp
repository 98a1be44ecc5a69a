#include "sensors/readers/dimap_v2_sensor_model.hpp"

#include <cmath>
#include <string>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "sensors/readers/pushbroom_metadata.hpp"
#include "sensors/readers/sensor_metadata_support.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/utc_time.hpp"

namespace rfm {

namespace {

using detail::children_named;
using detail::element_where;
using detail::required_node;
using detail::required_number;

std::vector<double> coefficients(const CPLXMLNode* node, const std::string& prefix,
                                 const std::string& where, const std::string& label) {
  std::vector<double> c;
  for (int i = 0;; ++i) {
    const std::string key = prefix + std::to_string(i);
    const char* v = detail::optional_text(node, key.c_str(), where, label + "." + key);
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
  return detail::contains_all(text,
                              {"<Dimap_Document", "<Refined_Model>", "<Polynomial_Look_Angles>"});
}

namespace {

// Attitude quaternions Q0 (scalar) .. Q3 with their UTC TIME.
void read_attitudes(const CPLXMLNode* model, const UtcTime& start, const std::string& where,
                    OrbitalPushbroomData& d) {
  const auto quats = children_named(
      required_node(model, "Attitudes.Quaternion_List", where, d.attitude_element), "Quaternion");
  for (std::size_t i = 0; i < quats.size(); ++i) {
    const std::string l = d.attitude_element + ".Quaternion[" + std::to_string(i + 1) + "]";
    const double t =
        seconds_between(start, detail::required_utc_time(quats[i], "TIME", where, l + ".TIME"));
    d.attitude.push_back({t,
                          {required_number(quats[i], "Q0", where, l + ".Q0"),
                           required_number(quats[i], "Q1", where, l + ".Q1"),
                           required_number(quats[i], "Q2", where, l + ".Q2"),
                           required_number(quats[i], "Q3", where, l + ".Q3")}});
  }
}

// The first band's polynomial look angles over its swath; instrument biases
// must be zero.
void read_look_directions(const CPLXMLNode* model, const std::string& where,
                          OrbitalPushbroomData& d) {
  const std::string cal = d.look_element + ".Instrument_Calibration";
  const CPLXMLNode* ic =
      required_node(model, "Geometric_Calibration.Instrument_Calibration", where, cal);
  if (const CPLXMLNode* biases =
          detail::optional_node(ic, "Instrument_Biases", where, cal + ".Instrument_Biases"))
    for (const char* k : {"YAW", "PITCH", "ROLL"})
      if (detail::optional_number(biases, k, 0.0, where, cal + ".Instrument_Biases." + k) != 0.0)
        throw Error(ErrorKind::InvalidContent,
                    element_where(where, cal + ".Instrument_Biases." + k),
                    "non-zero instrument biases are not supported");
  const std::string bl = cal + ".Band_Calibration_List.Band_Calibration";
  const CPLXMLNode* band = required_node(ic, "Band_Calibration_List.Band_Calibration", where, bl);
  const detail::ColumnRange range = detail::read_column_range(band, "Swath_Range", where, bl);
  detail::check_column_range(range, where, bl + ".Swath_Range");
  const CPLXMLNode* los =
      required_node(band, "Polynomial_Look_Angles", where, bl + ".Polynomial_Look_Angles");
  const auto xlos = coefficients(los, "XLOS_", where, bl + ".Polynomial_Look_Angles");
  const auto ylos = coefficients(los, "YLOS_", where, bl + ".Polynomial_Look_Angles");
  // Tangents of the 0-based detector: with tan() applied, or a 1-based
  // index, the SPOT 6 Dataset_Extent corners are off by 6 m or 1.5 m.
  d.look_directions = detail::polynomial_look_directions(xlos, ylos, range, range.first);
  d.first_detector_col = range.first - 0.5;
}

}  // namespace

OrbitalPushbroomData parse_dimap_v2_sensor_data(const std::string& text, const std::string& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* root =
      detail::required_root(doc, detail::is_dimap_document_root, "a <Dimap_Document>", where);
  const std::string base = "Geometric_Data.Refined_Model";
  const CPLXMLNode* model = required_node(root, base.c_str(), where, base);
  OrbitalPushbroomData d = detail::pushbroom_data(
      where, {base + ".Ephemeris.Point_List", base + ".Attitudes.Quaternion_List", base + ".Time",
              base + ".Geometric_Calibration"});
  detail::read_raster_size(root, "Raster_Data.Raster_Dimensions", where, d);

  // Line dating: line 1 (row centre) at START.
  const UtcTime start = detail::required_utc_time(model, "Time.Time_Range.START", where,
                                                  base + ".Time.Time_Range.START");
  const double period_us = detail::required_positive_number(
      model, "Time.Time_Stamp.LINE_PERIOD", where, base + ".Time.Time_Stamp.LINE_PERIOD",
      "line period (microseconds)");
  d.line_times = detail::constant_rate_line_times(0.5, period_us * 1e-6);

  d.ephemeris = detail::read_state_vectors(
      children_named(required_node(model, "Ephemeris.Point_List", where, d.ephemeris_element),
                     "Point"),
      {"LOCATION_XYZ", "VELOCITY_XYZ", "TIME"}, start, where, d.ephemeris_element);
  d.ephemeris_interpolation = EphemerisInterpolation::Hermite;
  read_attitudes(model, start, where, d);
  read_look_directions(model, where, d);
  d.velocity_aberration = false;
  d.atmospheric_refraction = false;
  return d;
}

std::unique_ptr<OrbitalPushbroom> read_dimap_v2_sensor_model(const std::string& path) {
  return std::make_unique<OrbitalPushbroom>(parse_dimap_v2_sensor_data(read_text_file(path), path));
}

}  // namespace rfm
