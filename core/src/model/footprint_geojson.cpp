#include "rfm/model/footprint_geojson.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "rfm/util/error.hpp"

namespace rfm {

namespace {

using Ring = std::vector<std::array<double, 2>>;

// Twice the signed area (shoelace), positive counter-clockwise in lon/lat.
double signed_area2(const Ring& open_ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < open_ring.size(); ++i) {
    const auto& p = open_ring[i];
    const auto& q = open_ring[(i + 1) % open_ring.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

// Sutherland-Hodgman: the part of an open ring with sign * (lon - cut) >= 0.
Ring clip_at(const Ring& ring, double cut, double sign) {
  Ring out;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& p = ring[i];
    const auto& q = ring[(i + 1) % ring.size()];
    const bool p_in = sign * (p[0] - cut) >= 0.0, q_in = sign * (q[0] - cut) >= 0.0;
    if (p_in) out.push_back(p);
    if (p_in != q_in) {
      const double t = (cut - p[0]) / (q[0] - p[0]);
      out.push_back({cut, p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

// Counter-clockwise and closed.
Ring finished(Ring ring, double shift) {
  for (auto& p : ring) p[0] += shift;
  if (signed_area2(ring) < 0.0) std::reverse(ring.begin(), ring.end());
  ring.push_back(ring.front());
  return ring;
}

}  // namespace

std::vector<Ring> footprint_rings(const Footprint& f) {
  // Longitudes made continuous along the ring, the first one in [-180, 180].
  Ring ring;
  for (int c = 0; c < 4; ++c) {
    double lon = f.ground[c].lon;
    if (c == 0) {
      lon = std::remainder(lon, 360.0);
    } else {
      lon = ring.back()[0] + std::remainder(lon - ring.back()[0], 360.0);
    }
    ring.push_back({lon, f.ground[c].lat});
  }
  double lo = ring[0][0], hi = ring[0][0];
  for (const auto& p : ring) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
  if (hi > 180.0)
    return {finished(clip_at(ring, 180.0, -1.0), 0.0), finished(clip_at(ring, 180.0, 1.0), -360.0)};
  if (lo < -180.0)
    return {finished(clip_at(ring, -180.0, 1.0), 0.0),
            finished(clip_at(ring, -180.0, -1.0), 360.0)};
  return {finished(ring, 0.0)};
}

std::string footprints_to_geojson(const std::vector<Footprint>& footprints,
                                  const std::string& source, const std::string& ground_crs) {
  using json = nlohmann::ordered_json;  // "type" first, as GeoJSON is read
  if (!ground_crs.empty())
    throw Error(
        ErrorKind::Unsupported, ErrorLocation(source).with_key("ground_crs"),
        "GeoJSON footprints are in WGS 84 lon/lat only; this model's ground CRS is " + ground_crs);
  json features = json::array();
  static const char* const kCorner[4] = {"top-left", "top-right", "bottom-right", "bottom-left"};
  for (const Footprint& f : footprints) {
    json props = {{"source", source}, {"height", f.height}};
    props["image_corners"] = json::array();
    for (const ImagePoint& p : f.image) props["image_corners"].push_back({p.col, p.row});
    json geometry = nullptr;
    if (f.complete()) {
      const std::vector<Ring> rings = footprint_rings(f);
      if (rings.size() == 1) {
        geometry = {{"type", "Polygon"}, {"coordinates", json::array({rings[0]})}};
      } else {
        json polygons = json::array();
        for (const Ring& r : rings) polygons.push_back(json::array({r}));
        geometry = {{"type", "MultiPolygon"}, {"coordinates", polygons}};
      }
    } else {
      json failed = json::array();
      for (int c = 0; c < 4; ++c)
        if (!f.corner_ok(c))
          failed.push_back({{"corner", kCorner[c]}, {"reason", to_string(f.status[c])}});
      props["failed_corners"] = failed;
    }
    features.push_back({{"type", "Feature"}, {"properties", props}, {"geometry", geometry}});
  }
  const json fc = {{"type", "FeatureCollection"}, {"features", features}};
  return fc.dump(2) + "\n";
}

}  // namespace rfm
