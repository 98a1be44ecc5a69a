// The CNES location grid (location_grid_model.hpp) of Pleiades 1B
// P1BP--2018122638935449CP against the vendor RFM of the same scene
// (Global_RFM of the PHRDIMAP file, read by rfm's DIMAP reader): the grid
// model itself, and an RFM fitted to it by the terrain-independent scheme,
// compared inside the RFM's height range (575 +- 85 m).
#include "sensors/location_grid_model.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "formats/dimap_rpc_format.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

std::string phr(const std::string& name) {
  return test::shared_data("rigorous/shareloc_pleiades/" + name);
}

TEST(LocationGridModel, ReadsTheCnesGrid) {
  const auto model = read_location_grid(phr("GRID_P1BP--2018122638935449CP.tif"), 40000, 38248);
  EXPECT_EQ(model->grid().nx, 65);
  EXPECT_EQ(model->grid().ny, 65);
  ASSERT_EQ(model->grid().heights.size(), 9u);
  EXPECT_DOUBLE_EQ(model->grid().heights.front(), -30.0);
  EXPECT_DOUBLE_EQ(model->grid().heights.back(), 4900.0);
  // At a node and a layer height the model returns the node itself.
  const CartesianPoint g = model->image_to_ground({0.5, 0.5}, -30.0);
  const auto geo = to_wgs84_geographic(model->crs(), {g});
  EXPECT_NEAR(geo[0].lon, 2.12007457915303, 1e-11);
  EXPECT_NEAR(geo[0].lat, 31.1128527181534, 1e-11);
  const auto closure = test::rigorous_round_trip(*model, 9, {100.0, 575.0, 1500.0});
  std::printf("grid round trip: %s\n", closure.summary().c_str());
  EXPECT_LT(closure.max, 1e-6);
}

TEST(LocationGridModel, GridAndFittedRpcAgainstVendorRfm) {
  const auto model = read_location_grid(phr("GRID_P1BP--2018122638935449CP.tif"), 40000, 38248);
  const RfmModel vendor = read_dimap_rpc(phr("PHRDIMAP_P1BP--2018122638935449CP.XML"));
  const double o = vendor.norm.height_off, s = vendor.norm.height_scale;
  const std::vector<double> heights{o - s, o - 0.5 * s, o, o + 0.5 * s, o + s};
  const auto grid_vs_vendor = test::compare_with_rfm(*model, vendor, 21, heights);
  std::printf("CNES grid vs vendor RFM: %s\n", grid_vs_vendor.summary().c_str());
  EXPECT_LT(grid_vs_vendor.max, 0.003);  // measured 0.0014 px

  const FitResult fit = test::fit_terrain_independent(*model, {o - s, o + s}).fit;
  const auto fit_vs_grid = test::compare_with_rfm(*model, fit.model, 21, heights);
  std::printf("fitted RPC vs CNES grid: %s\n", fit_vs_grid.summary().c_str());
  // The fitted RPC against the vendor RFM at the same ground points.
  const double worst = test::compare_rfms(*model, fit.model, vendor, 21, heights).max;
  std::printf("fitted RPC vs vendor RFM: max %.4f px\n", worst);
  EXPECT_LT(fit_vs_grid.max, 0.001);  // measured 4e-5 px
  EXPECT_LT(worst, 0.003);            // measured 0.0014 px
}

TEST(LocationGridModel, BadGridsAreErrors) {
  try {
    read_location_grid(phr("MNT_P1BP--2018122638935449CP.tif"));
    ADD_FAILURE() << "a DEM was read as a grid";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MNT_P1BP--2018122638935449CP.tif"), std::string::npos);
  }
  EXPECT_FALSE(is_location_grid(phr("MNT_P1BP--2018122638935449CP.tif")));
  EXPECT_TRUE(is_location_grid(phr("GRID_P1BP--2018122638935449CP.tif")));
}

}  // namespace
}  // namespace rfm
