#include "sensors/readers/dg_xml_sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "formats/dg_xml_rpc_format.hpp"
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
using detail::node_text;
using detail::parse_numbers;
using detail::required_node;
using detail::required_number;
using detail::required_text;

struct TimedList {
  UtcTime start;
  double interval = 0.0;
  std::vector<std::vector<double>> rows;  // each starts with the 1-based index
};

// EPH or ATT: STARTTIME, TIMEINTERVAL, NUMPOINTS and the list of records.
TimedList read_timed_list(const CPLXMLNode* isd, const char* block, const char* list,
                          const char* item, std::size_t min_values, const std::string& where) {
  const std::string b(block);
  const CPLXMLNode* node = required_node(isd, block, where, b);
  TimedList out;
  out.start = detail::required_utc_time(node, "STARTTIME", where, b + ".STARTTIME");
  out.interval = detail::required_positive_number(node, "TIMEINTERVAL", where, b + ".TIMEINTERVAL",
                                                  "interval");
  const double declared = required_number(node, "NUMPOINTS", where, b + ".NUMPOINTS");
  const std::string list_label = b + "." + list;
  const CPLXMLNode* lst = required_node(node, list, where, list_label);
  const auto items = children_named(lst, item);
  const std::string item_label = list_label + "." + item;
  double previous = 0.0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string label = item_label + "[" + std::to_string(i + 1) + "]";
    std::vector<double> v = parse_numbers(node_text(items[i]), where, label);
    if (v.size() < min_values)
      throw Error(ErrorKind::InvalidContent, element_where(where, label),
                  "expected at least " + std::to_string(min_values) + " numbers, found " +
                      std::to_string(v.size()));
    if (i > 0 && !(v[0] > previous))
      throw Error(ErrorKind::InvalidContent, element_where(where, label),
                  "times out of order: point index " + std::to_string(v[0]) +
                      " does not follow index " + std::to_string(previous));
    previous = v[0];
    out.rows.push_back(std::move(v));
  }
  if (static_cast<double>(out.rows.size()) != declared)
    throw Error(ErrorKind::InvalidContent, element_where(where, list_label),
                "NUMPOINTS says " + std::to_string(static_cast<long long>(declared)) +
                    " points, the list has " + std::to_string(out.rows.size()) +
                    " (truncated metadata?)");
  return out;
}

Quaternion attitude_near(const std::vector<AttitudeSample>& att, double t) {
  std::size_t k = 0;
  while (k + 2 < att.size() && att[k + 1].time < t) ++k;
  const double s = (t - att[k].time) / (att[k + 1].time - att[k].time);
  return slerp(att[k].body_to_ecef, att[k + 1].body_to_ecef, std::clamp(s, 0.0, 1.0));
}

CartesianPoint rotate(const Matrix3& m, const CartesianPoint& v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
          m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

// Line dating: the TLC list (line, seconds from TLCTIME) when there is one,
// else FIRSTLINETIME and the average line rate.
void read_line_times(const CPLXMLNode* image, const UtcTime& epoch, const std::string& where,
                     OrbitalPushbroomData& d) {
  const double line_rate = detail::required_positive_number(image, "AVGLINERATE", where,
                                                            "IMD.IMAGE.AVGLINERATE", "line rate");
  if (const char* tlc_time = detail::optional_text(image, "TLCTIME", where, "IMD.IMAGE.TLCTIME")) {
    const double t0 =
        seconds_between(epoch, parse_utc_time(tlc_time, element_where(where, "IMD.IMAGE.TLCTIME")));
    const auto entries = children_named(
        detail::optional_node(image, "TLCLISTList", where, "IMD.IMAGE.TLCLISTList"), "TLCLIST");
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::string label = "IMD.IMAGE.TLCLISTList.TLCLIST[" + std::to_string(i + 1) + "]";
      const auto v = parse_numbers(node_text(entries[i]), where, label);
      if (v.size() != 2)
        throw Error(ErrorKind::InvalidContent, element_where(where, label),
                    "expected 'line seconds', two numbers");
      // TLC line numbers count row centres: line 0 is GDAL row 0.5.
      d.line_times.push_back({v[0] + 0.5, t0 + v[1]});
    }
    if (d.line_times.size() == 1)
      d.line_times.push_back({d.line_times[0].row + line_rate, d.line_times[0].time + 1.0});
  }
  if (d.line_times.empty()) {
    const double t0 = seconds_between(
        epoch, detail::required_utc_time(image, "FIRSTLINETIME", where, "IMD.IMAGE.FIRSTLINETIME"));
    d.line_times = {{0.5, t0}, {0.5 + line_rate, t0 + 1.0}};
    d.line_time_element = "IMD.IMAGE.FIRSTLINETIME";
  }
}

