// DEM sampling (EPSG:4326 and UTM, bilinear and cubic, nodata, outside,
// vertical datums) and line-of-sight intersection: closed-form planes and
// slopes, the first surface from above, failures, and GDAL's RPC transformer
// with RPC_DEM as the oracle.
#include "rfm/terrain/dem.hpp"

#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/terrain/dem_intersection.hpp"
#include "rfm/util/error.hpp"
#include "support/affine_rfm.hpp"
#include "support/dem_writer.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::HeightFn;
using test::write_dem;

// WGS84 lon/lat -> UTM 55S through GDAL's OGRCoordinateTransformation (a path
// independent of the Dem class, which calls PROJ directly).
void to_utm55s(double lon, double lat, double& e, double& n) {
  OGRSpatialReferenceH src = OSRNewSpatialReference(nullptr), dst = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(src, 4326);
  OSRImportFromEPSG(dst, 32755);
  OSRSetAxisMappingStrategy(src, OAMS_TRADITIONAL_GIS_ORDER);
  OSRSetAxisMappingStrategy(dst, OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformationH ct = OCTNewCoordinateTransformation(src, dst);
  double x = lon, y = lat;
  ASSERT_TRUE(OCTTransform(ct, 1, &x, &y, nullptr));
  e = x;
  n = y;
  OCTDestroyCoordinateTransformation(ct);
  OSRDestroySpatialReference(src);
  OSRDestroySpatialReference(dst);
}

// A plane in lon/lat around the byte_rpc.tif scene (Hobart).
double plane_ll(double lon, double lat) {
  return 100.0 + 1000.0 * (lon - 147.1) + 500.0 * (lat + 43.0);
}
const std::array<double, 6> kGtLL = {147.1, 0.002, 0.0, -42.7, 0.0, -0.002};  // 150 x 150

// A slope in UTM 55S.
double slope_utm(double e, double n) {
  return 300.0 + 0.02 * (e - 521000.0) - 0.01 * (n - 5254600.0);
}
const std::array<double, 6> kGtUtm = {500000.0, 100.0, 0.0, 5272000.0, 0.0, -100.0};  // 400 x 350

TEST(Dem, BilinearAndCubicReproduceAPlaneInLonLat) {
  test::TempDir dir;
  const std::string path = dir.file("plane.tif");
  write_dem(path, "EPSG:4326", kGtLL, 150, 150, plane_ll);
  const Dem bilinear(path);
  DemOptions cubic_options;
  cubic_options.interpolation = DemInterpolation::Cubic;
  const Dem cubic(path, cubic_options);
  EXPECT_FALSE(bilinear.converts_vertical());
  EXPECT_EQ(bilinear.width(), 150);
  for (double lon : {147.1003, 147.2, 147.31234, 147.3999})
    for (double lat : {-42.7002, -42.8, -42.87654, -42.999}) {
      const DemSample b = bilinear.sample(lon, lat), c = cubic.sample(lon, lat);
      ASSERT_EQ(b.status, DemStatus::Ok);
      ASSERT_EQ(c.status, DemStatus::Ok);
      // The outer half pixel holds the edge value (bilinear); elsewhere exact.
      const bool interior = lon > 147.101 && lon < 147.399 && lat < -42.701 && lat > -42.999;
      if (interior) {
        EXPECT_NEAR(b.height, plane_ll(lon, lat), 1e-9) << lon << " " << lat;
      }
      EXPECT_NEAR(c.height, plane_ll(lon, lat), 1e-9) << lon << " " << lat;
    }
  EXPECT_NEAR(bilinear.min_height(), plane_ll(147.101, -42.999), 1e-9);
  EXPECT_NEAR(bilinear.max_height(), plane_ll(147.399, -42.701), 1e-9);
}

TEST(Dem, CubicDiffersFromBilinearOnACurvedSurface) {
  test::TempDir dir;
  const std::string path = dir.file("bowl.tif");
  auto bowl = [](double lon, double lat) {
    const double dx = (lon - 147.25) * 1000.0, dy = (lat + 42.85) * 1000.0;
    return 100.0 + 0.01 * (dx * dx + dy * dy);
  };
  write_dem(path, "EPSG:4326", kGtLL, 150, 150, bowl);
  DemOptions cubic_options;
  cubic_options.interpolation = DemInterpolation::Cubic;
  const Dem bilinear(path), cubic(path, cubic_options);
  // Keys' cubic reproduces quadratics exactly; bilinear overestimates a convex
  // surface between the samples.
  const double lon = 147.2011, lat = -42.8013;
  EXPECT_NEAR(cubic.sample(lon, lat).height, bowl(lon, lat), 1e-7);
  EXPECT_GT(bilinear.sample(lon, lat).height, bowl(lon, lat) + 1e-3);
}

TEST(Dem, UtmSlopeThroughProj) {
  test::TempDir dir;
  const std::string path = dir.file("utm.tif");
  write_dem(path, "EPSG:32755", kGtUtm, 400, 350, slope_utm);
  const Dem dem(path);
  for (double lon : {147.05, 147.2588, 147.4})
    for (double lat : {-42.95, -42.8607, -42.75}) {
      double e = 0, n = 0;
      to_utm55s(lon, lat, e, n);
      const DemSample s = dem.sample(lon, lat);
      ASSERT_EQ(s.status, DemStatus::Ok);
      EXPECT_NEAR(s.height, slope_utm(e, n), 1e-6);
      double x = 0, y = 0;
      ASSERT_TRUE(dem.to_pixel(lon, lat, x, y));
      EXPECT_NEAR(x, (e - 500000.0) / 100.0, 1e-6);
      EXPECT_NEAR(y, (5272000.0 - n) / 100.0, 1e-6);
    }
  // A clone gives the same numbers.
  const auto other = dem.clone();
  EXPECT_EQ(other->sample(147.2, -42.8).height, dem.sample(147.2, -42.8).height);
}

TEST(Dem, ConcurrentSamplingOnOneDemAndOnClones) {
  // The documented guarantee: const calls from several threads at once.
  test::TempDir dir;
  const std::string path = dir.file("utm_mt.tif");
  write_dem(path, "EPSG:32755", kGtUtm, 400, 350, slope_utm);
  const Dem dem(path);
  const auto clone = dem.clone();
  std::vector<double> lon, lat;
  for (int i = 0; i < 2000; ++i) {
    lon.push_back(147.05 + 0.35 * (i % 97) / 97.0);
    lat.push_back(-42.95 + 0.2 * (i % 89) / 89.0);
  }
  std::vector<double> expected(lon.size());
  dem.sample(lon.size(), lon.data(), lat.data(), expected.data(), nullptr);
  std::vector<double> a(lon.size()), b(lon.size()), c(lon.size());
  std::thread t1([&] { dem.sample(lon.size(), lon.data(), lat.data(), a.data(), nullptr); });
  std::thread t2([&] { dem.sample(lon.size(), lon.data(), lat.data(), b.data(), nullptr); });
  std::thread t3([&] { clone->sample(lon.size(), lon.data(), lat.data(), c.data(), nullptr); });
  t1.join();
  t2.join();
  t3.join();
  EXPECT_EQ(a, expected);
  EXPECT_EQ(b, expected);
  EXPECT_EQ(c, expected);
  EXPECT_FALSE(std::isnan(expected[0]));
}

TEST(Dem, NoDataAndOutsideFailOrFallBack) {
  test::TempDir dir;
  const std::string path = dir.file("holes.tif");
  // A hole of 10 x 10 pixels around (147.2, -42.8).
  write_dem(path, "EPSG:4326", kGtLL, 150, 150, plane_ll,
            [](int i, int j) { return i >= 45 && i < 55 && j >= 45 && j < 55; });
  const Dem dem(path);
  EXPECT_EQ(dem.sample(147.2, -42.8).status, DemStatus::NoData);
  EXPECT_TRUE(std::isnan(dem.sample(147.2, -42.8).height));
  EXPECT_EQ(dem.sample(146.0, -42.8).status, DemStatus::Outside);
  EXPECT_EQ(dem.sample(147.3, -42.8).status, DemStatus::Ok);
  // The hole's nodata value does not pollute the bounds.
  EXPECT_GT(dem.min_height(), 0.0);

  DemOptions fallback;
  fallback.fallback_height = 42.5;
  const Dem with_fallback(path, fallback);
  const DemSample a = with_fallback.sample(147.2, -42.8), b = with_fallback.sample(146.0, -42.8);
  EXPECT_EQ(a.status, DemStatus::Fallback);
  EXPECT_EQ(a.height, 42.5);
  EXPECT_EQ(b.status, DemStatus::Fallback);
  EXPECT_EQ(b.height, 42.5);
  EXPECT_NEAR(with_fallback.sample(147.3, -42.8).height, plane_ll(147.3, -42.8), 1e-9);

  std::vector<double> lon = {147.2, 146.0, 147.3}, lat = {-42.8, -42.8, -42.8}, h(3);
  std::vector<DemStatus> st(3);
  dem.sample(3, lon.data(), lat.data(), h.data(), st.data());
  EXPECT_EQ(st[0], DemStatus::NoData);
  EXPECT_EQ(st[1], DemStatus::Outside);
  EXPECT_EQ(st[2], DemStatus::Ok);
  EXPECT_NEAR(h[2], plane_ll(147.3, -42.8), 1e-9);
}

// Dems of one file alive at once share its heights; a file rewritten in
// between, another nodata value or another band is read again.
TEST(Dem, OpenDemsOfOneFileShareItsHeightsUntilItChanges) {
  test::TempDir dir;
  const std::string path = dir.file("shared.tif");
  write_dem(path, "EPSG:4326", kGtLL, 150, 150, plane_ll);
  const Dem first(path);
  const double h0 = first.sample(147.3, -42.8).height;
  EXPECT_NEAR(h0, plane_ll(147.3, -42.8), 1e-9);
  const Dem second(path);
  EXPECT_EQ(second.sample(147.3, -42.8).height, h0);
  EXPECT_EQ(second.min_height(), first.min_height());
  // The nodata value of the plane at that cell: a hole for this Dem only.
  DemOptions o;
  o.nodata = 0.0;
  write_dem(path, "EPSG:4326", kGtLL, 150, 150, [](double, double) { return 0.0; });
  const Dem rewritten(path);
  EXPECT_EQ(rewritten.sample(147.3, -42.8).height, 0.0);
  const Dem holes(path, o);
  EXPECT_EQ(holes.sample(147.3, -42.8).status, DemStatus::NoData);
  EXPECT_EQ(rewritten.sample(147.3, -42.8).status, DemStatus::Ok);
  // The Dems opened before keep what they read.
  EXPECT_EQ(first.sample(147.3, -42.8).height, h0);
}

TEST(Dem, Egm96HeightsBecomeEllipsoidal) {
  // Debian's PROJ ships egm96_15.gtx: EGM96 at 10E 45N is +39.049 m (cs2cs).
  test::TempDir dir;
  const std::string compound = dir.file("egm96.tif"), plain = dir.file("plain.tif");
  const std::array<double, 6> gt = {9.5, 0.01, 0.0, 45.5, 0.0, -0.01};
  write_dem(compound, "EPSG:4326+5773", gt, 100, 100, [](double, double) { return 100.0; });
  write_dem(plain, "EPSG:4326", gt, 100, 100, [](double, double) { return 100.0; });
  const Dem dem(compound);
  EXPECT_TRUE(dem.converts_vertical());
  EXPECT_NEAR(dem.sample(10.0, 45.0).height, 139.049, 2e-3);
  EXPECT_LT(dem.min_height(), 139.0);
  EXPECT_GT(dem.max_height(), 139.1);
  // The same heights declared EGM96 by option.
  DemOptions declared;
  declared.vertical_crs = "EPSG:5773";
  EXPECT_NEAR(Dem(plain, declared).sample(10.0, 45.0).height, 139.049, 2e-3);
  // The user asserts ellipsoidal heights: no conversion.
  DemOptions asserted;
  asserted.assume_ellipsoidal = true;
  EXPECT_EQ(Dem(compound, asserted).sample(10.0, 45.0).height, 100.0);
  EXPECT_EQ(Dem(plain).sample(10.0, 45.0).height, 100.0);
}

TEST(Dem, MissingGeoidGridIsAClearError) {
  // EGM2008's grid (us_nga_egm08_25.tif) is not installed and the network is
  // off: PROJ would fall back to a "ballpark" zero geoid; we refuse.
  test::TempDir dir;
  const std::string path = dir.file("egm08.tif");
  write_dem(path, "EPSG:4326+3855", {9.5, 0.01, 0.0, 45.5, 0.0, -0.01}, 100, 100,
            [](double, double) { return 100.0; });
  try {
    const Dem dem(path);
    FAIL() << "expected rfm::Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("us_nga_egm08_25"), std::string::npos) << what;
    EXPECT_NE(what.find("proj-data"), std::string::npos) << what;
    EXPECT_NE(what.find("assume_ellipsoidal"), std::string::npos) << what;
  }
  DemOptions asserted;
  asserted.assume_ellipsoidal = true;
  EXPECT_EQ(Dem(path, asserted).sample(10.0, 45.0).height, 100.0);
  DemOptions bad;
  bad.vertical_crs = "EPSG:4326";
  try {
    const Dem dem(dir.file("egm08.tif"), bad);
    FAIL() << "expected rfm::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a vertical CRS"), std::string::npos) << e.what();
  }
  try {
    const Dem dem(dir.file("missing.tif"));
    FAIL() << "expected rfm::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.tif"), std::string::npos) << e.what();
  }
}

