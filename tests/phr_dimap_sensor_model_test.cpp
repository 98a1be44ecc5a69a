// The Pleiades PHR DIMAP v1 physical model (phr_dimap_sensor_model.hpp)
// against the CNES location grid and the vendor RFM of the same scene.
#include "sensors/readers/phr_dimap_sensor_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "formats/dimap_rpc_format.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "sensors/location_grid_model.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

std::string phr(const std::string& name) {
  return test::shared_data("rigorous/shareloc_pleiades/" + name);
}

// Physical model vs vendor RFM (5 heights over the RFM's range) and vs the
// CNES grid, then an RFM fitted to the physical model vs the vendor RFM.
TEST(PhrDimapSensorModel, AgainstVendorRfmAndCnesGrid) {
  const std::string file = phr("PHRDIMAP_P1BP--2018122638935449CP.XML");
  const auto model = read_phr_dimap_sensor_model(file);
  EXPECT_EQ(model->width(), 40000);
  EXPECT_EQ(model->height(), 38248);
  const RfmModel vendor = read_dimap_rpc(file);
  const double o = vendor.norm.height_off, s = vendor.norm.height_scale;
  const std::vector<double> heights{o - s, o - 0.5 * s, o, o + 0.5 * s, o + s};
  const auto d = test::compare_with_rfm(*model, vendor, 21, heights);
  std::printf("PHR physical vs vendor RFM: %s\n", d.summary().c_str());
  EXPECT_LT(d.max, 0.005);  // measured 0.0013 px

  const auto grid = read_location_grid(phr("GRID_P1BP--2018122638935449CP.tif"), 40000, 38248);
  double worst = 0.0;
  for (double h : {-30.0, 586.25, 1202.5})
    for (int j = 0; j <= 10; ++j)
      for (int i = 0; i <= 10; ++i) {
        const ImagePoint p{40000.0 * i / 10, 38248.0 * j / 10};
        const ImagePoint q = model->ground_to_image(grid->image_to_ground(p, h));
        worst = std::max(worst, std::hypot(q.col - p.col, q.row - p.row));
      }
  std::printf("PHR physical vs CNES grid (3 layers): max %.4f px\n", worst);
  EXPECT_LT(worst, 0.01);

  const FitResult fit = test::fit_terrain_independent(*model, {o - s, o + s}).fit;
  const double fitted = test::compare_rfms(*model, fit.model, vendor, 21, heights).max;
  std::printf("RPC fitted to the PHR physical model vs vendor RFM: max %.4f px\n", fitted);
  EXPECT_LT(fitted, 0.01);
}

TEST(PhrDimapSensorModel, SecondSceneAgainstVendorRfm) {
  const std::string file = phr("PHRDIMAP_P1BP--2017030824934340CP.XML");
  const auto model = read_phr_dimap_sensor_model(file);
  const RfmModel vendor = read_dimap_rpc(file);
  const double o = vendor.norm.height_off, s = vendor.norm.height_scale;
  const auto d = test::compare_with_rfm(*model, vendor, 21, {o - s, o, o + s});
  std::printf("PHR 2017030824934340 physical vs vendor RFM: %s\n", d.summary().c_str());
  // Measured 0.012 px max (0.005 rms), in the column at the image edges.
  EXPECT_LT(d.max, 0.02);
  EXPECT_LT(d.rms, 0.01);
  const FitResult fit = test::fit_terrain_independent(*model, {o - s, o + s}).fit;
  const auto own = test::compare_with_rfm(*model, fit.model, 21, {o - s, o, o + s});
  std::printf("PHR 2017030824934340 fitted RPC vs physical: %s\n", own.summary().c_str());
  EXPECT_LT(own.max, 0.01);
}

}  // namespace
}  // namespace rfm
