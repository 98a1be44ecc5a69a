// The DIMAP v2 physical model (dimap_v2_sensor_model.hpp) on COSI-Corr's
// SPOT 6 DIM (non-commercial licence, read in place): the Dataset_Extent
// corners and centre, closure, and an RFM fitted by the paper's scheme.
#include "sensors/readers/dimap_v2_sensor_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

const std::string kSpot6 = test::shared_data("rigorous/cosicorr_noncommercial/SPOT6.XML");

// The Dataset_Extent vertices (9 decimals) lie at one reference height,
// which the test finds (golden section on the summed squared distance);
// there every vertex must be reproduced.
TEST(DimapV2SensorModel, Spot6ExtentClosureAndFit) {
  const auto model = read_dimap_v2_sensor_model(kSpot6);
  EXPECT_EQ(model->width(), 25669);
  EXPECT_EQ(model->height(), 25533);
  struct Vertex {
    double col, row, lon, lat;
  };
  const Vertex v[] = {{1, 1, -117.758564033, 35.9124407029},
                      {25669, 1, -117.299573651, 35.9133610563},
                      {25669, 25533, -117.299175652, 35.5484679604},
                      {1, 25533, -117.758686785, 35.5476233414},
                      {12835, 12767, -117.530464385, 35.7306704483}};
  auto distances = [&](double h, double* worst) {
    double sum = 0.0;
    *worst = 0.0;
    for (const Vertex& x : v) {
      const auto geo = to_wgs84_geographic(model->crs(),
                                           {model->image_to_ground({x.col - 0.5, x.row - 0.5}, h)});
      const double de = (geo[0].lon - x.lon) * 111320.0 * std::cos(x.lat * M_PI / 180.0);
      const double dn = (geo[0].lat - x.lat) * 110900.0;
      sum += de * de + dn * dn;
      *worst = std::max(*worst, std::hypot(de, dn));
    }
    return sum;
  };
  double a = 0.0, b = 2000.0, worst = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double m1 = a + (b - a) * 0.382, m2 = a + (b - a) * 0.618;
    if (distances(m1, &worst) < distances(m2, &worst))
      b = m2;
    else
      a = m1;
  }
  const double h = 0.5 * (a + b);
  distances(h, &worst);
  std::printf("SPOT6 extent vertices at h = %.2f m: max %.3f m\n", h, worst);
  EXPECT_LT(worst, 0.3);  // measured 0.02 m; 1.5-6 m with the wrong conventions

  const auto closure = test::rigorous_round_trip(*model, 7, {0.0, 836.0, 3000.0});
  EXPECT_LT(closure.max, 1e-6);

  const test::PixelDifferences check = test::terrain_independent_check(*model, {0.0, 2000.0});
  std::printf("SPOT6 fitted RPC at %zu check points: max %.2e px, rms %.2e px\n", check.count,
              check.max, check.rms);
  EXPECT_LT(check.max, 0.05);
}

}  // namespace
}  // namespace rfm
