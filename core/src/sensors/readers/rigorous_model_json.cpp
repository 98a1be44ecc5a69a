#include "rfm/sensors/readers/rigorous_model_json.hpp"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>

#include "rfm/sensors/dlt_camera.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "util/json_document.hpp"

namespace rfm {

namespace {

using nlohmann::json;

// Where an error is: the file and the dotted key.
struct Context {
  ErrorLocation where;
  Error error(const std::string& key, const std::string& what) const {
    return Error(ErrorKind::InvalidContent, where.with_key(key), what);
  }
  /// The document is not a rigorous model of this format at all.
  Error not_a_model(const std::string& key, const std::string& what) const {
    return Error(ErrorKind::NotAModel, key.empty() ? where : where.with_key(key), what);
  }
};

std::string describe(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void check_keys(const Context& c, const json& obj, const std::string& prefix,
                std::initializer_list<const char*> allowed) {
  const std::set<std::string> ok(allowed.begin(), allowed.end());
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!ok.count(it.key())) {
      std::string list;
      for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
      throw c.error(prefix + it.key(), "unknown key; expected one of: " + list);
    }
  }
}

const json& member(const Context& c, const json& obj, const std::string& prefix, const char* key) {
  auto it = obj.find(key);
  if (it == obj.end()) throw c.error(prefix + key, "missing");
  return *it;
}

const json& object(const Context& c, const json& obj, const std::string& prefix, const char* key) {
  const json& v = member(c, obj, prefix, key);
  if (!v.is_object()) throw c.error(prefix + key, "expected an object, found " + describe(v));
  return v;
}

double number(const Context& c, const json& v, const std::string& key) {
  if (!v.is_number()) throw c.error(key, "expected a number, found " + describe(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw c.error(key, "expected a finite number");
  return d;
}

double number(const Context& c, const json& obj, const std::string& prefix, const char* key) {
  return number(c, member(c, obj, prefix, key), prefix + key);
}

double positive(const Context& c, const json& obj, const std::string& prefix, const char* key) {
  const double d = number(c, obj, prefix, key);
  if (!(d > 0.0))
    throw c.error(prefix + key, "expected a positive number, found " + describe(obj[key]));
  return d;
}

int positive_integer(const Context& c, const json& obj, const std::string& prefix,
                     const char* key) {
  const json& v = member(c, obj, prefix, key);
  if (!v.is_number_integer() || v.get<long long>() <= 0 || v.get<long long>() > 100000000)
    throw c.error(prefix + key, "expected a positive integer, found " + describe(v));
  return static_cast<int>(v.get<long long>());
}

template <std::size_t N>
std::array<double, N> numbers(const Context& c, const json& obj, const std::string& prefix,
                              const char* key) {
  const json& v = member(c, obj, prefix, key);
  if (!v.is_array() || v.size() != N)
    throw c.error(prefix + key,
                  "expected an array of " + std::to_string(N) + " numbers, found " + describe(v));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = number(c, v[i], prefix + key + "[" + std::to_string(i) + "]");
  return out;
}

CartesianPoint point(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}

InteriorOrientation read_interior(const Context& c, const json& root, bool allow_distortion) {
  const std::string p = "interior.";
  const json& in = object(c, root, "", "interior");
  if (!allow_distortion && in.contains("distortion"))
    throw c.error(p + "distortion", "lens distortion is only supported for \"type\": \"frame\"");
  if (allow_distortion)
    check_keys(c, in, p, {"focal_length_mm", "pixel_size_mm", "principal_point_mm", "distortion"});
  else
    check_keys(c, in, p, {"focal_length_mm", "pixel_size_mm", "principal_point_mm"});
  InteriorOrientation io;
  io.focal_length_mm = positive(c, in, p, "focal_length_mm");
  io.pixel_size_mm = positive(c, in, p, "pixel_size_mm");
  if (in.contains("principal_point_mm")) {
    const auto pp = numbers<2>(c, in, p, "principal_point_mm");
    io.x0_mm = pp[0];
    io.y0_mm = pp[1];
  }
  if (in.contains("distortion")) {
    const std::string dp = p + "distortion.";
    const json& d = object(c, in, p, "distortion");
    check_keys(c, d, dp, {"k1", "k2", "k3", "p1", "p2"});
    auto opt = [&](const char* k) { return d.contains(k) ? number(c, d, dp, k) : 0.0; };
    io.distortion = {opt("k1"), opt("k2"), opt("k3"), opt("p1"), opt("p2")};
  }
  return io;
}

ExteriorOrientation read_exterior(const Context& c, const json& ex) {
  const std::string p = "exterior.";
  ExteriorOrientation eo;
  eo.position = point(numbers<3>(c, ex, p, "position"));
  eo.angles_deg = numbers<3>(c, ex, p, "angles_deg");
  const json& conv = member(c, ex, p, "convention");
  const std::string s = conv.is_string() ? conv.get<std::string>() : "";
  if (s == "omega-phi-kappa")
    eo.convention = AngleConvention::OmegaPhiKappa;
  else if (s == "phi-omega-kappa")
    eo.convention = AngleConvention::PhiOmegaKappa;
  else
    throw c.error(p + "convention",
                  "expected \"omega-phi-kappa\" or \"phi-omega-kappa\", found " + describe(conv));
  return eo;
}

std::unique_ptr<SensorModel> build(const Context& c, const json& root) {
  if (!root.is_object()) throw c.not_a_model("", "expected a JSON object at the top level");
  if (!root.contains("type")) throw c.not_a_model("type", "missing");
  const json& type_value = root["type"];
  const std::string type = type_value.is_string() ? type_value.get<std::string>() : "";
  if (type != "frame" && type != "linear_pushbroom" && type != "dlt")
    throw c.not_a_model("type", "expected \"frame\", \"linear_pushbroom\" or \"dlt\", found " +
                                    describe(type_value));
  if (type == "dlt")
    check_keys(c, root, "", {"type", "crs", "image", "parameters", "description"});
  else
    check_keys(c, root, "", {"type", "crs", "image", "interior", "exterior", "description"});

  const json& crs_value = member(c, root, "", "crs");
  if (!crs_value.is_string() || crs_value.get<std::string>().empty())
    throw c.error("crs",
                  "expected a CRS name such as \"EPSG:32650\", found " + describe(crs_value));
  CartesianCrs crs = resolve_cartesian_crs(crs_value.get<std::string>(), c.where.with_key("crs"));

  const json& image = object(c, root, "", "image");
  check_keys(c, image, "image.", {"width", "height"});
  const int width = positive_integer(c, image, "image.", "width");
  const int height = positive_integer(c, image, "image.", "height");

  if (type == "dlt") {
    const DltParameters l = numbers<11>(c, root, "", "parameters");
    try {
      return std::make_unique<DltCamera>(std::move(crs), width, height, l);
    } catch (const Error& e) {
      throw c.error("parameters", e.what());
    }
  }

  const json& ex = object(c, root, "", "exterior");
  if (type == "frame") {
    check_keys(c, ex, "exterior.", {"position", "angles_deg", "convention"});
    const InteriorOrientation io = read_interior(c, root, true);
    const ExteriorOrientation eo = read_exterior(c, ex);
    return std::make_unique<FrameCamera>(std::move(crs), width, height, io, eo);
  }
  check_keys(c, ex, "exterior.",
             {"position", "angles_deg", "convention", "position_rate", "angles_rate_deg",
              "reference_row"});
  const InteriorOrientation io = read_interior(c, root, false);
  const ExteriorOrientation eo = read_exterior(c, ex);
  PushbroomMotion motion;
  motion.position_rate = point(numbers<3>(c, ex, "exterior.", "position_rate"));
  motion.angles_rate_deg = numbers<3>(c, ex, "exterior.", "angles_rate_deg");
  motion.reference_row =
      ex.contains("reference_row") ? number(c, ex, "exterior.", "reference_row") : 0.5 * height;
  return std::make_unique<LinearPushbroom>(std::move(crs), width, height, io, eo, motion);
}

json array3(const CartesianPoint& p) {
  return json::array({p.x, p.y, p.z});
}
json array3(const std::array<double, 3>& a) {
  return json::array({a[0], a[1], a[2]});
}

json interior_json(const InteriorOrientation& io) {
  json in = {{"focal_length_mm", io.focal_length_mm},
             {"pixel_size_mm", io.pixel_size_mm},
             {"principal_point_mm", json::array({io.x0_mm, io.y0_mm})}};
  if (!io.distortion.is_zero()) {
    const Distortion& d = io.distortion;
    in["distortion"] = {{"k1", d.k1}, {"k2", d.k2}, {"k3", d.k3}, {"p1", d.p1}, {"p2", d.p2}};
  }
  return in;
}

json exterior_json(const ExteriorOrientation& eo) {
  return {{"position", array3(eo.position)},
          {"angles_deg", array3(eo.angles_deg)},
          {"convention", to_string(eo.convention)}};
}

}  // namespace

std::unique_ptr<SensorModel> parse_rigorous_model(const std::string& text,
                                                  const ErrorLocation& where) {
  const json root = detail::parse_json_text(text, where, "a rigorous-model JSON document");
  return build(Context{where}, root);
}

std::unique_ptr<SensorModel> read_rigorous_model(const std::string& path) {
  return parse_rigorous_model(read_text_file(path), path);
}

std::string format_rigorous_model(const SensorModel& model, const std::string& description) {
  // nlohmann::json keeps keys sorted; insertion order is not needed for a
  // reader that looks keys up by name.
  json root;
  if (!description.empty()) root["description"] = description;
  root["type"] = model.type();
  root["crs"] = model.crs().definition;
  root["image"] = {{"width", model.width()}, {"height", model.height()}};
  if (const auto* frame = dynamic_cast<const FrameCamera*>(&model)) {
    root["interior"] = interior_json(frame->interior());
    root["exterior"] = exterior_json(frame->exterior());
  } else if (const auto* pb = dynamic_cast<const LinearPushbroom*>(&model)) {
    root["interior"] = interior_json(pb->interior());
    json ex = exterior_json(pb->exterior());
    ex["position_rate"] = array3(pb->motion().position_rate);
    ex["angles_rate_deg"] = array3(pb->motion().angles_rate_deg);
    ex["reference_row"] = pb->motion().reference_row;
    root["exterior"] = ex;
  } else if (const auto* dlt = dynamic_cast<const DltCamera*>(&model)) {
    json l = json::array();
    for (double v : dlt->parameters()) l.push_back(v);
    root["parameters"] = l;
  } else {
    throw Error(ErrorKind::Unsupported, {},
                std::string("format_rigorous_model: unknown sensor model type ") + model.type());
  }
  return root.dump(2) + "\n";
}

}  // namespace rfm