// col = 100 + 50 (L + k H) + 0.5, row = 200 - 80 P + 0.5 with lon_off 7,
// lat_off 45, height 500 +- 300: the line of sight tilts in longitude.
RfmModel oblique_model(double k) {
  RfmModel m = test::affine_rfm();
  m.samp_num[3] = k;
  return m;
}
const std::array<double, 6> kGtModel = {6.7, 0.001, 0.0, 45.15, 0.0, -0.001};  // 600 x 300

TEST(DemIntersection, ClosedFormSlope) {
  // DEM h = 400 + 2000 (lon - 7): with L = (lon - 7)/0.2, H = (h - 500)/300 and
  // u = L + 0.5 H this is linear: u = L + 0.5 (400 + 400 L - 500)/300.
  test::TempDir dir;
  const std::string path = dir.file("slope.tif");
  write_dem(path, "EPSG:4326", kGtModel, 600, 300,
            [](double lon, double) { return 400.0 + 2000.0 * (lon - 7.0); });
  const RfmModel m = oblique_model(0.5);
  const ImageToGround inv(m);
  const Dem dem(path);
  const DemIntersector isect(inv, dem);
  for (double col : {80.0, 100.5, 117.25})
    for (double row : {195.0, 204.5}) {
      const double u = (col - 100.5) / 50.0, v = (row - 200.5) / 80.0;
      const double l = (u + 0.5 * 100.0 / 300.0) / (1.0 + 0.5 * 400.0 / 300.0);
      const double lon = 7.0 + 0.2 * l, lat = 45.0 - 0.1 * v;
      const IntersectionResult r = isect.intersect({col, row});
      ASSERT_TRUE(r.ok()) << to_string(r.status);
      // 1e-6 m of height moves the point by 3e-10 deg along this oblique line.
      EXPECT_NEAR(r.ground.lon, lon, 1e-9);
      EXPECT_NEAR(r.ground.lat, lat, 1e-11);
      EXPECT_NEAR(r.ground.height, 400.0 + 2000.0 * (lon - 7.0), 1e-6);
      EXPECT_LE(std::fabs(r.height_error_m), 1e-6);
      EXPECT_LE(r.residual_px, 1e-9);
    }
}

