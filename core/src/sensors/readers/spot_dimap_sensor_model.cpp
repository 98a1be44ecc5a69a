#include "sensors/readers/spot_dimap_sensor_model.hpp"

#include <cmath>
#include <string>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/vec3.hpp"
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

}  // namespace

bool is_spot5_dimap(const std::string& text) {
  return detail::contains_all(text, {"<Dimap_Document", "<MISSION>SPOT</MISSION>", "<Data_Strip>"});
}

namespace {

// Line dating: SCENE_CENTER_LINE at SCENE_CENTER_TIME (the epoch), then one
// LINE_PERIOD a line.
UtcTime read_line_times(const CPLXMLNode* strip, const std::string& where,
                        OrbitalPushbroomData& d) {
  const std::string ts = d.line_time_element;
  const CPLXMLNode* stamp =
      required_node(strip, "Sensor_Configuration.Time_Stamp", where, d.line_time_element);
  const UtcTime epoch =
      detail::required_utc_time(stamp, "SCENE_CENTER_TIME", where, ts + ".SCENE_CENTER_TIME");
  const double centre_line =
      required_number(stamp, "SCENE_CENTER_LINE", where, ts + ".SCENE_CENTER_LINE");
  const double period = detail::required_positive_number(stamp, "LINE_PERIOD", where,
                                                         ts + ".LINE_PERIOD", "line period (s)");
  d.line_times = detail::constant_rate_line_times(centre_line - 0.5, period);
  return epoch;
}

// Ephemeris points: Location and Velocity X, Y, Z and the UTC TIME.
void read_ephemeris(const CPLXMLNode* strip, const UtcTime& epoch, const std::string& where,
                    OrbitalPushbroomData& d) {
  const CPLXMLNode* points = required_node(strip, "Ephemeris.Points", where, d.ephemeris_element);
  const auto list = children_named(points, "Point");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string l = d.ephemeris_element + ".Point[" + std::to_string(i + 1) + "]";
    EphemerisSample e;
    e.position = {required_number(list[i], "Location.X", where, l + ".Location.X"),
                  required_number(list[i], "Location.Y", where, l + ".Location.Y"),
                  required_number(list[i], "Location.Z", where, l + ".Location.Z")};
    e.velocity = {required_number(list[i], "Velocity.X", where, l + ".Velocity.X"),
                  required_number(list[i], "Velocity.Y", where, l + ".Velocity.Y"),
                  required_number(list[i], "Velocity.Z", where, l + ".Velocity.Z")};
    e.time = seconds_between(epoch, detail::required_utc_time(list[i], "TIME", where, l + ".TIME"));
    if (i > 0 && !(e.time > d.ephemeris.back().time))
      throw Error(ErrorKind::InvalidContent, element_where(where, l + ".TIME"),
                  "times out of order: this point is not after the previous one");
    d.ephemeris.push_back(e);
  }
  if (d.ephemeris.size() < 2)
    throw Error(
        ErrorKind::InvalidContent, element_where(where, d.ephemeris_element),
        "expected at least 2 ephemeris points, found " + std::to_string(d.ephemeris.size()));
  d.ephemeris_interpolation =
      d.ephemeris.size() >= 8 ? EphemerisInterpolation::Lagrange : EphemerisInterpolation::Hermite;
  d.lagrange_points = 8;
}

// The navigation frame -> orbital frame rotation of yaw, pitch and roll.
Matrix3 navigation_to_orbital(double yaw, double pitch, double roll) {
  const double cp = std::cos(pitch), sp = std::sin(pitch), cr = std::cos(roll), sr = std::sin(roll),
               cy = std::cos(yaw), sy = std::sin(yaw);
  return {{{cr * cy, -cr * sy, -sr},
           {cp * sy + sp * sr * cy, cp * cy - sp * sr * sy, sp * cr},
           {-sp * sy + cp * sr * cy, -sp * cy - cp * sr * sy, cp * cr}}};
}

