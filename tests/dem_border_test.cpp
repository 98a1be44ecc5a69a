// Line-of-sight / DEM crossings near the DEM's border: the RPC of GDAL's
// autotest test_transformer_13 (an inverse at a DEM edge, GDAL #6377) over a
// 3-arc-second DEM whose east border is lon -108, crossings placed within one
// DEM pixel of the east and west borders. The truth is the ground point each
// image point was projected from; GDAL's RPC transformer (RPC_DEM, iterated
// to convergence) is the oracle where it converges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/terrain/dem.hpp"
#include "rfm/terrain/dem_intersection.hpp"
#include "support/cli_runner.hpp"
#include "support/dem_writer.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

// The RPC of GDAL autotest alg/transformer.py test_transformer_13 (a
// 6600 x 4400 image near lon -108.13, lat 39.18).
KeyValues transformer_13_rpc() {
  return {
      {"HEIGHT_OFF", "79.895358112544"},
      {"HEIGHT_SCALE", "71.8479951519956"},
      {"LAT_OFF", "39.1839631741725"},
      {"LAT_SCALE", "-0.0993355184710674"},
      {"LINE_DEN_COEFF",
       "1 8.18889582174233e-05 -0.000585027621468826 0.00141894885228522 -0.000585589558894143 "
       "2.26848970721562e-05 0.0004556101949561 -0.000807782279739336 -0.00042471862816941 "
       "-0.000569244978738162 1.48442578097541e-05 4.05131290592846e-05 2.84884306250279e-05 "
       "-5.18205692205965e-06 -6.313878273056e-07 1.53979251356426e-05 -7.18376115203249e-06 "
       "-6.17331013601745e-05 -7.21314704472095e-05 4.12297300238455e-06"},
      {"LINE_NUM_COEFF",
       "-0.00742236358913794 -1.34432796989641 1.14742235955483 -0.00419813954264328 "
       "-0.00234215180175534 -0.00624463816085957 0.00678228413157904 0.0020362389986917 "
       "-0.00187712244349171 -8.03499198655765e-08 -0.00058862905508099 -0.00738644673656152 "
       "-0.00769111767189179 0.00076485216017804 0.00714033152180546 0.00597946564795612 "
       "-0.000632882594479344 -0.000167672086277102 0.00055226160003967 1.01784884515205e-06"},
      {"LINE_OFF", "2199.71134437189"},
      {"LINE_SCALE", "2197.27163235171"},
      {"LONG_OFF", "-108.129788954851"},
      {"LONG_SCALE", "0.135395601856691"},
      {"SAMP_DEN_COEFF",
       "1 -0.000817668457487893 -0.00151956231901818 0.00117149108953055 0.000514723430775277 "
       "0.000357856819755055 0.000655430235824068 -0.00100177312999255 -0.000488725013873637 "
       "-0.000500795084518271 -3.31511569640467e-06 4.60608554396048e-05 4.71371559254521e-05 "
       "-3.47487113243818e-06 1.0984752288197e-05 1.6421626141648e-05 -6.2866141729034e-06 "
       "-6.32966599886646e-05 -7.06552514786235e-05 3.89288575686084e-06"},
      {"SAMP_NUM_COEFF",
       "0.00547379112608157 0.807100297014362 0.845388298829057 0.01082483811889 "
       "-0.00320368761068744 0.00357867636379949 0.00459377712275926 -0.00324853865239341 "
       "-0.00218177030092682 2.99823054607907e-05 0.000946829367823539 0.00428577519330827 "
       "0.0045745876325088 -0.000396201144848935 0.00488772258958395 0.00435309486883759 "
       "-0.000402737234433541 0.000402935809278189 0.000642374929382851 -5.26793321752838e-06"},
      {"SAMP_OFF", "3299.3111821927"},
      {"SAMP_SCALE", "3297.19448149873"},
  };
}

