#include "support/gcp_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"

namespace rfm::test {

const SensorModel& sample_sensor(const std::string& name) {
  static std::map<std::string, std::unique_ptr<SensorModel>> cache;
  auto& m = cache[name];
  if (!m) m = read_rigorous_model(std::string(RFM_SOURCE_DIR) + "/samples/" + name);
  return *m;
}

FitPoints simulate_gcps(const SensorModel& s, std::size_t n, const std::vector<double>& heights,
                        double sigma, unsigned seed, bool uniform) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  std::normal_distribution<double> noise(0.0, sigma > 0.0 ? sigma : 1.0);
  std::vector<CartesianPoint> ground;
  FitPoints pts;
  for (std::size_t i = 0; i < n; ++i) {
    FitPoint p;
    p.col = u(rng) * s.width();
    p.row = u(rng) * s.height();
    p.height = uniform
                   ? heights.front() + (heights.back() - heights.front()) * (u(rng) - 0.02) / 0.96
                   : heights[i % heights.size()];
    ground.push_back(s.image_to_ground(ImagePoint{p.col, p.row}, p.height));
    p.id = "g" + std::to_string(i);
    pts.push_back(p);
  }
  const std::vector<GroundPoint> geo = to_wgs84_geographic(s.crs(), ground);
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].lon = geo[i].lon;
    pts[i].lat = geo[i].lat;
    if (sigma > 0.0) {
      pts[i].col += noise(rng);
      pts[i].row += noise(rng);
    }
  }
  return pts;
}

std::set<std::string> add_blunders(FitPoints& pts, std::size_t count, unsigned seed, double min_px,
                                   double max_px) {
  std::mt19937 rng(seed);
  std::vector<std::size_t> order(pts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::uniform_real_distribution<double> size(min_px, max_px), angle(0.0, 2.0 * M_PI);
  std::set<std::string> ids;
  for (std::size_t k = 0; k < count && k < order.size(); ++k) {
    FitPoint& p = pts[order[k]];
    const double s = size(rng), a = angle(rng);
    p.col += s * std::cos(a);
    p.row += s * std::sin(a);
    ids.insert(p.id);
  }
  return ids;
}

double rms_against(const RfmModel& m, const FitPoints& truth) {
  double s2 = 0.0;
  for (const FitPoint& p : truth) {
    const ImagePoint q = ground_to_image(m, GroundPoint{p.lon, p.lat, p.height});
    s2 += (q.col - p.col) * (q.col - p.col) + (q.row - p.row) * (q.row - p.row);
  }
  return std::sqrt(s2 / (2.0 * static_cast<double>(truth.size())));
}

double max_against(const RfmModel& m, const FitPoints& truth) {
  double worst = 0.0;
  for (const FitPoint& p : truth) {
    const ImagePoint q = ground_to_image(m, GroundPoint{p.lon, p.lat, p.height});
    worst = std::max(worst, std::hypot(q.col - p.col, q.row - p.row));
  }
  return worst;
}

}  // namespace rfm::test