TEST(DemIntersection, ClosedFormFlatUtm) {
  // A flat 450 m DEM in UTM 32N under the oblique model: the intersection is
  // the inverse at 450 m, L = u - 0.5 H with H = -50/300.
  test::TempDir dir;
  const std::string path = dir.file("flat_utm.tif");
  write_dem(path, "EPSG:32632", {320000.0, 100.0, 0.0, 5004000.0, 0.0, -100.0}, 450, 380,
            [](double, double) { return 450.0; });
  const RfmModel m = oblique_model(0.5);
  const ImageToGround inv(m);
  const Dem dem(path);
  const DemIntersector isect(inv, dem);
  for (double col : {85.0, 100.5, 121.0})
    for (double row : {190.0, 210.5}) {
      const double u = (col - 100.5) / 50.0, v = (row - 200.5) / 80.0;
      const IntersectionResult r = isect.intersect({col, row});
      ASSERT_TRUE(r.ok()) << to_string(r.status);
      EXPECT_NEAR(r.ground.lon, 7.0 + 0.2 * (u - 0.5 * (-50.0 / 300.0)), 1e-11);
      EXPECT_NEAR(r.ground.lat, 45.0 - 0.1 * v, 1e-11);
      EXPECT_NEAR(r.ground.height, 450.0, 1e-6);
    }
}

