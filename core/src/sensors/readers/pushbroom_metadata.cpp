#include "sensors/readers/pushbroom_metadata.hpp"

#include "rfm/util/error.hpp"
#include "sensors/readers/sensor_metadata_support.hpp"

namespace rfm::detail {

bool contains_all(const std::string& text, std::initializer_list<const char*> marks) {
  for (const char* mark : marks)
    if (text.find(mark) == std::string::npos) return false;
  return true;
}

OrbitalPushbroomData pushbroom_data(const std::string& where, const PushbroomElements& elements) {
  OrbitalPushbroomData d;
  d.where = where;
  d.ephemeris_element = elements.ephemeris;
  d.attitude_element = elements.attitude;
  d.line_time_element = elements.line_time;
  d.look_element = elements.look;
  return d;
}

bool is_dimap_document_root(const std::string& name) {
  return name == "Dimap_Document";
}

const CPLXMLNode* required_root(const XmlDocument& doc, bool (*accepts)(const std::string&),
                                const char* description, const ErrorLocation& where) {
  const CPLXMLNode* root = doc.root();
  if (!root || !accepts(root->pszValue))
    throw Error(
        ErrorKind::NotAModel, where,
        std::string("expected ") + description + ", found <" + (root ? root->pszValue : "") + ">");
  return root;
}

void read_raster_size(const CPLXMLNode* root, const std::string& prefix, const ErrorLocation& where,
                      OrbitalPushbroomData& d) {
  const std::string cols = prefix + ".NCOLS", rows = prefix + ".NROWS";
  d.width = static_cast<int>(required_number(root, cols.c_str(), where, cols));
  d.height = static_cast<int>(required_number(root, rows.c_str(), where, rows));
}

std::vector<LineTime> constant_rate_line_times(double row0, double period) {
  return {{row0, 0.0}, {row0 + 1000.0, 1000.0 * period}};
}

std::vector<EphemerisSample> read_state_vectors(const std::vector<const CPLXMLNode*>& points,
                                                const StateVectorKeys& keys, const UtcTime& epoch,
                                                const ErrorLocation& where,
                                                const std::string& label) {
  std::vector<EphemerisSample> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string l = label + ".Point[" + std::to_string(i + 1) + "]";
    const std::string location = l + "." + keys.location, velocity = l + "." + keys.velocity;
    const auto p =
        parse_numbers(required_text(points[i], keys.location, where, location), where, location);
    const auto v =
        parse_numbers(required_text(points[i], keys.velocity, where, velocity), where, velocity);
    if (p.size() != 3 || v.size() != 3)
      throw Error(ErrorKind::InvalidContent, element_where(where, l),
                  "expected 3 location and 3 velocity values");
    const double t =
        seconds_between(epoch, required_utc_time(points[i], keys.time, where, l + "." + keys.time));
    out.push_back({t, {p[0], p[1], p[2]}, {v[0], v[1], v[2]}});
  }
  return out;
}

ColumnRange read_column_range(const CPLXMLNode* node, const std::string& path,
                              const ErrorLocation& where, const std::string& label) {
  const std::string first = path + ".FIRST_COL", last = path + ".LAST_COL";
  return {required_number(node, first.c_str(), where, label + "." + first),
          required_number(node, last.c_str(), where, label + "." + last)};
}

void check_column_range(const ColumnRange& range, const ErrorLocation& where,
                        const std::string& label) {
  if (!(range.last > range.first))
    throw Error(ErrorKind::InvalidContent, element_where(where, label),
                "expected LAST_COL > FIRST_COL");
}

std::vector<CartesianPoint> polynomial_look_directions(const std::vector<double>& psi_x,
                                                       const std::vector<double>& psi_y,
                                                       const ColumnRange& range,
                                                       double index_origin) {
  std::vector<CartesianPoint> out;
  for (double c = range.first; c <= range.last; c += 1.0) {
    const double index = c - index_origin;
    out.push_back({evaluate_polynomial(psi_y, index), -evaluate_polynomial(psi_x, index), 1.0});
  }
  return out;
}

}  // namespace rfm::detail