// 3 arc seconds, 300 x 300 cells: lon -108.25 .. -108.0, lat 39.05 .. 39.3.
constexpr double kPx = 1.0 / 1200.0;
constexpr double kWest = -108.25, kEast = -108.0, kNorth = 39.3;
const std::array<double, 6> kGt = {kWest, kPx, 0.0, kNorth, 0.0, -kPx};

// Rolling terrain between about 30 and 130 m (the RPC's height range). In
// the outer half pixel of a border a sampler has no cell beyond the edge:
// rfm holds the edge column's bilinear value; GDAL 3.6.2 gives, at the east
// border, heights up to 0.07 m off that where the terrain slopes in latitude
// (as if it took the nearest cell there). So that both describe the same
// surface and their crossings can be compared up to the border, the terrain
// is constant in longitude over the two outermost columns of the east and
// west borders, and flat altogether along the east border (the latitude
// term fades out over the 20 pixels before it).
double hills(double lon, double lat) {
  const double l = std::min(std::max(lon, kWest + 2.0 * kPx), kEast - 2.0 * kPx);
  const double fade = std::min(1.0, (kEast - 2.0 * kPx - l) / (20.0 * kPx));
  return 80.0 + 30.0 * std::sin((l + 108.1) * 40.0) + 20.0 * fade * std::cos((lat - 39.2) * 50.0);
}

struct BorderCase {
  test::TempDir dir;
  std::string dem_path = dir.file("dem.tif");
  KeyValues rpc = transformer_13_rpc();
  RfmModel model = model_from_rpc_metadata(rpc, "transformer_13");
  BorderCase() { test::write_dem(dem_path, "EPSG:4326", kGt, 300, 300, hills); }
  test::GdalRpcOracle gdal() const {
    return test::GdalRpcOracle(
        rpc, {"RPC_DEM=" + dem_path, "RPC_MAX_ITERATIONS=200", "RPC_PIXEL_ERROR_THRESHOLD=1e-9"});
  }
};

// The rfm result is a crossing: on the DEM and on the image point.
void expect_on_dem_and_image(const RfmModel& m, const Dem& dem, const ImagePoint& p,
                             const IntersectionResult& r) {
  const DemSample s = dem.sample(r.ground.lon, r.ground.lat);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(r.ground.height, s.height, 1e-6);
  const ImagePoint back = ground_to_image(m, r.ground);
  EXPECT_LE(std::hypot(back.col - p.col, back.row - p.row), 1e-6);
}

TEST(DemBorder, Transformer13CaseMatchesGdal) {
  // GDAL's case: the image's right edge, line 24, whose crossing lies at the
  // DEM's east border.
  const BorderCase c;
  const ImageToGround inv(c.model);
  const Dem dem(c.dem_path);
  const DemIntersector isect(inv, dem);
  const ImagePoint p{6600.0, 24.0};
  const IntersectionResult ours = isect.intersect(p);
  ASSERT_TRUE(ours.ok()) << to_string(ours.status);
  expect_on_dem_and_image(c.model, dem, p, ours);
  // Within half a DEM pixel of the border: where the scan needed both ends
  // of a half-pixel step inside the DEM.
  EXPECT_LT(kEast - ours.ground.lon, 0.5 * kPx);
  EXPECT_GT(kEast - ours.ground.lon, 0.0);
  const test::GdalRpcOracle gdal = c.gdal();
  GroundPoint g;
  ASSERT_TRUE(gdal.image_to_ground(p, 0.0, g));
  EXPECT_NEAR(g.lon, ours.ground.lon, 1e-7);
  EXPECT_NEAR(g.lat, ours.ground.lat, 1e-7);
  // The whole right edge of the image, which runs along the DEM's east
  // border: wherever GDAL finds a crossing on the DEM, so do we, the same.
  int compared = 0, misses = 0;
  for (int row = 0; row <= 4400; row += 10) {
    const ImagePoint q{6600.0, static_cast<double>(row)};
    GroundPoint gq;
    if (!gdal.image_to_ground(q, 0.0, gq) || !(gq.lon < kEast)) continue;
    ++compared;
    const IntersectionResult r = isect.intersect(q);
    if (!r.ok()) {
      ++misses;
      continue;
    }
    EXPECT_NEAR(gq.lon, r.ground.lon, 1e-7) << "row " << row;
    EXPECT_NEAR(gq.lat, r.ground.lat, 1e-7) << "row " << row;
  }
  EXPECT_GE(compared, 100);
  EXPECT_EQ(misses, 0) << "of " << compared;
}