TEST(DemIntersection, FirstSurfaceFromAbove) {
  // A plateau at 800 m west of lon 7.0, a plain at 200 m east of it. As the
  // line of sight descends it moves east (k = 0.5): one that reaches 800 m
  // over the plateau dives under it, comes out of the cliff and meets the
  // plain again at 200 m; the visible surface is the plateau.
  test::TempDir dir;
  const std::string path = dir.file("cliff.tif");
  write_dem(path, "EPSG:4326", kGtModel, 600, 300,
            [](double lon, double) { return lon < 7.0 ? 800.0 : 200.0; });
  const RfmModel m = oblique_model(0.5);
  const ImageToGround inv(m);
  const Dem dem(path);
  const DemIntersector isect(inv, dem);
  // At 800 m (H = 1): L = u - 0.5; col 95.5 -> u = -0.1, L = -0.6 (plateau).
  const IntersectionResult top = isect.intersect({95.5, 200.5});
  ASSERT_TRUE(top.ok()) << to_string(top.status);
  EXPECT_NEAR(top.ground.height, 800.0, 1e-6);
  EXPECT_NEAR(top.ground.lon, 7.0 + 0.2 * -0.6, 1e-11);
  // And at 200 m (H = -1) it would be at L = u + 0.5 = 0.4, on the plain: a
  // later crossing, not the one we want. Check it is real with a user range.
  IntersectionOptions below;
  below.max_height = 500.0;
  const IntersectionResult under = DemIntersector(inv, dem, below).intersect({95.5, 200.5});
  ASSERT_TRUE(under.ok()) << to_string(under.status);
  EXPECT_NEAR(under.ground.height, 200.0, 1e-6);
  EXPECT_NEAR(under.ground.lon, 7.0 + 0.2 * 0.4, 1e-11);
  // col 140.5 -> u = 0.8: at 800 m L = 0.3 (over the plain): only the plain.
  const IntersectionResult plain = isect.intersect({140.5, 200.5});
  ASSERT_TRUE(plain.ok());
  EXPECT_NEAR(plain.ground.height, 200.0, 1e-6);
  EXPECT_NEAR(plain.ground.lon, 7.0 + 0.2 * 1.3, 1e-11);
}

