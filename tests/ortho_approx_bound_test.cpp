// The warp approximation's error bound (RFMApproxTransformer with the
// defaults of rfm ortho: bisection from 256-pixel intervals, terrain mode
// with a DEM) measured against the exact mapping at every output pixel
// centre, on a DEM rough enough that its cell edges bend the mapping.
#include <gdal.h>
#include <gdal_alg.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/gdal/wgs84_wkt.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;

std::string sample(const std::string& name) {
  return std::string(RFM_SOURCE_DIR) + "/samples/ortho/" + name;
}

// The sample scene's output grid (EPSG:4326), 750 x 350 pixels of 2e-5 deg.
constexpr std::array<double, 6> kGt = {6.9925, 2e-5, 0.0, 45.0035, 0.0, -2e-5};
constexpr int kW = 750, kH = 350;

// The sample DEM's grid (112 x 84 cells of about 12 output pixels) with
// pseudo-random heights 500 +- 60 m: every cell edge is a kink.
std::string write_rough_dem(const std::string& path) {
  const int nx = 112, ny = 84;
  std::vector<float> h(static_cast<std::size_t>(nx) * ny);
  std::uint32_t state = 12345;
  for (float& v : h) {
    state = state * 1664525u + 1013904223u;
    v = 440.0f + 120.0f * static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
  }
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  double gt[6] = {6.986, 0.00025, 0, 45.0075, 0, -0.00018};
  GDALSetGeoTransform(ds, gt);
  GDALSetProjection(ds, gdal::wgs84_wkt().c_str());
  const CPLErr err = GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, nx, ny, h.data(), nx,
                                  ny, GDT_Float32, 0, 0);
  GDALClose(ds);
  return err == CE_None ? path : std::string();
}

// Largest |approx - exact| (source pixels) over every output pixel centre,
// rows of the full width as GDAL's warp kernel asks for them; also counts
// the points where only one of the two succeeds.
struct Deviation {
  double worst = 0.0;
  std::size_t compared = 0, disagreeing = 0;
};

Deviation deviation(const RfmTransformer& t, double max_error, bool terrain) {
  const std::string wkt = gdal::wgs84_wkt();
  GDALTransformerFunc fe = nullptr, fa = nullptr;
  void* exact = create_ortho_transformer(t, wkt, kGt, 0.0, 256, &fe);
  void* approx = create_ortho_transformer(t, wkt, kGt, max_error, 256, &fa, terrain);
  Deviation d;
  std::vector<double> ex(kW), ey(kW), ez(kW), ax(kW), ay(kW), az(kW);
  std::vector<int> es(kW), as(kW);
  for (int row = 0; row < kH; ++row) {
    for (int c = 0; c < kW; ++c) {
      ex[c] = ax[c] = c + 0.5;
      ey[c] = ay[c] = row + 0.5;
      ez[c] = az[c] = 0.0;
    }
    fe(exact, TRUE, kW, ex.data(), ey.data(), ez.data(), es.data());
    fa(approx, TRUE, kW, ax.data(), ay.data(), az.data(), as.data());
    for (int c = 0; c < kW; ++c) {
      if (es[c] != as[c]) ++d.disagreeing;
      if (!es[c] || !as[c]) continue;
      ++d.compared;
      d.worst = std::max(d.worst, std::hypot(ax[c] - ex[c], ay[c] - ey[c]));
    }
  }
  GDALDestroyTransformer(exact);
  GDALDestroyTransformer(approx);
  return d;
}

TEST(OrthoApproximation, ErrorBoundHoldsOnARoughDem) {
  GDALAllRegister();
  test::TempDir dir;
  const std::string dem = write_rough_dem(dir.file("rough_dem.tif"));
  ASSERT_FALSE(dem.empty());
  RfmTransformerOptions o;
  o.heights.dem_path = dem;
  const RfmTransformer t(read_model(sample("ortho_image.tif")), o);
  for (const double et : {0.01, 0.05, 0.25}) {
    const Deviation d = deviation(t, et, true);
    std::printf("terrain mode, -et %g: max |approx - exact| %.3g px over %zu pixels\n", et, d.worst,
                d.compared);
    EXPECT_EQ(d.disagreeing, 0u) << et;
    EXPECT_GT(d.compared, static_cast<std::size_t>(kW * kH * 9 / 10)) << et;
    EXPECT_LE(d.worst, et) << "the bound must hold at every pixel, -et " << et;
    EXPECT_GT(d.worst, 0.0) << "it did approximate, -et " << et;
  }
  // Interpolating the image position itself from the same 256-pixel
  // intervals: the midpoint checks miss the kinks between them (why the
  // terrain mode is the default with a DEM).
  const Deviation linear = deviation(t, 0.01, false);
  std::printf("image position interpolated, -et 0.01: max |approx - exact| %.3g px\n",
              linear.worst);
  EXPECT_GT(linear.worst, 0.01);
}

TEST(OrthoApproximation, ErrorBoundHoldsAtAConstantHeight) {
  GDALAllRegister();
  RfmTransformerOptions o;
  o.heights.constant = 500.0;
  const RfmTransformer t(read_model(sample("ortho_image.tif")), o);
  for (const double et : {0.001, 0.01, 0.25}) {
    const Deviation d = deviation(t, et, false);
    std::printf("constant height, -et %g: max |approx - exact| %.3g px\n", et, d.worst);
    EXPECT_EQ(d.disagreeing, 0u) << et;
    EXPECT_LE(d.worst, et) << et;
    EXPECT_GT(d.worst, 0.0) << et;
  }
}

}  // namespace