// Ground points within one DEM pixel of a border (inside), at the DEM's
// height, projected into the image: the line of sight of each meets the DEM
// there (the terrain is too gentle to hide it).
std::vector<GroundPoint> border_strip(const Dem& dem, double border_lon, double inward) {
  std::vector<GroundPoint> pts;
  for (int i = 1; i <= 20; ++i)
    for (int j = 0; j < 60; ++j) {
      const double lon = border_lon + inward * kPx * (i - 0.5) / 20.0;
      const double lat = 39.06 + 0.23 * j / 59.0;
      const DemSample s = dem.sample(lon, lat);
      if (s.ok()) pts.push_back({lon, lat, s.height});
    }
  return pts;
}

void check_strip(const BorderCase& c, double border_lon, double inward, const char* name) {
  const ImageToGround inv(c.model);
  const Dem dem(c.dem_path);
  const DemIntersector isect(inv, dem);
  const test::GdalRpcOracle gdal = c.gdal();
  const std::vector<GroundPoint> truth = border_strip(dem, border_lon, inward);
  ASSERT_EQ(truth.size(), 1200u);
  int misses = 0, gdal_converged = 0, gdal_differs = 0;
  double worst = 0.0, worst_gdal = 0.0;
  for (const GroundPoint& t : truth) {
    const ImagePoint p = ground_to_image(c.model, t);
    const IntersectionResult ours = isect.intersect(p);
    if (!ours.ok()) {
      ++misses;
      continue;
    }
    expect_on_dem_and_image(c.model, dem, p, ours);
    worst = std::max(worst, std::hypot(ours.ground.lon - t.lon, ours.ground.lat - t.lat));
    GroundPoint g;
    if (!c.gdal().image_to_ground(p, 0.0, g)) continue;
    ++gdal_converged;
    const double d = std::hypot(g.lon - ours.ground.lon, g.lat - ours.ground.lat);
    worst_gdal = std::max(worst_gdal, d);
    if (d > 1e-7) ++gdal_differs;
  }
  EXPECT_EQ(misses, 0) << name;
  EXPECT_LE(worst, 1e-9) << name << ": the crossing is the point projected";
  // GDAL's transformer converges on most of these points; where it does, it
  // finds the same crossing.
  EXPECT_GE(gdal_converged, 1000) << name;
  EXPECT_EQ(gdal_differs, 0) << name << ", max difference " << worst_gdal << " deg";
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%s: 1200 points, %d misses, max error %.3g deg; GDAL converged on %d, max "
                "difference %.3g deg",
                name, misses, worst, gdal_converged, worst_gdal);
  ::testing::Test::RecordProperty(name, buf);
}

TEST(DemBorder, CrossingsNearTheEastBorder) {
  // The line of sight moves east as it descends: it leaves the DEM there.
  const BorderCase c;
  check_strip(c, kEast, -1.0, "east");
}

TEST(DemBorder, CrossingsNearTheWestBorder) {
  // ... and enters it here.
  const BorderCase c;
  check_strip(c, kWest, 1.0, "west");
}

TEST(DemBorder, NoCrossingReportedBeyondTheBorder) {
  // Ground points just outside the east border, 5 m above the height the
  // DEM holds at its edge: the line of sight descends eastwards, so it
  // leaves the DEM above the terrain and meets no terrain on the DEM; the
  // bisection to the border must not turn that into a crossing.
  const BorderCase c;
  const ImageToGround inv(c.model);
  const Dem dem(c.dem_path);
  const DemIntersector isect(inv, dem);
  int reported = 0;
  for (int i = 1; i <= 10; ++i)
    for (int j = 0; j < 20; ++j) {
      const double lon = kEast + kPx * (0.05 + 2.0 * i / 10.0), lat = 39.06 + 0.23 * j / 19.0;
      const double edge = dem.sample(kEast - 1e-9, lat).height;
      const ImagePoint p = ground_to_image(c.model, {lon, lat, edge + 5.0});
      const IntersectionResult r = isect.intersect(p);
      if (r.ok()) {
        ++reported;
        expect_on_dem_and_image(c.model, dem, p, r);
      }
    }
  EXPECT_EQ(reported, 0);
}

