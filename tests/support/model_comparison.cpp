#include "support/model_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"

namespace rfm::test {

namespace {

struct Accumulator {
  PixelDifferences d;
  double sum2 = 0.0;
  void add(double dc, double dr) {
    const double e = std::hypot(dc, dr);
    d.max = std::max(d.max, e);
    d.max_col = std::max(d.max_col, std::abs(dc));
    d.max_row = std::max(d.max_row, std::abs(dr));
    d.mean_col += dc;
    d.mean_row += dr;
    sum2 += e * e;
    ++d.count;
  }
  PixelDifferences done() {
    if (d.count) {
      d.rms = std::sqrt(sum2 / static_cast<double>(d.count));
      d.mean_col /= static_cast<double>(d.count);
      d.mean_row /= static_cast<double>(d.count);
    }
    return d;
  }
};

std::vector<ImagePoint> grid(const SensorModel& model, int n) {
  std::vector<ImagePoint> out;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      out.push_back({model.width() * static_cast<double>(i) / (n - 1),
                     model.height() * static_cast<double>(j) / (n - 1)});
  return out;
}

// The ground points under the model's n x n image grid at each height, with
// the image points they come from.
struct GridGround {
  std::vector<GroundPoint> geo;
  std::vector<ImagePoint> image;
};

GridGround grid_ground(const SensorModel& model, int n, const std::vector<double>& heights) {
  const auto image = grid(model, n);
  std::vector<CartesianPoint> ground;
  GridGround out;
  for (double h : heights)
    for (const ImagePoint& p : image) {
      ground.push_back(model.image_to_ground(p, h));
      out.image.push_back(p);
    }
  out.geo = to_wgs84_geographic(model.crs(), ground);
  return out;
}

}  // namespace

std::string PixelDifferences::summary() const {
  std::ostringstream s;
  s << "max " << max << " px, rms " << rms << " px (col max " << max_col << ", row max " << max_row
    << ", mean col " << mean_col << ", mean row " << mean_row << ", " << count << " points)";
  return s.str();
}

PixelDifferences compare_with_rfm(const SensorModel& model, const RfmModel& rfm, int n,
                                  const std::vector<double>& heights) {
  const GridGround g = grid_ground(model, n, heights);
  const auto& geo = g.geo;
  const auto& expected = g.image;
  Accumulator acc;
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const ImagePoint q = ground_to_image(rfm, geo[i]);
    acc.add(q.col - expected[i].col, q.row - expected[i].row);
  }
  return acc.done();
}

PixelDifferences rigorous_round_trip(const SensorModel& model, int n,
                                     const std::vector<double>& heights) {
  Accumulator acc;
  for (double h : heights)
    for (const ImagePoint& p : grid(model, n)) {
      const ImagePoint q = model.ground_to_image(model.image_to_ground(p, h));
      acc.add(q.col - p.col, q.row - p.row);
    }
  return acc.done();
}

PixelDifferences compare_rfms(const SensorModel& model, const RfmModel& a, const RfmModel& b, int n,
                              const std::vector<double>& heights) {
  Accumulator acc;
  for (const GroundPoint& g : grid_ground(model, n, heights).geo) {
    const ImagePoint p = ground_to_image(a, g), q = ground_to_image(b, g);
    acc.add(p.col - q.col, p.row - q.row);
  }
  return acc.done();
}

TerrainIndependentFit fit_terrain_independent(const SensorModel& model, HeightRange heights) {
  TerrainPointOptions options;
  options.heights = heights;
  TerrainIndependentFit out;
  out.points = make_terrain_independent_points(model, options);
  out.fit = fit_rfm(out.points.control, FitOptions{});
  return out;
}

PixelDifferences terrain_independent_check(const SensorModel& model, HeightRange heights) {
  const TerrainIndependentFit fitted = fit_terrain_independent(model, heights);
  return residuals_at(fitted.fit.model, fitted.points.check);
}

PixelDifferences residuals_at(const RfmModel& rfm, const FitPoints& points) {
  Accumulator acc;
  for (const FitPoint& p : points) {
    const ImagePoint q = ground_to_image(rfm, {p.lon, p.lat, p.height});
    acc.add(q.col - p.col, q.row - p.row);
  }
  return acc.done();
}

}  // namespace rfm::test
