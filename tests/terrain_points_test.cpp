// Terrain-independent control and check points (terrain_independent_points.hpp)
// and the committed samples: grid layout, exact layer heights, PROJ's
// geographic coordinates, DEM heights (a tilted plane, which bilinear
// interpolation reproduces exactly), input errors; the samples' footprints
// and relief as samples/README.md documents them.
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>
#include <proj.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/sensors/dlt_camera.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/terrain/dem.hpp"
#include "rfm/util/error.hpp"
#include "support/error_message.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::message_of;
using test::sample;

FrameCamera tilted_camera() {
  InteriorOrientation io;
  io.focal_length_mm = 152.0;
  io.pixel_size_mm = 0.025;
  ExteriorOrientation eo;
  eo.position = {400000.0, 3270000.0, 1218.0};
  eo.angles_deg = {0.8, -1.2, 12.0};
  return FrameCamera(resolve_cartesian_crs("EPSG:32650", "test"), 9200, 9200, io, eo);
}

// Longitude/latitude/height of a UTM 50N point, by PROJ directly.
GroundPoint proj_geographic(double e, double n, double h) {
  PJ_CONTEXT* ctx = proj_context_create();
  PJ* op = proj_create_crs_to_crs(ctx, "EPSG:32650", "EPSG:4326", nullptr);
  PJ* norm = proj_normalize_for_visualization(ctx, op);
  const PJ_COORD c = proj_trans(norm, PJ_FWD, proj_coord(e, n, 0, 0));
  proj_destroy(norm);
  proj_destroy(op);
  proj_context_destroy(ctx);
  return {c.xy.x, c.xy.y, h};
}

TEST(TerrainPoints, ControlGridCoversTheImageAtTheLayerHeights) {
  const FrameCamera cam = tilted_camera();
  TerrainPointOptions opt;
  opt.heights = HeightRange{650.0, 950.0};
  const TerrainIndependentPoints pts = make_terrain_independent_points(cam, opt);
  ASSERT_EQ(pts.control.size(), 10u * 10u * 5u);
  ASSERT_EQ(pts.control_cartesian.size(), pts.control.size());
  EXPECT_EQ(pts.layer_heights, (std::vector<double>{650.0, 725.0, 800.0, 875.0, 950.0}));
  std::set<std::pair<double, double>> image;
  std::set<double> heights;
  double worst_px = 0.0, worst_h = 0.0, worst_deg = 0.0;
  for (std::size_t k = 0; k < pts.control.size(); ++k) {
    const FitPoint& f = pts.control[k];
    const CartesianFitPoint& c = pts.control_cartesian[k];
    EXPECT_EQ(f.id, c.id);
    EXPECT_EQ(f.col, c.col);
    image.insert({f.col, f.row});
    heights.insert(c.z);
    const ImagePoint back = cam.ground_to_image({c.x, c.y, c.z});
    worst_px = std::max(worst_px, std::hypot(back.col - f.col, back.row - f.row));
    worst_h = std::max(worst_h, std::abs(f.height - c.z));
    const GroundPoint g = proj_geographic(c.x, c.y, c.z);
    worst_deg = std::max(worst_deg, std::max(std::abs(g.lon - f.lon), std::abs(g.lat - f.lat)));
  }
  EXPECT_EQ(image.size(), 100u);
  EXPECT_EQ(heights.size(), 5u);
  EXPECT_TRUE(image.count({0.0, 0.0}) && image.count({9200.0, 0.0}) && image.count({0.0, 9200.0}) &&
              image.count({9200.0, 9200.0}));
  EXPECT_LT(worst_px, 1e-8);
  EXPECT_LT(worst_h, 1e-6);     // WGS84 UTM: the height is kept
  EXPECT_LT(worst_deg, 1e-10);  // the same longitude/latitude as PROJ
  // Near 115.97 E, 29.56 N.
  EXPECT_NEAR(pts.control[0].lon, 115.97, 0.01);
  EXPECT_NEAR(pts.control[0].lat, 29.56, 0.01);
}

