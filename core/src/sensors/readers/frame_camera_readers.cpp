#include "rfm/sensors/readers/frame_camera_readers.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"
#include "util/json_document.hpp"
#include "util/vsi_input.hpp"

namespace rfm {

namespace {

std::string unquote(const std::string& s) {
  const std::string t = trim(s);
  if (t.size() >= 2 && (t.front() == '\'' || t.front() == '"') && t.back() == t.front())
    return t.substr(1, t.size() - 2);
  return t;
}

// The whole text as a finite number (util/number_text), into `out`.
bool number_in(const std::string& text, double& out) {
  const std::optional<double> v = parse_double(text);
  if (v) out = *v;
  return v.has_value();
}

// ---- orthority interior YAML (the subset its files use) --------------------

struct YamlValue {
  std::string text;               // scalar
  std::vector<std::string> list;  // [a, b]
  bool is_list = false;
  int line = 0;
};
using YamlCamera = std::map<std::string, YamlValue>;

std::map<std::string, YamlCamera> parse_interior_yaml(const std::string& text,
                                                      const ErrorLocation& where) {
  std::map<std::string, YamlCamera> cameras;
  std::istringstream in(text);
  std::string line, current;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (trim(line).empty()) continue;
    const bool indented = is_ascii_space(line[0]);
    const std::size_t colon = line.find(':');
    const ErrorLocation at = where.with_line(number);
    if (colon == std::string::npos)
      throw Error(ErrorKind::InvalidContent, at, "expected 'key: value'");
    const std::string key = unquote(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    if (!indented) {
      if (!value.empty())
        throw Error(ErrorKind::InvalidContent, at,
                    "expected a camera id followed by its indented parameters");
      current = key;
      cameras[current];
      continue;
    }
    if (current.empty())
      throw Error(ErrorKind::InvalidContent, at, "a parameter before any camera id");
    YamlValue v;
    v.line = number;
    if (!value.empty() && value.front() == '[') {
      if (value.back() != ']') throw Error(ErrorKind::InvalidContent, at, "expected a list [a, b]");
      v.is_list = true;
      std::stringstream items(value.substr(1, value.size() - 2));
      std::string item;
      while (std::getline(items, item, ',')) v.list.push_back(unquote(item));
    } else {
      v.text = unquote(value);
    }
    cameras[current][key] = v;
  }
  if (cameras.empty())
    throw Error(ErrorKind::InvalidContent, where,
                "no camera found; expected 'id:' then its parameters");
  return cameras;
}

double yaml_number(const YamlCamera& cam, const std::string& key, double fallback, bool required,
                   const ErrorLocation& where, const std::string& id) {
  auto it = cam.find(key);
  const ErrorLocation at = where.with_key(id + "." + key);
  if (it == cam.end()) {
    if (required) throw Error(ErrorKind::InvalidContent, at, "missing");
    return fallback;
  }
  double v = 0.0;
  if (it->second.is_list || !number_in(it->second.text, v))
    throw Error(ErrorKind::InvalidContent, at,
                "expected a number, found '" + it->second.text + "'");
  return v;
}

std::vector<double> yaml_numbers(const YamlCamera& cam, const std::string& key, bool required,
                                 const ErrorLocation& where, const std::string& id) {
  auto it = cam.find(key);
  const ErrorLocation at = where.with_key(id + "." + key);
  if (it == cam.end()) {
    if (required) throw Error(ErrorKind::InvalidContent, at, "missing");
    return {};
  }
  std::vector<double> out;
  if (!it->second.is_list) {
    double v = 0.0;
    if (!number_in(it->second.text, v))
      throw Error(ErrorKind::InvalidContent, at,
                  "expected a number or a list, found '" + it->second.text + "'");
    return {v};
  }
  for (const std::string& s : it->second.list) {
    double v = 0.0;
    if (!number_in(s, v))
      throw Error(ErrorKind::InvalidContent, at, "expected numbers, found '" + s + "'");
    out.push_back(v);
  }
  return out;
}

struct Interior {
  int width = 0, height = 0;
  InteriorOrientation io;
};

Interior interior_from_yaml(const YamlCamera& cam, const ErrorLocation& where,
                            const std::string& id) {
  auto type_it = cam.find("type");
  const std::string type = type_it == cam.end() ? "pinhole" : to_lower(type_it->second.text);
  if (type != "pinhole" && type != "brown" && type != "opencv")
    throw Error(ErrorKind::Unsupported, where.with_key(id + ".type"),
                "camera type '" + type + "' is not supported; expected pinhole, brown or opencv");
  const auto size = yaml_numbers(cam, "im_size", true, where, id);
  if (size.size() != 2 || !(size[0] >= 1) || !(size[1] >= 1) || size[0] != std::floor(size[0]) ||
      size[1] != std::floor(size[1]))
    throw Error(ErrorKind::InvalidContent, where.with_key(id + ".im_size"),
                "expected [width, height] in pixels");
  Interior out;
  out.width = static_cast<int>(size[0]);
  out.height = static_cast<int>(size[1]);
  const auto focal = yaml_numbers(cam, "focal_len", true, where, id);
  if (focal.empty() || focal.size() > 2 || !(focal[0] > 0))
    throw Error(ErrorKind::InvalidContent, where.with_key(id + ".focal_len"),
                "expected a positive focal length");
  const auto sensor = yaml_numbers(cam, "sensor_size", false, where, id);
  // Focal lengths in pixels per axis, as orthority's intrinsic matrix.
  double fx = 0, fy = 0, pixel = 0;
  const double fl_x = focal[0], fl_y = focal.size() == 2 ? focal[1] : focal[0];
  if (sensor.empty()) {
    fx = fl_x * out.width;
    fy = fl_y * out.width;
    pixel = 1.0 / out.width;  // focal_len is normalized by the sensor width
  } else {
    if (sensor.size() != 2 || !(sensor[0] > 0) || !(sensor[1] > 0))
      throw Error(ErrorKind::InvalidContent, where.with_key(id + ".sensor_size"),
                  "expected [width, height] > 0");
    fx = fl_x * out.width / sensor[0];
    fy = fl_y * out.height / sensor[1];
    pixel = sensor[0] / out.width;
  }
  if (std::abs(fx - fy) > 1e-9 * fx)
    throw Error(ErrorKind::Unsupported, where.with_key(id + ".focal_len"),
                "non-square pixels (focal lengths " + std::to_string(fx) + " and " +
                    std::to_string(fy) + " px) are not supported");
  out.io.pixel_size_mm = pixel;
  out.io.focal_length_mm = fx * pixel;
  const double cx = yaml_number(cam, "cx", 0.0, false, where, id);
  const double cy = yaml_number(cam, "cy", 0.0, false, where, id);
  const double size_max = std::max(out.width, out.height);
  out.io.x0_mm = size_max * cx * pixel;
  out.io.y0_mm = -size_max * cy * pixel;
  Distortion& d = out.io.distortion;
  d.k1 = yaml_number(cam, "k1", 0.0, false, where, id);
  d.k2 = yaml_number(cam, "k2", 0.0, false, where, id);
  d.k3 = yaml_number(cam, "k3", 0.0, false, where, id);
  d.p1 = -yaml_number(cam, "p1", 0.0, false, where, id);  // y down -> y up
  d.p2 = yaml_number(cam, "p2", 0.0, false, where, id);
  for (const char* k : {"k4", "k5", "k6", "s1", "s2", "s3", "s4", "tx", "ty"})
    if (yaml_number(cam, k, 0.0, false, where, id) != 0.0)
      throw Error(ErrorKind::Unsupported, where.with_key(id + "." + k),
                  "only the k1, k2, k3, p1, p2 distortion coefficients are supported");
  if (type == "pinhole" && !d.is_zero())
    throw Error(ErrorKind::InvalidContent, where.with_key(id + ".type"),
                "a pinhole camera has no distortion coefficients");
  return out;
}

// ---- orthority exterior CSV -------------------------------------------------

std::vector<std::string> split_fields(const std::string& line, bool comma) {
  std::vector<std::string> out;
  std::string field;
  char quote = 0;
  bool had = false;
  for (char c : line) {
    if (quote) {
      if (c == quote)
        quote = 0;
      else
        field += c;
      continue;
    }
    if (c == '\'' || c == '"') {
      quote = c;
      had = true;
      continue;
    }
    const bool sep = comma ? c == ',' : is_ascii_space(c);
    if (sep) {
      if (comma || had || !field.empty()) out.push_back(trim(field));
      field.clear();
      had = false;
    } else {
      field += c;
      had = had || !is_ascii_space(c);
    }
  }
  if (comma || had || !field.empty()) out.push_back(trim(field));
  return out;
}

std::string crs_beside(const std::string& csv) {
  const std::size_t dot = csv.find_last_of('.');
  const std::size_t slash = csv.find_last_of('/');
  const std::string stem = dot != std::string::npos && (slash == std::string::npos || dot > slash)
                               ? csv.substr(0, dot)
                               : csv;
  const std::string prj = stem + ".prj";
  if (!detail::is_input_file(prj)) return "";
  return trim(read_text_file(prj));
}

// A PROJ string as a CRS definition PROJ accepts ("+no_defs=True" is how
// orthority's files write the flag).
std::string normalize_crs(std::string crs) {
  if (!crs.empty() && crs[0] == '+') {
    const std::string bad = "+no_defs=True";
    const std::size_t p = crs.find(bad);
    if (p != std::string::npos) crs.replace(p, bad.size(), "+no_defs");
    if (crs.find("+type=crs") == std::string::npos) crs += " +type=crs";
  }
  return crs;
}

std::string stem_of(const std::string& name) {
  const std::size_t slash = name.find_last_of("/\\");
  std::string s = slash == std::string::npos ? name : name.substr(slash + 1);
  const std::size_t dot = s.find_last_of('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}

// ---- OpenSfM ----------------------------------------------------------------

using nlohmann::json;

Matrix3 rodrigues(double x, double y, double z) {
  const double angle = std::sqrt(x * x + y * y + z * z);
  Matrix3 r{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  if (angle < 1e-300) return r;
  const double kx = x / angle, ky = y / angle, kz = z / angle;
  const double c = std::cos(angle), s = std::sin(angle), v = 1.0 - c;
  r[0] = {c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s};
  r[1] = {ky * kx * v + kz * s, c + ky * ky * v, ky * kz * v - kx * s};
  r[2] = {kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v};
  return r;
}

// `at` with `name` appended to its key path ("cameras.x" + "width").
ErrorLocation below(const ErrorLocation& at, const std::string& name) {
  return at.with_key(at.key.empty() ? name : at.key + "." + name);
}

double json_number(const json& obj, const char* key, const ErrorLocation& where, double fallback,
                   bool required) {
  auto it = obj.find(key);
  if (it == obj.end()) {
    if (required) throw Error(ErrorKind::InvalidContent, below(where, key), "missing");
    return fallback;
  }
  if (!it->is_number())
    throw Error(ErrorKind::InvalidContent, below(where, key),
                "expected a number, found " + it->dump());
  return it->get<double>();
}

std::array<double, 3> json_vector3(const json& obj, const char* key, const ErrorLocation& where) {
  auto it = obj.find(key);
  if (it == obj.end()) throw Error(ErrorKind::InvalidContent, below(where, key), "missing");
  if (!it->is_array() || it->size() != 3)
    throw Error(ErrorKind::InvalidContent, below(where, key), "expected an array of 3 numbers");
  std::array<double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(*it)[i].is_number())
      throw Error(ErrorKind::InvalidContent, below(where, key), "expected an array of 3 numbers");
    v[i] = (*it)[i].get<double>();
  }
  return v;
}

// An OpenSfM camera (normalized image coordinates, see the header) as a
// FrameCamera interior in pixel units, for the JSON's image size or another
// of the same aspect ratio.
Interior opensfm_interior(const json& cam, const ErrorLocation& cw, int width_override,
                          int height_override) {
  if (!cam.is_object()) throw Error(ErrorKind::InvalidContent, cw, "expected an object");
  const std::string type = cam.contains("projection_type") && cam["projection_type"].is_string()
                               ? cam["projection_type"].get<std::string>()
                               : "";
  int width = static_cast<int>(json_number(cam, "width", cw, 0, true));
  int height = static_cast<int>(json_number(cam, "height", cw, 0, true));
  if (width < 1 || height < 1)
    throw Error(ErrorKind::InvalidContent, below(cw, "width"), "expected a positive image size");
  if (width_override > 0 && height_override > 0) {
    if (std::abs(static_cast<double>(width_override) * height -
                 static_cast<double>(height_override) * width) >
        0.01 * static_cast<double>(width) * height)
      throw Error(ErrorKind::Usage, cw,
                  "the image size " + std::to_string(width_override) + " x " +
                      std::to_string(height_override) +
                      " has another aspect ratio than the camera's " + std::to_string(width) +
                      " x " + std::to_string(height));
    width = width_override;
    height = height_override;
  }
  const double size = std::max(width, height);
  Interior out;
  out.width = width;
  out.height = height;
  InteriorOrientation& io = out.io;
  io.pixel_size_mm = 1.0;  // units: pixels
  double focal = 0.0;
  if (type == "perspective") {
    focal = json_number(cam, "focal", cw, 0, true);
    io.distortion.k1 = json_number(cam, "k1", cw, 0, false);
    io.distortion.k2 = json_number(cam, "k2", cw, 0, false);
  } else if (type == "brown") {
    focal = json_number(cam, "focal_x", cw, 0, true);
    const double fy = json_number(cam, "focal_y", cw, focal, false);
    if (std::abs(fy - focal) > 1e-12 * focal)
      throw Error(ErrorKind::Unsupported, below(cw, "focal_y"),
                  "focal_x != focal_y (non-square pixels) is not supported");
    io.x0_mm = json_number(cam, "c_x", cw, 0, false) * size;
    io.y0_mm = -json_number(cam, "c_y", cw, 0, false) * size;
    io.distortion.k1 = json_number(cam, "k1", cw, 0, false);
    io.distortion.k2 = json_number(cam, "k2", cw, 0, false);
    io.distortion.k3 = json_number(cam, "k3", cw, 0, false);
    io.distortion.p1 = -json_number(cam, "p1", cw, 0, false);  // y down -> y up
    io.distortion.p2 = json_number(cam, "p2", cw, 0, false);
  } else {
    throw Error(ErrorKind::Unsupported, below(cw, "projection_type"),
                "'" + type + "' is not supported; expected \"perspective\" or \"brown\"");
  }
  if (!(focal > 0.0))
    throw Error(ErrorKind::InvalidContent, cw, "expected a positive focal length");
  io.focal_length_mm = focal * size;
  return out;
}

// OpenSfM cameras by id from reconstruction.json (a list: the first
// reconstruction's "cameras") or cameras.json (an object of cameras);
// orthority drops the "v2 " prefix of the ids.
std::map<std::string, json> opensfm_cameras(const std::string& text, const ErrorLocation& where) {
  json doc = detail::parse_json_text(text, where, "a camera JSON document");
  const json* cams = &doc;
  if (doc.is_array()) {
    if (doc.empty() || !doc[0].is_object() || !doc[0].contains("cameras"))
      throw Error(ErrorKind::InvalidContent, where,
                  "expected a reconstruction list with 'cameras'");
    cams = &doc[0]["cameras"];
  } else if (doc.contains("cameras")) {
    cams = &doc["cameras"];
  }
  if (!cams->is_object() || cams->empty())
    throw Error(ErrorKind::InvalidContent, where, "no cameras found");
  std::map<std::string, json> out;
  for (auto it = cams->begin(); it != cams->end(); ++it) {
    std::string id = it.key();
    if (id.rfind("v2 ", 0) == 0) id = id.substr(3);
    out[id] = it.value();
  }
  return out;
}

}  // namespace

std::array<double, 3> omega_phi_kappa_of(const Matrix3& r) {
  const double phi = std::asin(std::clamp(r[0][2], -1.0, 1.0));
  const double kappa = std::atan2(-r[0][1], r[0][0]);
  const double omega = std::atan2(-r[1][2], r[2][2]);
  const double d = 180.0 / kPi;
  return {omega * d, phi * d, kappa * d};
}

namespace {

char first_char(const std::string& text) {
  for (char c : text)
    if (!is_ascii_space(c)) return c;
  return '\0';
}

// The interior parameters by camera id: orthority YAML, or OpenSfM JSON.
class InteriorSource {
 public:
  explicit InteriorSource(const std::string& path) : path_(path) {
    const std::string text = read_text_file(path);
    const char c = first_char(text);
    if (c == '[' || c == '{')
      opensfm_ = opensfm_cameras(text, path);
    else
      yaml_ = parse_interior_yaml(text, path);
  }
  std::size_t size() const { return yaml_.empty() ? opensfm_.size() : yaml_.size(); }
  /// The camera `id`, or the only one when `id` is empty.
  Interior get(const std::string& id, const ErrorLocation& at) const {
    if (!yaml_.empty()) {
      auto it = id.empty() ? yaml_.begin() : yaml_.find(id);
      check(it != yaml_.end(), id, at);
      return interior_from_yaml(it->second, path_, it->first);
    }
    auto it = id.empty() ? opensfm_.begin() : opensfm_.find(id);
    check(it != opensfm_.end(), id, at);
    return opensfm_interior(it->second, ErrorLocation(path_).with_key("cameras." + it->first), 0,
                            0);
  }