TEST(DemBorder, EvalInverseDemFindsThemToo) {
  // `rfm eval --inverse --dem` on the east strip's image points: no line
  // fails, each is the ground point it was projected from.
  const BorderCase c;
  const Dem dem(c.dem_path);
  std::string vrt =
      "<VRTDataset rasterXSize=\"6600\" rasterYSize=\"4400\">\n<Metadata "
      "domain=\"RPC\">\n";
  for (const auto& [k, v] : c.rpc) vrt += "<MDI key=\"" + k + "\">" + v + "</MDI>\n";
  vrt += "</Metadata>\n<VRTRasterBand dataType=\"Byte\" band=\"1\"/>\n</VRTDataset>\n";
  const std::string image = c.dir.file("image.vrt"), points = c.dir.file("points.txt");
  test::write_all(image, vrt);
  const std::vector<GroundPoint> truth = border_strip(dem, kEast, -1.0);
  std::string in;
  char buf[96];
  for (const GroundPoint& t : truth) {
    const ImagePoint p = ground_to_image(c.model, t);
    std::snprintf(buf, sizeof buf, "%.17g %.17g\n", p.col, p.row);
    in += buf;
  }
  test::write_all(points, in);
  int rc = -1;
  const std::string out = test::stdout_of(
      test::kCli + " eval --inverse --dem '" + c.dem_path + "' '" + image + "' < '" + points + "'",
      &rc);
  ASSERT_EQ(rc, 0) << out;
  std::istringstream lines(out);
  std::string line;
  std::size_t n = 0;
  int failed = 0;
  double worst = 0.0;
  while (std::getline(lines, line) && n < truth.size()) {
    double lon = 0.0, lat = 0.0, h = 0.0;
    if (std::sscanf(line.c_str(), "%lf %lf %lf", &lon, &lat, &h) != 3) {
      ++failed;
    } else {
      worst = std::max(worst, std::hypot(lon - truth[n].lon, lat - truth[n].lat));
    }
    ++n;
  }
  EXPECT_EQ(n, truth.size());
  EXPECT_EQ(failed, 0);
  EXPECT_LT(worst, 1e-8) << "printed to 1e-9 deg or better";
}

TEST(DemBorder, CrossingsNearANoDataHole) {
  // No data east of column 249 inside the DEM: the valid data ends at that
  // column's centre (bilinear needs both neighbours), and crossings up to it
  // are found as at the DEM's own border.
  const BorderCase c;
  const std::string holed = c.dir.file("holed.tif");
  test::write_dem(holed, "EPSG:4326", kGt, 300, 300, hills, [](int i, int) { return i >= 250; });
  const ImageToGround inv(c.model);
  const Dem dem(holed);
  const DemIntersector isect(inv, dem);
  const double edge = kWest + 249.5 * kPx;
  const std::vector<GroundPoint> truth = border_strip(dem, edge, -1.0);
  ASSERT_EQ(truth.size(), 1200u);
  int misses = 0;
  for (const GroundPoint& t : truth) {
    const ImagePoint p = ground_to_image(c.model, t);
    const IntersectionResult r = isect.intersect(p);
    if (!r.ok()) {
      ++misses;
      continue;
    }
    EXPECT_NEAR(r.ground.lon, t.lon, 1e-9);
    EXPECT_NEAR(r.ground.lat, t.lat, 1e-9);
  }
  EXPECT_EQ(misses, 0);
}

}  // namespace
}  // namespace rfm