// Only a distortion-free camera is modelled: every coefficient must be zero.
void check_no_optical_distortion(const CPLXMLNode* geo, const std::string& where) {
  const CPLXMLNode* dist =
      detail::optional_node(geo, "OPTICAL_DISTORTION", where, "GEO.OPTICAL_DISTORTION");
  if (!dist) return;
  const double order =
      detail::optional_number(dist, "POLYORDER", -1.0, where, "GEO.OPTICAL_DISTORTION.POLYORDER");
  if (!(order > 0.0)) return;
  for (const char* list : {"ALISTList", "BLISTList", "ALIST", "BLIST"}) {
    const CPLXMLNode* l =
        detail::optional_node(dist, list, where, std::string("GEO.OPTICAL_DISTORTION.") + list);
    for (const CPLXMLNode* c = l ? l->psChild : nullptr; c; c = c->psNext) {
      if (c->eType != CXT_Element && c->eType != CXT_Text) continue;
      const std::string t = c->eType == CXT_Text ? c->pszValue : node_text(c);
      for (double v : parse_numbers(t, where, "GEO.OPTICAL_DISTORTION"))
        if (v != 0.0)
          throw Error(ErrorKind::InvalidContent, element_where(where, "GEO.OPTICAL_DISTORTION"),
                      "non-zero optical distortion is not supported");
    }
  }
}

CartesianPoint perspective_centre(const CPLXMLNode* geo, const std::string& where) {
  return {detail::optional_number(geo, "PERSPECTIVE_CENTER.CX", 0.0, where,
                                  "GEO.PERSPECTIVE_CENTER.CX"),
          detail::optional_number(geo, "PERSPECTIVE_CENTER.CY", 0.0, where,
                                  "GEO.PERSPECTIVE_CENTER.CY"),
          detail::optional_number(geo, "PERSPECTIVE_CENTER.CZ", 0.0, where,
                                  "GEO.PERSPECTIVE_CENTER.CZ")};
}

// CAMERA_ATTITUDE (q4 the scalar), identity when absent.
Matrix3 camera_to_body(const CPLXMLNode* geo, const std::string& where) {
  Quaternion qcs{1, 0, 0, 0};
  if (const CPLXMLNode* ca =
          detail::optional_node(geo, "CAMERA_ATTITUDE", where, "GEO.CAMERA_ATTITUDE"))
    qcs = {required_number(ca, "QCS4", where, "GEO.CAMERA_ATTITUDE.QCS4"),
           required_number(ca, "QCS1", where, "GEO.CAMERA_ATTITUDE.QCS1"),
           required_number(ca, "QCS2", where, "GEO.CAMERA_ATTITUDE.QCS2"),
           required_number(ca, "QCS3", where, "GEO.CAMERA_ATTITUDE.QCS3")};
  return rotation_matrix(qcs);
}

// The detector array of the image's band: a straight line of detectors in
// the focal plane (origin, rotation, pitch), at the principal distance.
void read_look_directions(const CPLXMLNode* imd, const CPLXMLNode* geo, double principal_distance,
                          const Matrix3& camera_to_body, const std::string& where,
                          OrbitalPushbroomData& d) {
  const std::string band = required_text(imd, "BANDID", where, "IMD.BANDID");
  const std::string mounting_label = "GEO.DETECTOR_MOUNTING.BAND_" + band;
  const CPLXMLNode* mounting =
      required_node(geo, ("DETECTOR_MOUNTING.BAND_" + band).c_str(), where, mounting_label);
  const auto arrays = children_named(mounting, "DETECTOR_ARRAY");
  if (arrays.size() != 1)
    throw Error(ErrorKind::InvalidContent, element_where(where, mounting_label + ".DETECTOR_ARRAY"),
                "expected exactly one detector array, found " + std::to_string(arrays.size()));
  const std::string al = mounting_label + ".DETECTOR_ARRAY";
  const double ox = required_number(arrays[0], "DETORIGINX", where, al + ".DETORIGINX");
  const double oy = required_number(arrays[0], "DETORIGINY", where, al + ".DETORIGINY");
  const double rot =
      required_number(arrays[0], "DETROTANGLE", where, al + ".DETROTANGLE") * kPi / 180.0;
  const double pitch = detail::required_positive_number(arrays[0], "DETPITCH", where,
                                                        al + ".DETPITCH", "pitch (mm)");
  d.look_element = al;
  d.first_detector_col = 0.5;
  d.look_directions.reserve(static_cast<std::size_t>(std::max(d.width, 0)));
  for (int c = 0; c < d.width; ++c) {
    const CartesianPoint cam{ox + c * pitch * std::sin(rot), oy - c * pitch * std::cos(rot),
                             principal_distance};
    d.look_directions.push_back(rotate(camera_to_body, cam));
  }
}

