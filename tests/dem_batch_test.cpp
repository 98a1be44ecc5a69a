// The batch samplers of a whole-read DEM (Dem::sample_pixels, the fast path
// of the warp) against the per-point sampler: the same heights bit for bit,
// NaN or the fallback where the point is outside or on no data, for Float32
// and Float64 rasters and for counts that are no multiple of a SIMD width.
#include <gdal.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "rfm/terrain/dem.hpp"
#include "support/dem_writer.hpp"

namespace rfm {
namespace {

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// A rough surface with a hole, 37 x 23 cells in EPSG:4326; `type` Float32
// or Float64.
std::string write_rough_dem(const std::string& type) {
  const std::string f64 = testing::TempDir() + "dem_batch_f64.tif";
  test::write_dem(
      f64, "EPSG:4326", {10.0, 0.01, 0.0, 46.0, 0.0, -0.01}, 37, 23,
      [](double x, double y) { return 200.0 + 300.0 * std::sin(37.0 * x) * std::cos(53.0 * y); },
      [](int i, int j) { return i >= 5 && i <= 7 && j >= 9 && j <= 10; });
  if (type == "Float64") return f64;
  const std::string out = testing::TempDir() + "dem_batch_" + type + ".tif";
  GDALDatasetH src = GDALOpen(f64.c_str(), GA_ReadOnly);
  const char* args[] = {"-ot", type.c_str(), "-q", nullptr};
  GDALTranslateOptions* o = GDALTranslateOptionsNew(const_cast<char**>(args), nullptr);
  GDALDatasetH dst = GDALTranslate(out.c_str(), src, o, nullptr);
  GDALTranslateOptionsFree(o);
  EXPECT_NE(dst, nullptr);
  if (dst) GDALClose(dst);
  GDALClose(src);
  return out;
}

void expect_batch_equals_points(const std::string& path, const DemOptions& options) {
  const Dem dem(path, options);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-2.0, 40.0), v(-2.0, 26.0);
  std::vector<double> x, y;
  // Edges, centres, half pixels, NaN and random points; 1003 in all.
  const double special[] = {0.0, 0.5, 1.0, 36.5, 37.0, 22.5, 23.0, -0.0, 37.0000001, -1e-12};
  for (double a : special)
    for (double b : special) x.push_back(a), y.push_back(b);
  x.push_back(std::numeric_limits<double>::quiet_NaN()), y.push_back(3.0);
  x.push_back(6.5), y.push_back(10.0);  // in the hole
  while (x.size() < 1003) x.push_back(u(gen)), y.push_back(v(gen));
  std::vector<double> h(x.size());
  dem.sample_pixels(x.size(), x.data(), y.data(), h.data(), nullptr);
  int nan = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const DemSample s = dem.sample_pixel(x[i], y[i]);
    const double want = s.ok() ? s.height : std::numeric_limits<double>::quiet_NaN();
    nan += std::isnan(want);
    if (std::isnan(want))
      EXPECT_TRUE(std::isnan(h[i])) << i << ": " << x[i] << ", " << y[i];
    else
      EXPECT_EQ(bits(h[i]), bits(want)) << i << ": " << x[i] << ", " << y[i] << " " << h[i];
  }
  // The set-up covers both outcomes (none fails with a fallback height).
  if (options.fallback_height) {
    EXPECT_EQ(nan, 0);
  } else {
    EXPECT_GT(nan, 10);
    EXPECT_LT(nan, 900);
  }
}

TEST(DemBatch, Float32HeightsAreTheSingleSamplersBitForBit) {
  expect_batch_equals_points(write_rough_dem("Float32"), {});
}

TEST(DemBatch, Float64HeightsAreTheSingleSamplersBitForBit) {
  expect_batch_equals_points(write_rough_dem("Float64"), {});
}

// Points along lines, as a warp row asks for them: runs of four inside one
// DEM cell (loads instead of gathers) and runs across cell edges, the hole
// and the border; every height the single sampler's bit for bit.
void expect_lines_equal_points(const std::string& path) {
  const Dem dem(path, {});
  std::vector<double> x, y;
  // Horizontal rows (fine and coarse steps), a diagonal, a row along a cell
  // centre line and one on a cell edge.
  for (const double step : {0.003, 0.02, 0.37})
    for (const double row : {0.25, 3.5, 10.2, 22.9})
      for (double c = -0.5; c <= 37.5; c += step) x.push_back(c), y.push_back(row);
  for (double c = -1.0; c <= 38.0; c += 0.011) x.push_back(c), y.push_back(0.6 * c - 0.4);
  for (double c = 0.0; c <= 37.0; c += 0.05) x.push_back(c), y.push_back(5.0);
  std::vector<double> h(x.size());
  dem.sample_pixels(x.size(), x.data(), y.data(), h.data(), nullptr);
  int nan = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const DemSample s = dem.sample_pixel(x[i], y[i]);
    if (!s.ok()) {
      ++nan;
      EXPECT_TRUE(std::isnan(h[i])) << i << ": " << x[i] << ", " << y[i];
    } else {
      EXPECT_EQ(bits(h[i]), bits(s.height)) << i << ": " << x[i] << ", " << y[i] << " " << h[i];
    }
  }
  EXPECT_GT(nan, 100);  // the hole and beyond the border are on the lines
  EXPECT_LT(nan, static_cast<int>(x.size()) / 4);
}

TEST(DemBatch, HeightsAlongLinesAreTheSingleSamplersBitForBit) {
  expect_lines_equal_points(write_rough_dem("Float32"));
  expect_lines_equal_points(write_rough_dem("Float64"));
}

TEST(DemBatch, FallbackHeightFillsOutsideAndNoData) {
  DemOptions o;
  o.fallback_height = 55.0;
  const std::string path = write_rough_dem("Float32");
  expect_batch_equals_points(path, o);
  const Dem dem(path, o);
  const double x[] = {6.5, -1.0, 100.0, 6.5, 3.0}, y[] = {10.0, 3.0, 3.0, 10.0, 3.0};
  double h[5];
  dem.sample_pixels(5, x, y, h, nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(h[i], 55.0) << i;
  EXPECT_NE(h[4], 55.0);
}

}  // namespace
}  // namespace rfm