TEST(TerrainPoints, CheckGridIsTwiceAsDenseAndOffsetBetweenTheLayers) {
  const FrameCamera cam = tilted_camera();
  TerrainPointOptions opt;
  opt.heights = HeightRange{650.0, 950.0};
  const TerrainIndependentPoints pts = make_terrain_independent_points(cam, opt);
  ASSERT_EQ(pts.check.size(), 18u * 18u);
  std::set<std::pair<double, double>> control_image;
  for (const auto& c : pts.control) control_image.insert({c.col, c.row});
  std::set<double> heights;
  for (std::size_t k = 0; k < pts.check.size(); ++k) {
    const CartesianFitPoint& c = pts.check_cartesian[k];
    EXPECT_EQ(control_image.count({c.col, c.row}), 0u);
    heights.insert(c.z);
    const ImagePoint back = cam.ground_to_image({c.x, c.y, c.z});
    EXPECT_NEAR(back.col, c.col, 1e-8);
    EXPECT_NEAR(back.row, c.row, 1e-8);
  }
  // The middles between the layers: 687.5, 762.5, 837.5, 912.5.
  EXPECT_EQ(heights, (std::set<double>{687.5, 762.5, 837.5, 912.5}));
  // First and last check points: half a check cell (9200 / 18 / 2) inside.
  EXPECT_NEAR(pts.check.front().col, 9200.0 / 36.0, 1e-9);
  EXPECT_NEAR(pts.check.back().row, 9200.0 - 9200.0 / 36.0, 1e-9);
}

// A tilted-plane DEM in UTM 50N: z = 800 + 0.1 (E - 400000) - 0.05 (N - 3270000).
std::string write_plane_dem(const test::TempDir& dir, double shift = 0.0) {
  const std::string path = dir.file("plane" + std::to_string(shift) + ".tif");
  GDALAllRegister();
  const int n = 150;
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), n, n, 1, GDT_Float64, nullptr);
  const double x0 = 399250.0, y0 = 3270750.0 + shift, d = 10.0;
  double gt[6] = {x0, d, 0, y0, 0, -d};
  GDALSetGeoTransform(ds, gt);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, 32650);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  std::vector<double> v(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double e = x0 + (i + 0.5) * d, no = y0 - (j + 0.5) * d;
      v[static_cast<std::size_t>(j * n + i)] =
          800.0 + 0.1 * (e - 400000.0) - 0.05 * (no - 3270000.0);
    }
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, n, n, v.data(), n, n,
                         GDT_Float64, 0, 0),
            CE_None);
  GDALClose(ds);
  return path;
}

TEST(TerrainPoints, CheckPointsLieOnTheDem) {
  const test::TempDir dir;
  const std::string dem = write_plane_dem(dir);
  const FrameCamera cam = tilted_camera();
  TerrainPointOptions opt;
  opt.dem_path = dem;  // the DEM gives the layers' range too
  const TerrainIndependentPoints pts = make_terrain_independent_points(cam, opt);
  // The plane over the footprint bounding box: the range is the plane's over it.
  EXPECT_GT(pts.heights.max - pts.heights.min, 80.0);
  EXPECT_LT(pts.heights.max - pts.heights.min, 200.0);
  double worst = 0.0;
  for (const auto& c : pts.check_cartesian) {
    const double plane = 800.0 + 0.1 * (c.x - 400000.0) - 0.05 * (c.y - 3270000.0);
    worst = std::max(worst, std::abs(c.z - plane));
  }
  EXPECT_LT(worst, 1e-5);
  // Heights of the check points are spread like the terrain, not on layers.
  EXPECT_GT(std::abs(pts.check.front().height - pts.check.back().height), 10.0);
  const HeightRange range = height_range_from_dem(cam, dem);
  EXPECT_EQ(range.min, pts.heights.min);
  EXPECT_EQ(range.max, pts.heights.max);
}