TEST(DemIntersection, MissNoDataAndFallback) {
  test::TempDir dir;
  const std::string path = dir.file("holes.tif");
  // No data west of lon 6.9.
  write_dem(
      path, "EPSG:4326", kGtModel, 600, 300, [](double, double) { return 500.0; },
      [](int i, int) { return i < 200; });
  const RfmModel m = oblique_model(0.5);
  const ImageToGround inv(m);
  const Dem dem(path);
  const DemIntersector isect(inv, dem);
  // lon 6 is far west of the DEM: outside.
  const IntersectionResult out = isect.intersect({100.5 + 50.0 * -5.0, 200.5});
  EXPECT_EQ(out.status, IntersectionStatus::Outside) << to_string(out.status);
  EXPECT_TRUE(std::isnan(out.ground.lon));
  // lon 6.8 at 500 m (L = -1): in the hole.
  const IntersectionResult hole = isect.intersect({100.5 - 50.0, 200.5});
  EXPECT_EQ(hole.status, IntersectionStatus::NoData) << to_string(hole.status);
  // A flat 500 m where there is data: exact.
  const IntersectionResult ok = isect.intersect({100.5 + 25.0, 200.5});
  ASSERT_TRUE(ok.ok());
  EXPECT_NEAR(ok.ground.lon, 7.1, 1e-11);
  EXPECT_NEAR(ok.ground.height, 500.0, 1e-6);
  EXPECT_EQ(isect.intersect({NAN, 1.0}).status, IntersectionStatus::InvalidInput);

  DemOptions fallback;
  fallback.fallback_height = 350.0;
  const Dem dem_fb(path, fallback);
  const IntersectionResult fb = DemIntersector(inv, dem_fb).intersect({100.5 - 50.0, 200.5});
  ASSERT_TRUE(fb.ok()) << to_string(fb.status);
  EXPECT_NEAR(fb.ground.height, 350.0, 1e-6);
  // At 350 m, H = -0.5: L = u + 0.25 = -1 + 0.25.
  EXPECT_NEAR(fb.ground.lon, 7.0 + 0.2 * -0.75, 1e-11);

  std::vector<double> col = {100.5 + 25.0, 100.5 - 50.0}, row = {200.5, 200.5}, lon(2), lat(2),
                      h(2);
  std::vector<IntersectionStatus> st(2);
  isect.intersect(2, col.data(), row.data(), lon.data(), lat.data(), h.data(), st.data());
  EXPECT_EQ(st[0], IntersectionStatus::Converged);
  EXPECT_NEAR(lon[0], 7.1, 1e-11);
  EXPECT_EQ(st[1], IntersectionStatus::NoData);
  EXPECT_TRUE(std::isnan(h[1]));
}

