// The SPOT 5 physical model (spot_dimap_sensor_model.hpp) on COSI-Corr's
// SPOT5 METADATA.DIM (non-commercial licence: gunzipped into a temporary
// directory at test time, never copied into the repository): the corner tie
// points the vendor computed at h = 0, the closure ground -> image ->
// ground, and an RFM fitted by the paper's terrain-independent scheme at its
// check points.
#include "sensors/readers/spot_dimap_sensor_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "support/cli_runner.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

std::string spot5_dim(const test::TempDir& dir) {
  const std::string out = dir.file("METADATA.DIM");
  const std::string cmd = "gunzip -c '" +
                          test::shared_data("rigorous/cosicorr_noncommercial/SPOT5.DIM.gz") +
                          "' > '" + out + "'";
  EXPECT_EQ(test::run_command(cmd), 0);
  return out;
}

TEST(Spot5DimapSensorModel, CornersClosureAndFit) {
  test::TempDir dir;
  const auto model = read_spot5_dimap_sensor_model(spot5_dim(dir));
  EXPECT_EQ(model->width(), 12000);
  // The vendor's corner tie points (DATA_X, DATA_Y 1-based pixel centres,
  // lon/lat at h = 0, 6 decimals).
  struct Tie {
    double x, y, lon, lat;
  };
  const Tie ties[] = {{1, 1, 87.635007, 50.288170},
                      {12000, 1, 88.442811, 50.136724},
                      {12000, 12000, 88.204259, 49.618675},
                      {1, 12000, 87.404693, 49.768995}};
  for (const Tie& t : ties) {
    const CartesianPoint g = model->image_to_ground({t.x - 0.5, t.y - 0.5}, 0.0);
    const auto geo = to_wgs84_geographic(model->crs(), {g});
    const double de = (geo[0].lon - t.lon) * 111320.0 * std::cos(t.lat * M_PI / 180.0);
    const double dn = (geo[0].lat - t.lat) * 110540.0;
    std::printf("SPOT5 tie (%g, %g): %.2f m east, %.2f m north\n", t.x, t.y, de, dn);
    // 6 decimals of a degree are ~0.1 m; measured <= 0.5 m (0.1 px).
    EXPECT_LT(std::hypot(de, dn), 1.0);
  }
  // Ground -> image -> ground closes (metres) and image -> ground -> image.
  double worst_m = 0.0;
  for (double h : {500.0, 2000.0, 3500.0})
    for (int j = 0; j <= 6; ++j)
      for (int i = 0; i <= 6; ++i) {
        const CartesianPoint g = model->image_to_ground({2000.0 * i, 2000.0 * j}, h);
        const CartesianPoint back = model->image_to_ground(model->ground_to_image(g), h);
        worst_m =
            std::max(worst_m, std::hypot(std::hypot(back.x - g.x, back.y - g.y), back.z - g.z));
      }
  std::printf("SPOT5 ground -> image -> ground: max %.2e m\n", worst_m);
  EXPECT_LT(worst_m, 1e-5);
  const auto closure = test::rigorous_round_trip(*model, 7, {500.0, 3500.0});
  EXPECT_LT(closure.max, 1e-6);

  // The paper's scheme: 10 x 10 x 5 control points over 500..3500 m, check
  // points on the 18 x 18 grid between them at the middle heights.
  const test::PixelDifferences check = test::terrain_independent_check(*model, {500.0, 3500.0});
  std::printf("SPOT5 fitted RPC at %zu check points: max %.2e px, rms %.2e px\n", check.count,
              check.max, check.rms);
  // Measured max 0.149 px, rms 0.073 px: see WhatTheCubicCannotFollow.
  EXPECT_LT(check.max, 0.2);
  EXPECT_LT(check.rms, 0.1);
}

// Where the fit's check-point error comes from: with the attitude frozen at
// its middle sample the row error drops from 0.12 to ~0.02 px; with the
// look-angle table also replaced by a straight array it vanishes. The
// attitude wobble over the 9 s scene and the detector layout of the HRG are
// beyond a cubic RFM.
TEST(Spot5DimapSensorModel, WhatTheCubicCannotFollow) {
  test::TempDir dir;
  const auto data = parse_spot5_dimap_sensor_data(read_text_file(spot5_dim(dir)), "SPOT5");
  double col_max[3] = {0, 0, 0}, row_max[3] = {0, 0, 0};
  for (int v = 0; v < 3; ++v) {
    OrbitalPushbroomData d = data;
    if (v >= 1)
      for (auto& a : d.attitude)
        a.body_to_ecef = data.attitude[data.attitude.size() / 2].body_to_ecef;
    if (v == 2) {
      const CartesianPoint f = d.look_directions.front(), l = d.look_directions.back();
      const double n = static_cast<double>(d.look_directions.size() - 1);
      for (std::size_t i = 0; i < d.look_directions.size(); ++i) {
        const double t = static_cast<double>(i) / n;
        d.look_directions[i] = {f.x + t * (l.x - f.x), f.y + t * (l.y - f.y),
                                f.z + t * (l.z - f.z)};
      }
    }
    const OrbitalPushbroom model(d);
    const auto fitted = test::fit_terrain_independent(model, {500.0, 3500.0});
    for (const FitPoint& p : fitted.points.check) {
      const ImagePoint q = ground_to_image(fitted.fit.model, {p.lon, p.lat, p.height});
      col_max[v] = std::max(col_max[v], std::abs(q.col - p.col));
      row_max[v] = std::max(row_max[v], std::abs(q.row - p.row));
    }
    std::printf("SPOT5 %s: check col max %.3f px, row max %.3f px\n",
                v == 0   ? "as read"
                : v == 1 ? "frozen attitude"
                         : "frozen attitude, straight array",
                col_max[v], row_max[v]);
  }
  EXPECT_GT(row_max[0], 0.08);
  EXPECT_LT(row_max[1], 0.03);
  EXPECT_LT(col_max[2], 0.001);
  EXPECT_LT(row_max[2], 0.001);
}

}  // namespace
}  // namespace rfm