// A plane in lon/lat, H = 1500 + 400 (lon - 7.3) - 300 (lat - 45.56) metres,
// over the SPOT sample's footprint, in the CRS `crs` (EPSG:4326 or with a
// vertical datum such as EPSG:4326+5773, EGM96 heights).
double spot_plane(double lon, double lat) {
  return 1500.0 + 400.0 * (lon - 7.3) - 300.0 * (lat - 45.56);
}
std::string write_spot_plane_dem(const test::TempDir& dir, const std::string& crs) {
  const std::string path = dir.file("spot_plane.tif");
  GDALAllRegister();
  const int w = 240, h = 220;
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), w, h, 1, GDT_Float64, nullptr);
  double gt[6] = {6.7, 0.005, 0.0, 46.1, 0.0, -0.005};
  GDALSetGeoTransform(ds, gt);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  EXPECT_EQ(OSRSetFromUserInput(srs, crs.c_str()), OGRERR_NONE);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  std::vector<double> v(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      v[static_cast<std::size_t>(j * w + i)] =
          spot_plane(gt[0] + (i + 0.5) * gt[1], gt[3] + (j + 0.5) * gt[5]);
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, w, h, v.data(), w, h,
                         GDT_Float64, 0, 0),
            CE_None);
  GDALClose(ds);
  return path;
}

// EGM96 geoid heights at lon/lat points, by PROJ directly (Debian ships
// egm96_15.gtx).
std::vector<double> egm96_undulations(const FitPoints& points) {
  PJ_CONTEXT* ctx = proj_context_create();
  PJ* op = proj_create_crs_to_crs(ctx, "EPSG:4326+5773", "EPSG:4979", nullptr);
  PJ* norm = proj_normalize_for_visualization(ctx, op);
  std::vector<double> n;
  for (const FitPoint& p : points)
    n.push_back(proj_trans(norm, PJ_FWD, proj_coord(p.lon, p.lat, 0, 0)).xyz.z);
  proj_destroy(norm);
  proj_destroy(op);
  proj_context_destroy(ctx);
  return n;
}

// A DEM of EGM96 heights: the check points lie at the ellipsoidal heights
// rfm::Dem (the reader rfm ortho uses) gives at their longitude and
// latitude, i.e. the DEM value plus the geoid, not the raw value.
TEST(TerrainPoints, DemWithAVerticalDatumGivesTheHeightsOrthoUses) {
  const test::TempDir dir;
  const std::string dem_path = write_spot_plane_dem(dir, "EPSG:4326+5773");
  const auto model = read_rigorous_model(sample("spot_pushbroom.json"));
  TerrainPointOptions opt;
  opt.dem_path = dem_path;
  const TerrainIndependentPoints pts = make_terrain_independent_points(*model, opt);
  ASSERT_EQ(pts.check.size(), 324u);
  const Dem dem(dem_path);
  ASSERT_TRUE(dem.converts_vertical());
  const std::vector<double> geoid = egm96_undulations(pts.check);
  double worst_dem = 0.0, worst_geoid = 0.0, smallest_geoid = 1e9;
  for (std::size_t k = 0; k < pts.check.size(); ++k) {
    const FitPoint& p = pts.check[k];
    const DemSample s = dem.sample(p.lon, p.lat);
    ASSERT_TRUE(s.ok()) << p.id;
    worst_dem = std::max(worst_dem, std::abs(p.height - s.height));
    const double n = geoid[k];
    worst_geoid = std::max(worst_geoid, std::abs(p.height - spot_plane(p.lon, p.lat) - n));
    smallest_geoid = std::min(smallest_geoid, std::abs(n));
  }
  EXPECT_LT(worst_dem, 1e-5);
  EXPECT_LT(worst_geoid, 1e-3);
  EXPECT_GT(smallest_geoid, 30.0);  // the raw values are tens of metres off
  // The layers' range is the ellipsoidal one too: above the raw range by the
  // geoid (which varies by a few metres over the scene).
  DemOptions raw;
  raw.assume_ellipsoidal = true;
  const HeightRange raw_range = height_range_from_dem(*model, dem_path, raw);
  EXPECT_GT(pts.heights.min - raw_range.min, 30.0);
  EXPECT_GT(pts.heights.max - raw_range.max, 30.0);
  EXPECT_EQ(height_range_from_dem(*model, dem_path).max, pts.heights.max);
}