 private:
  void check(bool found, const std::string& id, const ErrorLocation& at) const {
    if (id.empty() && size() != 1)
      throw Error(ErrorKind::InvalidContent, at,
                  "no camera column and " + std::to_string(size()) + " cameras in " + path_ +
                      "; expected exactly one");
    if (!found)
      throw Error(ErrorKind::InvalidContent, at, "camera '" + id + "' is not in " + path_);
  }
  std::string path_;
  std::map<std::string, YamlCamera> yaml_;
  std::map<std::string, json> opensfm_;
};

NamedFrameCamera make_camera(const std::string& name, const Interior& interior,
                             const CartesianCrs& crs, const CartesianPoint& position,
                             const std::array<double, 3>& opk_deg) {
  ExteriorOrientation eo;
  eo.position = position;
  eo.angles_deg = opk_deg;
  eo.convention = AngleConvention::OmegaPhiKappa;
  NamedFrameCamera named;
  named.name = name;
  named.model =
      std::make_unique<FrameCamera>(crs, interior.width, interior.height, interior.io, eo);
  return named;
}

// orthority's GeoJSON exterior: world_crs (WKT), features with properties
// filename, camera, xyz and opk (radians).
std::vector<NamedFrameCamera> read_geojson_exterior(const std::string& text,
                                                    const ErrorLocation& where,
                                                    const InteriorSource& interior,
                                                    const std::string& crs_in) {
  json doc = detail::parse_json_text(text, where, "a camera JSON document");
  std::string crs_text = crs_in;
  if (crs_text.empty()) {
    if (!doc.contains("world_crs") || !doc["world_crs"].is_string())
      throw Error(ErrorKind::InvalidContent, where.with_key("world_crs"),
                  "missing; give the CRS of the camera positions");
    crs_text = doc["world_crs"].get<std::string>();
  }
  const CartesianCrs crs =
      resolve_cartesian_crs(normalize_crs(crs_text), crs_in.empty() ? where.with_key("world_crs")
                                                                    : where.with_option("crs"));
  if (!doc.contains("features") || !doc["features"].is_array())
    throw Error(ErrorKind::InvalidContent, where.with_key("features"),
                "missing; expected a FeatureCollection");
  std::vector<NamedFrameCamera> out;
  const json& features = doc["features"];
  for (std::size_t i = 0; i < features.size(); ++i) {
    const ErrorLocation fw = where.with_key("features[" + std::to_string(i) + "].properties");
    if (!features[i].contains("properties") || !features[i]["properties"].is_object())
      throw Error(ErrorKind::InvalidContent, fw, "missing");
    const json& p = features[i]["properties"];
    if (!p.contains("filename") || !p["filename"].is_string())
      throw Error(ErrorKind::InvalidContent, below(fw, "filename"), "missing");
    const std::string id =
        p.contains("camera") && p["camera"].is_string() ? p["camera"].get<std::string>() : "";
    const auto xyz = json_vector3(p, "xyz", fw);
    const auto opk = json_vector3(p, "opk", fw);
    const double d = 180.0 / kPi;
    out.push_back(make_camera(stem_of(p["filename"].get<std::string>()), interior.get(id, fw), crs,
                              {xyz[0], xyz[1], xyz[2]}, {opk[0] * d, opk[1] * d, opk[2] * d}));
  }
  if (out.empty()) throw Error(ErrorKind::InvalidContent, where, "no camera positions found");
  return out;
}

}  // namespace

std::vector<NamedFrameCamera> read_orthority_frame_cameras(const std::string& exterior_csv,
                                                           const std::string& interior_path,
                                                           const std::string& crs_in) {
  const InteriorSource interior(interior_path);
  const std::string text = read_text_file(exterior_csv);
  if (first_char(text) == '{') return read_geojson_exterior(text, exterior_csv, interior, crs_in);
  std::string crs_text = crs_in.empty() ? crs_beside(exterior_csv) : crs_in;
  if (crs_text.empty())
    throw Error(ErrorKind::Usage, ErrorLocation(exterior_csv).with_remedy("crs"),
                "no CRS for the camera positions: give one, or put a .prj file "
                "(WKT or PROJ string) beside the CSV");
  const CartesianCrs crs = resolve_cartesian_crs(
      normalize_crs(crs_text), crs_in.empty() ? ErrorLocation(exterior_csv)
                                              : ErrorLocation(exterior_csv).with_option("crs"));

  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool comma = false;
  std::map<std::string, std::size_t> column;
  std::vector<NamedFrameCamera> out;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const ErrorLocation at(exterior_csv, number);
    if (column.empty()) {
      comma = line.find(',') != std::string::npos;
      const auto fields = split_fields(line, comma);
      double dummy = 0.0;
      const bool has_header =
          std::any_of(fields.begin(), fields.end(),
                      [](const std::string& f) { return to_lower(f) == "x"; }) ||
          (fields.size() > 1 && !number_in(fields[1], dummy));
      if (has_header) {
        for (std::size_t i = 0; i < fields.size(); ++i) column[to_lower(fields[i])] = i;
        for (const char* k : {"filename", "x", "y", "z", "omega", "phi", "kappa"})
          if (!column.count(k))
            throw Error(ErrorKind::InvalidContent, at,
                        std::string("the header has no '") + k +
                            "' column; expected filename, x, y, z, omega, phi, kappa");
        continue;
      }
      // Legacy: name x y z omega phi kappa, no header.
      const char* legacy[] = {"filename", "x", "y", "z", "omega", "phi", "kappa"};
      for (std::size_t i = 0; i < 7; ++i) column[legacy[i]] = i;
    }
    const auto fields = split_fields(line, comma);
    auto field = [&](const char* key) -> const std::string& {
      const std::size_t i = column.at(key);
      if (i >= fields.size())
        throw Error(ErrorKind::InvalidContent, at.with_column(key),
                    std::string("missing the '") + key + "' value (" +
                        std::to_string(fields.size()) + " fields)");
      return fields[i];
    };
    auto value = [&](const char* key) {
      double v = 0.0;
      if (!number_in(field(key), v))
        throw Error(ErrorKind::InvalidContent, at,
                    std::string("'") + key + "': expected a number, found '" + field(key) + "'");
      return v;
    };
    const std::string camera_id = column.count("camera") ? field("camera") : "";
    out.push_back(make_camera(stem_of(field("filename")), interior.get(camera_id, at), crs,
                              {value("x"), value("y"), value("z")},
                              {value("omega"), value("phi"), value("kappa")}));
  }
  if (out.empty())
    throw Error(ErrorKind::InvalidContent, exterior_csv, "no camera positions found");
  return out;
}

std::vector<NamedFrameCamera> parse_opensfm_reconstruction(const std::string& text,
                                                           const ErrorLocation& where,
                                                           int width_override,
                                                           int height_override) {
  json doc = detail::parse_json_text(text, where, "a camera JSON document");
  if (!doc.is_array() || doc.empty())
    throw Error(ErrorKind::InvalidContent, where,
                "expected a JSON array of reconstructions (OpenSfM reconstruction.json)");
  const CartesianCrs ecef = resolve_cartesian_crs("EPSG:4978", where);
  std::vector<NamedFrameCamera> out;
  for (std::size_t r = 0; r < doc.size(); ++r) {
    const ErrorLocation rw = where.with_key("[" + std::to_string(r) + "]");
    const json& rec = doc[r];
    if (!rec.is_object() || !rec.contains("cameras") || !rec.contains("shots"))
      throw Error(ErrorKind::InvalidContent, rw, "expected an object with 'cameras' and 'shots'");
    // The topocentric frame: ENU at reference_lla on WGS84.
    double lat = 0, lon = 0, alt = 0;
    if (auto ref = rec.find("reference_lla"); ref != rec.end()) {
      lat = json_number(*ref, "latitude", below(rw, "reference_lla"), 0, true);
      lon = json_number(*ref, "longitude", below(rw, "reference_lla"), 0, true);
      alt = json_number(*ref, "altitude", below(rw, "reference_lla"), 0, false);
    } else {
      throw Error(ErrorKind::InvalidContent, below(rw, "reference_lla"),
                  "missing; without it the reconstruction has no geographic frame");
    }
    const CartesianPoint origin =
        geodetic_to_ecef({ecef.semi_major, ecef.semi_minor}, {lon, lat, alt});
    const double sl = std::sin(lat * kPi / 180), cl = std::cos(lat * kPi / 180);
    const double so = std::sin(lon * kPi / 180), co = std::cos(lon * kPi / 180);
    // Columns: east, north, up in ECEF.
    const Matrix3 enu_to_ecef{{{-so, -sl * co, cl * co}, {co, -sl * so, cl * so}, {0, cl, sl}}};
    const Matrix3 flip{{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};

    const json& cams = rec["cameras"];
    for (auto it = rec["shots"].begin(); it != rec["shots"].end(); ++it) {
      const ErrorLocation sw = below(rw, "shots." + it.key());
      const json& shot = it.value();
      if (!shot.contains("camera") || !shot["camera"].is_string())
        throw Error(ErrorKind::InvalidContent, below(sw, "camera"), "missing");
      const std::string cam_id = shot["camera"].get<std::string>();
      if (!cams.contains(cam_id))
        throw Error(ErrorKind::InvalidContent, below(sw, "camera"),
                    "camera '" + cam_id + "' is not in 'cameras'");
      const json& cam = cams[cam_id];
      const ErrorLocation cw = below(rw, "cameras." + cam_id);
      const Interior interior = opensfm_interior(cam, cw, width_override, height_override);
      const int width = interior.width, height = interior.height;
      const InteriorOrientation io = interior.io;
      const auto rot = json_vector3(shot, "rotation", sw);
      const auto tr = json_vector3(shot, "translation", sw);
      const Matrix3 world_to_cam = rodrigues(rot[0], rot[1], rot[2]);
      const Matrix3 cam_to_world = transpose(world_to_cam);
      // Centre O = -R^T t (topocentric), then ECEF.
      CartesianPoint o{};
      o.x = -(cam_to_world[0][0] * tr[0] + cam_to_world[0][1] * tr[1] + cam_to_world[0][2] * tr[2]);
      o.y = -(cam_to_world[1][0] * tr[0] + cam_to_world[1][1] * tr[1] + cam_to_world[1][2] * tr[2]);
      o.z = -(cam_to_world[2][0] * tr[0] + cam_to_world[2][1] * tr[1] + cam_to_world[2][2] * tr[2]);
      const auto& m = enu_to_ecef;
      ExteriorOrientation eo;
      eo.position = {origin.x + m[0][0] * o.x + m[0][1] * o.y + m[0][2] * o.z,
                     origin.y + m[1][0] * o.x + m[1][1] * o.y + m[1][2] * o.z,
                     origin.z + m[2][0] * o.x + m[2][1] * o.y + m[2][2] * o.z};
      eo.angles_deg = omega_phi_kappa_of(multiply(multiply(enu_to_ecef, cam_to_world), flip));
      eo.convention = AngleConvention::OmegaPhiKappa;
      NamedFrameCamera named;
      named.name = it.key();
      named.model = std::make_unique<FrameCamera>(ecef, width, height, io, eo);
      out.push_back(std::move(named));
    }
  }
  if (out.empty()) throw Error(ErrorKind::InvalidContent, where, "no shots found");
  return out;
}

std::vector<NamedFrameCamera> read_opensfm_reconstruction(const std::string& path, int width,
                                                          int height) {
  return parse_opensfm_reconstruction(read_text_file(path), path, width, height);
}

}  // namespace rfm