// Ephemeris, moved to the perspective centre.
std::vector<EphemerisSample> ephemeris_at_centre(const TimedList& eph, const CartesianPoint& centre,
                                                 const std::vector<AttitudeSample>& attitude) {
  std::vector<EphemerisSample> out;
  const double eph_t0 = 0.0;
  for (const auto& r : eph.rows) {
    EphemerisSample e;
    e.time = eph_t0 + (r[0] - 1.0) * eph.interval;
    e.position = {r[1], r[2], r[3]};
    e.velocity = {r[4], r[5], r[6]};
    if ((centre.x != 0.0 || centre.y != 0.0 || centre.z != 0.0) && attitude.size() >= 2) {
      const CartesianPoint offset =
          rotate(rotation_matrix(attitude_near(attitude, e.time)), centre);
      e.position.x += offset.x;
      e.position.y += offset.y;
      e.position.z += offset.z;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace

OrbitalPushbroomData parse_dg_xml_sensor_data(const std::string& text, const std::string& where) {
  const detail::XmlDocument doc(text, where);
  const CPLXMLNode* isd =
      detail::required_root(doc, is_dg_xml_root_element, "a DigitalGlobe <isd> document", where);
  OrbitalPushbroomData d = detail::pushbroom_data(
      where,
      {"EPH.EPHEMLISTList", "ATT.ATTLISTList", "IMD.IMAGE.TLCLISTList", "GEO.DETECTOR_MOUNTING"});

  // Image size and line dating.
  const CPLXMLNode* imd = required_node(isd, "IMD", where, "IMD");
  d.width = static_cast<int>(required_number(imd, "NUMCOLUMNS", where, "IMD.NUMCOLUMNS"));
  d.height = static_cast<int>(required_number(imd, "NUMROWS", where, "IMD.NUMROWS"));
  const CPLXMLNode* image = required_node(imd, "IMAGE", where, "IMD.IMAGE");
  const TimedList eph = read_timed_list(isd, "EPH", "EPHEMLISTList", "EPHEMLIST", 7, where);
  const TimedList att = read_timed_list(isd, "ATT", "ATTLISTList", "ATTLIST", 5, where);
  const UtcTime epoch = eph.start;
  read_line_times(image, epoch, where, d);

  // Attitude: body -> ECEF, q4 the scalar.
  const double att_t0 = seconds_between(epoch, att.start);
  for (const auto& r : att.rows)
    d.attitude.push_back({att_t0 + (r[0] - 1.0) * att.interval, {r[4], r[1], r[2], r[3]}});

  // Camera geometry.
  const CPLXMLNode* geo = required_node(isd, "GEO", where, "GEO");
  const double pd = detail::required_positive_number(
      geo, "PRINCIPAL_DISTANCE.PD", where, "GEO.PRINCIPAL_DISTANCE.PD", "principal distance (mm)");
  check_no_optical_distortion(geo, where);
  const CartesianPoint centre = perspective_centre(geo, where);
  read_look_directions(imd, geo, pd, camera_to_body(geo, where), where, d);

  d.ephemeris = ephemeris_at_centre(eph, centre, d.attitude);
  d.velocity_aberration = true;
  d.atmospheric_refraction = true;
  return d;
}

std::unique_ptr<OrbitalPushbroom> parse_dg_xml_sensor_model(const std::string& text,
                                                            const std::string& where) {
  return std::make_unique<OrbitalPushbroom>(parse_dg_xml_sensor_data(text, where));
}

std::unique_ptr<OrbitalPushbroom> read_dg_xml_sensor_model(const std::string& path) {
  return parse_dg_xml_sensor_model(read_text_file(path), path);
}

}  // namespace rfm