TEST(TerrainPoints, DltPointsInTheCameraCrsAreExactlyProjective) {
  // The other branch's order-1 test fits these x, y, z: here they must
  // satisfy the DLT itself.
  const DltCamera dlt(resolve_cartesian_crs("EPSG:32650", "test"), 1000, 800,
                      {30.0, 0.5, -0.2, 100.0, -0.4, 29.0, 0.1, 50.0, 1e-4, -2e-4, 1e-3});
  TerrainPointOptions opt;
  opt.heights = HeightRange{-100.0, 300.0};
  opt.control_grid = 4;
  opt.layers = 2;
  const TerrainIndependentPoints pts = make_terrain_independent_points(dlt, opt);
  ASSERT_EQ(pts.control_cartesian.size(), 32u);
  for (const auto& c : pts.control_cartesian) {
    const DltParameters& l = dlt.parameters();
    const double den = l[8] * c.x + l[9] * c.y + l[10] * c.z + 1.0;
    EXPECT_NEAR((l[0] * c.x + l[1] * c.y + l[2] * c.z + l[3]) / den, c.col, 1e-7);
    EXPECT_NEAR((l[4] * c.x + l[5] * c.y + l[6] * c.z + l[7]) / den, c.row, 1e-7);
  }
}

TEST(TerrainPoints, BadInputsAreClearErrors) {
  const FrameCamera cam = tilted_camera();
  auto run = [&](TerrainPointOptions o) {
    return message_of([&] { make_terrain_independent_points(cam, o); });
  };
  TerrainPointOptions o;
  o.heights = HeightRange{650.0, 950.0};
  o.control_grid = 1;
  EXPECT_NE(run(o).find("option control_grid: expected an integer in [2, 1000], got 1"),
            std::string::npos)
      << run(o);
  o.control_grid = 10;
  o.layers = 0;
  EXPECT_NE(run(o).find("option layers"), std::string::npos) << run(o);
  o.layers = 5;
  o.heights = HeightRange{800.0, 800.0};
  EXPECT_NE(run(o).find("empty height range"), std::string::npos) << run(o);
  o.heights = HeightRange{900.0, 800.0};
  EXPECT_NE(run(o).find("empty height range"), std::string::npos) << run(o);
  o.layers = 1;  // one layer may have an empty range
  o.heights = HeightRange{800.0, 800.0};
  EXPECT_EQ(make_terrain_independent_points(cam, o).control.size(), 100u);
  o.layers = 5;
  o.heights.reset();
  EXPECT_NE(run(o).find("give a height range"), std::string::npos) << run(o);
  o.dem_path = "/nonexistent/dem.tif";
  EXPECT_NE(run(o).find("/nonexistent/dem.tif: cannot open the DEM"), std::string::npos) << run(o);
  const test::TempDir dir;
  o.dem_path = write_plane_dem(dir, 5000.0);  // 5 km north of the footprint
  EXPECT_NE(run(o).find("does not cover"), std::string::npos) << run(o);
  o.dem_path.clear();
  o.heights = HeightRange{650.0, 1300.0};  // above the camera
  EXPECT_NE(run(o).find("behind the camera"), std::string::npos) << run(o);
}

// ---- The committed samples (samples/README.md) ----