// GDAL's RPC transformer with RPC_DEM, on a real RPC and DEMs in EPSG:4326
// and UTM: where it converges, ours agrees within what it reached.
void compare_with_gdal(const std::string& dem_path) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  const RfmModel m = model_from_rpc_metadata(kv, "byte_rpc.tif");
  const ImageToGround inv(m);
  const Dem dem(dem_path);
  const DemIntersector isect(inv, dem);
  const test::GdalRpcOracle gdal(
      kv, {"RPC_DEM=" + dem_path, "RPC_PIXEL_ERROR_THRESHOLD=1e-9", "RPC_MAX_ITERATIONS=100"});
  int compared = 0;
  double worst_diff = 0.0, worst_gdal = 0.0;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j) {
      const ImagePoint p{m.norm.samp_off + m.norm.samp_scale * (-0.6 + 0.2 * i),
                         m.norm.line_off + m.norm.line_scale * (-0.6 + 0.2 * j)};
      const IntersectionResult ours = isect.intersect(p);
      ASSERT_TRUE(ours.ok()) << to_string(ours.status) << " at " << p.col << " " << p.row;
      EXPECT_LE(ours.residual_px, std::max(1e-9, degree_rounding_limit_px(m, ours.ground)));
      EXPECT_LE(std::fabs(ours.height_error_m), 1e-6);
      GroundPoint g;
      if (!gdal.image_to_ground(p, 0.0, g)) continue;
      // GDAL's answer, judged by the forward model at the DEM's height there.
      const DemSample s = dem.sample(g.lon, g.lat);
      ASSERT_TRUE(s.ok());
      const ImagePoint gp = ground_to_image(m, {g.lon, g.lat, s.height});
      const double gdal_px = std::hypot(gp.col - p.col, gp.row - p.row);
      // The two ground points, in pixels of this image.
      ImageJacobian jac;
      ground_to_image(m, ours.ground, jac);
      const double dlon = g.lon - ours.ground.lon, dlat = g.lat - ours.ground.lat;
      const double diff_px = std::hypot(jac.dcol_dlon * dlon + jac.dcol_dlat * dlat,
                                        jac.drow_dlon * dlon + jac.drow_dlat * dlat);
      // Both are intersections to within what each reached (GDAL's residual,
      // our 1e-9 px and its rounding).
      EXPECT_LE(diff_px, 2.0 * gdal_px + 2e-9) << "GDAL reached " << gdal_px << " px";
      worst_diff = std::max(worst_diff, diff_px);
      worst_gdal = std::max(worst_gdal, gdal_px);
      EXPECT_NEAR(s.height, ours.ground.height, 1e-3 + 1e3 * gdal_px);
      ++compared;
    }
  // GDAL 3.6.2's RPC_DEM iteration stops short of 1e-9 px on some points.
  EXPECT_GE(compared, 15) << "GDAL's RPC_DEM inverse should converge on many points";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%d of 49, max diff %.3g px, GDAL max residual %.3g px", compared,
                worst_diff, worst_gdal);
  ::testing::Test::RecordProperty("gdal_comparison", buf);
}

TEST(DemIntersection, AgreesWithGdalRpcDemInLonLat) {
  test::TempDir dir;
  const std::string path = dir.file("plane_ll.tif");
  write_dem(path, "EPSG:4326", kGtLL, 150, 150, plane_ll);
  compare_with_gdal(path);
}

TEST(DemIntersection, AgreesWithGdalRpcDemInUtm) {
  test::TempDir dir;
  const std::string path = dir.file("slope_utm.tif");
  write_dem(path, "EPSG:32755", kGtUtm, 400, 350, slope_utm);
  compare_with_gdal(path);
}

}  // namespace
}  // namespace rfm