// The orbital frame at time t: z up through the satellite, x along
// velocity x z, in ECEF.
Matrix3 orbital_to_ecef(const OrbitalPushbroomData& d, double t) {
  const CartesianPoint p =
      interpolate_position(d.ephemeris, t, d.ephemeris_interpolation, d.lagrange_points);
  const CartesianPoint v = interpolate_velocity(d.ephemeris, t);
  const CartesianPoint z = unit(p);
  const CartesianPoint x = unit(cross(v, z));
  const CartesianPoint y = cross(z, x);
  return {{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
}

// Corrected attitudes: navigation frame -> orbital frame -> ECEF, the
// samples inside the ephemeris span.
void read_attitudes(const CPLXMLNode* strip, const UtcTime& epoch, const std::string& where,
                    OrbitalPushbroomData& d) {
  const CPLXMLNode* corrected =
      required_node(strip, "Satellite_Attitudes.Corrected_Attitudes.Corrected_Attitude", where,
                    d.attitude_element + ".Corrected_Attitude");
  const auto angles = children_named(corrected, "Angles");
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const std::string l =
        d.attitude_element + ".Corrected_Attitude.Angles[" + std::to_string(i + 1) + "]";
    const double t =
        seconds_between(epoch, detail::required_utc_time(angles[i], "TIME", where, l + ".TIME"));
    const double yaw = required_number(angles[i], "YAW", where, l + ".YAW");
    const double pitch = required_number(angles[i], "PITCH", where, l + ".PITCH");
    const double roll = required_number(angles[i], "ROLL", where, l + ".ROLL");
    if (!d.attitude.empty() && !(t > d.attitude.back().time))
      throw Error(ErrorKind::InvalidContent, element_where(where, l + ".TIME"),
                  "times out of order: this sample is not after the previous one");
    const Matrix3 nav_to_orbital = navigation_to_orbital(yaw, pitch, roll);
    if (t < d.ephemeris.front().time || t > d.ephemeris.back().time) continue;
    d.attitude.push_back(
        {t, quaternion_from_matrix(multiply(orbital_to_ecef(d, t), nav_to_orbital))});
  }
}

// Look angles of the first band, one per detector in order.
void read_look_angles(const CPLXMLNode* strip, const std::string& where, OrbitalPushbroomData& d) {
  const CPLXMLNode* looks_list = required_node(
      strip,
      "Sensor_Configuration.Instrument_Look_Angles_List.Instrument_Look_Angles.Look_Angles_List",
      where, d.look_element + ".Instrument_Look_Angles.Look_Angles_List");
  const auto looks = children_named(looks_list, "Look_Angles");
  const std::string ll = d.look_element + ".Instrument_Look_Angles.Look_Angles_List.Look_Angles";
  for (std::size_t i = 0; i < looks.size(); ++i) {
    const std::string l = ll + "[" + std::to_string(i + 1) + "]";
    const double id = required_number(looks[i], "DETECTOR_ID", where, l + ".DETECTOR_ID");
    if (id != static_cast<double>(i + 1))
      throw Error(ErrorKind::InvalidContent, element_where(where, l + ".DETECTOR_ID"),
                  "expected detector " + std::to_string(i + 1) + " (detectors in order)");
    const double px = required_number(looks[i], "PSI_X", where, l + ".PSI_X");
    const double py = required_number(looks[i], "PSI_Y", where, l + ".PSI_Y");
    d.look_directions.push_back({-std::tan(py), std::tan(px), -1.0});
  }
  if (static_cast<int>(d.look_directions.size()) != d.width)
    throw Error(ErrorKind::InvalidContent, element_where(where, ll),
                std::to_string(d.look_directions.size()) + " look angles for " +
                    std::to_string(d.width) + " columns (NCOLS)");
  d.first_detector_col = 0.5;
}

}  // namespace

OrbitalPushbroomData parse_spot5_dimap_sensor_data(const std::string& text,
                                                   const std::string& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* root =
      detail::required_root(doc, detail::is_dimap_document_root, "a <Dimap_Document>", where);
  OrbitalPushbroomData d = detail::pushbroom_data(
      where, {"Data_Strip.Ephemeris.Points", "Data_Strip.Satellite_Attitudes.Corrected_Attitudes",
              "Data_Strip.Sensor_Configuration.Time_Stamp",
              "Data_Strip.Sensor_Configuration.Instrument_Look_Angles_List"});
  detail::read_raster_size(root, "Raster_Dimensions", where, d);
  const CPLXMLNode* strip = required_node(root, "Data_Strip", where, "Data_Strip");

  const UtcTime epoch = read_line_times(strip, where, d);
  read_ephemeris(strip, epoch, where, d);
  read_attitudes(strip, epoch, where, d);
  read_look_angles(strip, where, d);
  // The corner tie points agree to 0.5 m without aberration, 20 m with it.
  d.velocity_aberration = false;
  d.atmospheric_refraction = false;
  return d;
}

std::unique_ptr<OrbitalPushbroom> read_spot5_dimap_sensor_model(const std::string& path) {
  return std::make_unique<OrbitalPushbroom>(
      parse_spot5_dimap_sensor_data(read_text_file(path), path));
}

}  // namespace rfm