TEST(Samples, JsonFilesAreWhatTheWriterWrites) {
  // Each sample reads back into a model that formats to the same bytes: the
  // files are canonical and every value in them was understood.
  for (const char* name :
       {"aerial_frame.json", "aerial_distorted.json", "aerial_dlt.json", "spot_pushbroom.json"}) {
    std::ifstream in(sample(name), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    const auto model = parse_rigorous_model(text.str(), name);
    const std::string description =
        nlohmann::json::parse(text.str()).at("description").get<std::string>();
    EXPECT_EQ(format_rigorous_model(*model, description), text.str()) << name;
  }
}

TEST(Samples, AerialFrameIsAt1To2750Over300mOfRelief) {
  const auto model = read_rigorous_model(sample("aerial_frame.json"));
  ASSERT_STREQ(model->type(), "frame");
  EXPECT_EQ(model->crs().definition, "EPSG:32650");
  const auto& cam = dynamic_cast<const FrameCamera&>(*model);
  // Scale at the 800 m mean terrain: f / (Zs - 800) = 1 / 2750 (to 0.5 %).
  EXPECT_NEAR((cam.exterior().position.z - 800.0) / (cam.interior().focal_length_mm / 1000.0),
              2750.0, 15.0);
  // Footprint at 800 m: 230 mm x 2750 = 632 m wide.
  const CartesianPoint a = model->image_to_ground({0.0, 4600.0}, 800.0);
  const CartesianPoint b = model->image_to_ground({9200.0, 4600.0}, 800.0);
  EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), 632.5, 10.0);
  const HeightRange r = height_range_from_dem(*model, sample("aerial_dem.tif"));
  EXPECT_NEAR(r.min, 650.0, 1e-3);
  EXPECT_NEAR(r.max, 950.0, 1e-3);
  const GroundPoint centre =
      to_wgs84_geographic(model->crs(), {model->image_to_ground({4600.0, 4600.0}, 800.0)})[0];
  EXPECT_NEAR(centre.lon, 115.968, 0.001);
  EXPECT_NEAR(centre.lat, 29.556, 0.001);
}

TEST(Samples, AerialDltEqualsTheFrameCamera) {
  const auto frame = read_rigorous_model(sample("aerial_frame.json"));
  const auto dlt = read_rigorous_model(sample("aerial_dlt.json"));
  ASSERT_STREQ(dlt->type(), "dlt");
  double worst = 0.0;
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) {
      const CartesianPoint g = frame->image_to_ground({2300.0 * i, 2300.0 * j}, 700.0);
      const ImagePoint p = dlt->ground_to_image(g);
      worst = std::max(worst, std::hypot(p.col - 2300.0 * i, p.row - 2300.0 * j));
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(Samples, AerialDistortedHasStrongDistortion) {
  const auto model = read_rigorous_model(sample("aerial_distorted.json"));
  const auto& cam = dynamic_cast<const FrameCamera&>(*model);
  EXPECT_FALSE(cam.interior().distortion.is_zero());
  const ImagePlanePoint corner = pixel_to_image_plane({0.0, 0.0}, 6000, 4000, 0.006);
  const ImagePlanePoint ideal = cam.undistort(corner);
  EXPECT_GT(std::hypot(ideal.x - corner.x, ideal.y - corner.y) / 0.006, 80.0);
  // Every control point of the 10 x 10 x 5 grid round-trips.
  TerrainPointOptions opt;
  opt.dem_path = sample("aerial_dem.tif");
  const TerrainIndependentPoints pts = make_terrain_independent_points(*model, opt);
  EXPECT_EQ(pts.control.size(), 500u);
  EXPECT_EQ(pts.check.size(), 324u);
  EXPECT_NEAR(pts.heights.max - pts.heights.min, 300.0, 1e-3);
}

TEST(Samples, SpotPushbroomIs6000By6000At10mOver3500mOfRelief) {
  const auto model = read_rigorous_model(sample("spot_pushbroom.json"));
  ASSERT_STREQ(model->type(), "linear_pushbroom");
  EXPECT_TRUE(model->crs().geocentric);
  EXPECT_EQ(model->width(), 6000);
  EXPECT_EQ(model->height(), 6000);
  const auto& pb = dynamic_cast<const LinearPushbroom&>(*model);
  // 832 km orbit, 1.5 ms rows at orbital speed (~7.4 km/s, ~6.6 km/s on the ground).
  const CartesianPoint s = pb.exterior().position;
  EXPECT_NEAR(model->height_of(s), 832000.0, 1e-6);
  // PROJ's geocentric -> geodetic conversion is not iterated: 5 mm at 832 km.
  EXPECT_NEAR(to_wgs84_geographic(model->crs(), {s})[0].height, 832000.0, 0.01);
  const CartesianPoint v = pb.motion().position_rate;
  EXPECT_NEAR(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z) / 1.5e-3, 7441.0, 1.0);
  // About 10 m pixels: along track ~9.9 m, across ~11 m at 20 degrees.
  auto gsd = [&](ImagePoint a, ImagePoint b) {
    const CartesianPoint p = model->image_to_ground(a, 2250.0),
                         q = model->image_to_ground(b, 2250.0);
    return std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) +
                     (p.z - q.z) * (p.z - q.z));
  };
  EXPECT_NEAR(gsd({3000, 3000}, {3000, 3001}), 9.9, 0.2);
  EXPECT_NEAR(gsd({3000, 3000}, {3001, 3000}), 11.3, 0.5);
  // 20 degrees off nadir at the scene centre (the angle at the satellite).
  const CartesianPoint c = model->image_to_ground({3000, 3000}, 0.0);
  const double dx = c.x - s.x, dy = c.y - s.y, dz = c.z - s.z;
  const double r = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
  const double cosang =
      -(dx * s.x + dy * s.y + dz * s.z) / (r * std::sqrt(dx * dx + dy * dy + dz * dz));
  EXPECT_NEAR(std::acos(cosang) * 180.0 / 3.14159265358979323846, 20.0, 0.3);
  const GroundPoint centre = to_wgs84_geographic(model->crs(), {c})[0];
  EXPECT_NEAR(centre.lon, 7.30, 0.05);
  EXPECT_NEAR(centre.lat, 45.56, 0.05);
  const HeightRange range = height_range_from_dem(*model, sample("spot_dem.tif"));
  EXPECT_NEAR(range.min, 500.0, 1e-3);
  EXPECT_NEAR(range.max, 4000.0, 1e-3);
}

TEST(Samples, SpotControlAndCheckPointsFromTheDem) {
  const auto model = read_rigorous_model(sample("spot_pushbroom.json"));
  TerrainPointOptions opt;
  opt.dem_path = sample("spot_dem.tif");
  const TerrainIndependentPoints pts = make_terrain_independent_points(*model, opt);
  ASSERT_EQ(pts.control.size(), 500u);
  double worst = 0.0;
  for (std::size_t k = 0; k < pts.control.size(); ++k)
    worst = std::max(worst, std::abs(pts.control[k].height - pts.layer_heights[k / 100]));
  EXPECT_LT(worst, 1e-6);  // geocentric layers are exact ellipsoidal heights
  double lo = 1e9, hi = -1e9;
  for (const auto& c : pts.check) lo = std::min(lo, c.height), hi = std::max(hi, c.height);
  EXPECT_GE(lo, 500.0 - 1e-6);
  EXPECT_LE(hi, 4000.0 + 1e-6);
  EXPECT_GT(hi - lo, 2000.0);
  for (const auto& c : pts.check_cartesian) {
    const ImagePoint p = model->ground_to_image({c.x, c.y, c.z});
    EXPECT_NEAR(p.col, c.col, 1e-8);
    EXPECT_NEAR(p.row, c.row, 1e-8);
  }
}

}  // namespace
}  // namespace rfm
