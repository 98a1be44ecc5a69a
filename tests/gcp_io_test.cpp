// GCP readers (gcp_io.hpp) and the `rfm fit --gcps` / `rfm refine` commands:
// every format read back to known values, bad files refused with the file,
// line and column in the message and exit code 1.
#include "rfm/gcps/gcp_io.hpp"

#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "rfm/fit/rpc_refinement.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;
using rfm::test::run_command;
using rfm::test::shared_data;
using rfm::test::TempDir;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string expect_error(const std::string& path, const GcpReadOptions& o = {}) {
  try {
    read_gcps(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return "";
}

// The option field an error of read_gcps names (the CLI prints its flag,
// tests/cli_exit_codes_test.cpp).
std::string option_of_error(const std::string& path, const GcpReadOptions& o = {}) {
  try {
    read_gcps(path, o);
  } catch (const Error& e) {
    return e.location().key_label == "option" || e.location().names_remedy() ? e.location().key
                                                                             : "(no option)";
  }
  return "(no error)";
}

TEST(GcpIo, CsvWithIdsSigmasAndCheckPoints) {
  TempDir d;
  write(d.file("g.csv"),
        "# a comment\nid,col,row,lon,lat,h,sigma,check\n"
        "a,10.5,20.25,7.1,45.2,812.5,0.5,0\n"
        "b,100,200,7.2,45.3,900,1,yes\n");
  const Gcps g = read_gcps(d.file("g.csv"));
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].point.id, "a");
  EXPECT_DOUBLE_EQ(g[0].point.col, 10.5);  // GDAL convention, unchanged
  EXPECT_DOUBLE_EQ(g[0].point.row, 20.25);
  EXPECT_DOUBLE_EQ(g[0].point.lon, 7.1);
  EXPECT_DOUBLE_EQ(g[0].point.lat, 45.2);
  EXPECT_DOUBLE_EQ(g[0].point.height, 812.5);
  EXPECT_DOUBLE_EQ(g[0].point.sigma_px, 0.5);
  EXPECT_FALSE(g[0].check);
  EXPECT_TRUE(g[1].check);
  FitPoints control, check;
  split_gcps(g, control, check);
  EXPECT_EQ(control.size(), 1u);
  EXPECT_EQ(check.size(), 1u);
  // The centre convention adds half a pixel.
  GcpReadOptions centre;
  centre.pixel_convention = PixelConvention::Center;
  EXPECT_DOUBLE_EQ(read_gcps(d.file("g.csv"), centre)[0].point.col, 11.0);
}

TEST(GcpIo, CsvProjectedCoordinatesGoThroughProj) {
  // UTM 32N coordinates of a known lon/lat, by OGR.
  OGRSpatialReference utm, wgs;
  utm.importFromEPSG(32632);
  wgs.importFromEPSG(4326);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformation* t = OGRCreateCoordinateTransformation(&wgs, &utm);
  double x = 7.3, y = 45.6;
  ASSERT_TRUE(t->Transform(1, &x, &y));
  OGRCoordinateTransformation::DestroyCT(t);
  TempDir d;
  char line[200];
  std::snprintf(line, sizeof line, "pixel;line;x;y;z\n5;6;%.6f;%.6f;1500\n", x, y);
  write(d.file("utm.csv"), line);
  GcpReadOptions o;
  o.srs = "EPSG:32632";
  const Gcps g = read_gcps(d.file("utm.csv"), o);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NEAR(g[0].point.lon, 7.3, 1e-8);
  EXPECT_NEAR(g[0].point.lat, 45.6, 1e-8);
  EXPECT_NEAR(g[0].point.height, 1500.0, 1e-6);
  EXPECT_DOUBLE_EQ(g[0].point.col, 5.0);
  // A compound CRS: EGM96 heights become ellipsoidal through PROJ's grid
  // (egm96_15.gtx is installed here), never with a zero geoid.
  GcpReadOptions egm96;
  egm96.srs = "EPSG:32632+5773";
  const Gcps h = read_gcps(d.file("utm.csv"), egm96);
  EXPECT_GT(std::fabs(h[0].point.height - 1500.0), 10.0);  // the geoid is ~50 m here
  EXPECT_LT(std::fabs(h[0].point.height - 1500.0), 100.0);
  // EGM2008 without its grid (not installed here): refused, never a zero geoid.
  GcpReadOptions egm08;
  egm08.srs = "EPSG:32632+3855";
  try {
    const Gcps e = read_gcps(d.file("utm.csv"), egm08);
    EXPECT_GT(std::fabs(e[0].point.height - 1500.0), 10.0) << "the grid is installed";
  } catch (const Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("without ignoring the geoid (is the geoid grid installed?"),
        std::string::npos)
        << e.what();
  }
  // Without --gcp-srs the x,y columns are refused: the library names the
  // option field, the CLI its flag (--gcp-srs, cli_exit_codes_test.cpp).
  const std::string m = expect_error(d.file("utm.csv"));
  EXPECT_NE(m.find("utm.csv, line 1"), std::string::npos) << m;
  EXPECT_EQ(option_of_error(d.file("utm.csv")), "GcpReadOptions.srs") << m;
}

// A constant-height DEM in EPSG:4326.
void write_dem(const std::string& path, double height) {
  GDALAllRegister();
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), 20, 20, 1, GDT_Float32, nullptr);
  double gt[6] = {7.0, 0.05, 0.0, 46.0, 0.0, -0.05};
  GDALSetGeoTransform(ds, gt);
  GDALSetProjection(ds, SRS_WKT_WGS84_LAT_LONG);
  std::vector<float> v(400, static_cast<float>(height));
  if (GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, 20, 20, v.data(), 20, 20, GDT_Float32,
                   0, 0) != CE_None)
    ADD_FAILURE() << "cannot write " << path;
  GDALClose(ds);
}

TEST(GcpIo, QgisPointsNegativeSourceYAndDemHeights) {
  TempDir d;
  write_dem(d.file("dem.tif"), 345.0);
  write(d.file("g.points"), std::string("#CRS: ") + SRS_WKT_WGS84_LAT_LONG +
                                "\nmapX,mapY,sourceX,sourceY,enable,dX,dY,residual\n"
                                "7.25,45.5,120.5,-340.25,1,0,0,0\n"
                                "7.3,45.6,10,-10,0,0,0,0\n");
  GcpReadOptions o;
  o.dem_path = d.file("dem.tif");
  const Gcps g = read_gcps(d.file("g.points"), o);
  ASSERT_EQ(g.size(), 1u);  // the disabled point is skipped
  EXPECT_DOUBLE_EQ(g[0].point.col, 120.5);
  EXPECT_DOUBLE_EQ(g[0].point.row, 340.25);
  EXPECT_NEAR(g[0].point.lon, 7.25, 1e-12);
  EXPECT_NEAR(g[0].point.lat, 45.5, 1e-12);
  EXPECT_NEAR(g[0].point.height, 345.0, 1e-9);
  // Without a DEM: no heights.
  const std::string m = expect_error(d.file("g.points"));
  EXPECT_NE(m.find("no heights"), std::string::npos) << m;
  // The field of --dem (the flag itself: cli_exit_codes_test.cpp).
  EXPECT_EQ(option_of_error(d.file("g.points")), "GcpReadOptions.dem_path") << m;
}

TEST(GcpIo, OrthorityGeoJsonIsCentreBasedAndEllipsoidal) {
  const Gcps g = read_gcps(shared_data("rpc/orthority/gcps.geojson"));
  ASSERT_EQ(g.size(), 5u);
  EXPECT_EQ(g[0].point.id, "concrete-plinth-70");
  EXPECT_DOUBLE_EQ(g[0].point.col, 821.3001696660183 + 0.5);
  EXPECT_DOUBLE_EQ(g[0].point.row, 62.303697728645055 + 0.5);
  EXPECT_DOUBLE_EQ(g[0].point.lon, 24.41948061951812);
  EXPECT_DOUBLE_EQ(g[0].point.height, 214.75143153141929);
}

TEST(GcpIo, GdalDatasetGcpsWithTheirCrs) {
  TempDir d;
  GDALAllRegister();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), d.file("g.tif").c_str(), 50, 40, 1,
                               GDT_Byte, nullptr);
  GDAL_GCP gcps[2];
  GDALInitGCPs(2, gcps);
  const double v[2][5] = {{1.5, 2.5, 7.1, 45.1, 600.0}, {40.0, 30.0, 7.2, 45.0, 700.0}};
  for (int i = 0; i < 2; ++i) {
    CPLFree(gcps[i].pszId);
    gcps[i].pszId = CPLStrdup(i ? "B" : "A");
    gcps[i].dfGCPPixel = v[i][0];
    gcps[i].dfGCPLine = v[i][1];
    gcps[i].dfGCPX = v[i][2];
    gcps[i].dfGCPY = v[i][3];
    gcps[i].dfGCPZ = v[i][4];
  }
  GDALSetGCPs(ds, 2, gcps, SRS_WKT_WGS84_LAT_LONG);
  GDALDeinitGCPs(2, gcps);
  GDALClose(ds);
  const Gcps g = read_gcps(d.file("g.tif"));
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[1].point.id, "2");  // GeoTIFF keeps no GCP ids: GDAL numbers them
  EXPECT_DOUBLE_EQ(g[1].point.col, 40.0);
  EXPECT_NEAR(g[1].point.lon, 7.2, 1e-12);
  EXPECT_NEAR(g[1].point.lat, 45.0, 1e-12);
  EXPECT_NEAR(g[1].point.height, 700.0, 1e-9);
}

TEST(GcpIo, BadFilesNameFileLineAndColumn) {
  TempDir d;
  write(d.file("nocol.csv"), "id,x_pixel,row,lon,lat,h\na,1,2,3,4,5\n");
  std::string m = expect_error(d.file("nocol.csv"));
  EXPECT_NE(m.find("nocol.csv, line 1"), std::string::npos) << m;
  EXPECT_NE(m.find("missing pixel columns"), std::string::npos) << m;

  write(d.file("nan.csv"), "id,col,row,lon,lat,h\na,1,2,7,45,100\nb,1,2,7,abc,100\n");
  m = expect_error(d.file("nan.csv"));
  EXPECT_NE(m.find("nan.csv, line 3, column lat"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number, found 'abc'"), std::string::npos) << m;

  write(d.file("dup.csv"), "id,col,row,lon,lat,h\na,1,2,7,45,100\na,3,4,7.1,45,100\n");
  m = expect_error(d.file("dup.csv"));
  EXPECT_NE(m.find("dup.csv, line 3"), std::string::npos) << m;
  EXPECT_NE(m.find("duplicate id 'a' (first at " + d.file("dup.csv") + ", line 2)"),
            std::string::npos)
      << m;

  write(d.file("short.csv"), "id,col,row,lon,lat,h\na,1,2,7,45\n");
  m = expect_error(d.file("short.csv"));
  EXPECT_NE(m.find("short.csv, line 2"), std::string::npos) << m;
  EXPECT_NE(m.find("expected 6 fields"), std::string::npos) << m;

  write(d.file("out.csv"), "id,col,row,lon,lat,h\na,1,2,7,45,100\nfar,1,-90,7,45,100\n");
  GcpReadOptions box;
  box.image_box = ImageBox{0, 100, 0, 100};
  m = expect_error(d.file("out.csv"), box);
  EXPECT_NE(m.find("out.csv, line 3"), std::string::npos) << m;
  EXPECT_NE(m.find("'far' at pixel (1, -90) is outside the image"), std::string::npos) << m;
  box.allow_outside = true;
  EXPECT_EQ(read_gcps(d.file("out.csv"), box).size(), 2u);

  write(d.file("crs.csv"), "col,row,x,y,z\n1,2,500000,5000000,100\n");
  GcpReadOptions crs;
  crs.srs = "EPSG:999999";
  m = expect_error(d.file("crs.csv"), crs);
  EXPECT_NE(m.find("PROJ does not know the CRS 'EPSG:999999'"), std::string::npos) << m;

  write(d.file("bad.geojson"), R"({"type":"FeatureCollection","features":[
    {"type":"Feature","properties":{"ji":[1]},"geometry":{"type":"Point","coordinates":[7,45,1]}}]})");
  m = expect_error(d.file("bad.geojson"));
  EXPECT_NE(m.find("bad.geojson, feature 0, key properties.ji"), std::string::npos) << m;
}

// ---- the commands ------------------------------------------------------

std::string cli(const std::string& args) {
  return std::string(RFM_CLI) + " " + args;
}

TEST(GcpCommands, BadGcpFilesExitWithTheMessage) {
  TempDir d;
  const std::string src = shared_data("rpc/rpcm/rpc_IKONOS.txt");
  write(d.file("nan.csv"), "id,col,row,lon,lat,h\na,1,2,7,45,100\nb,1,2,7,4x5,100\n");
  std::string out;
  int rc = run_command(
      cli("refine " + src + " --gcps " + d.file("nan.csv") + " -o " + d.file("o.RPB")), &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("nan.csv, line 3, column lat: expected a number, found '4x5'"),
            std::string::npos)
      << out;
  rc = run_command(cli("fit --gcps " + d.file("nan.csv") + " -o " + d.file("o.RPB")), &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("line 3, column lat"), std::string::npos) << out;
  write(d.file("nocol.csv"), "id,col,lon,lat,h\na,1,7,45,100\n");
  rc = run_command(
      cli("refine " + src + " --gcps " + d.file("nocol.csv") + " -o " + d.file("o.RPB")), &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("nocol.csv, line 1: missing pixel columns"), std::string::npos) << out;
  write(d.file("dup.csv"), "id,col,row,lon,lat,h\na,1,2,7,45,100\na,3,4,7.1,45,100\n");
  rc = run_command(cli("fit --gcps " + d.file("dup.csv") + " -o " + d.file("o.RPB")), &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("dup.csv, line 3: duplicate id 'a'"), std::string::npos) << out;
  // GCPs outside the RPC's image domain.
  write(d.file("far.csv"), "id,col,row,lon,lat,h\nfar,-5000,2,7,45,100\n");
  rc = run_command(cli("refine " + src + " --gcps " + d.file("far.csv") +
                       " --correction shift -o " + d.file("o.RPB")),
                   &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("far.csv, line 2: GCP 'far'"), std::string::npos) << out;
  EXPECT_NE(out.find("--allow-outside"), std::string::npos) << out;
  // Unknown CRS.
  write(d.file("xy.csv"), "col,row,x,y,z\n1,2,500000,5000000,100\n");
  rc = run_command(cli("refine " + src + " --gcps " + d.file("xy.csv") +
                       " --gcp-srs EPSG:999999 --correction shift -o " + d.file("o.RPB")),
                   &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("PROJ does not know the CRS 'EPSG:999999'"), std::string::npos) << out;
  // Usage errors: exit 2.
  rc = run_command(cli("refine " + src + " --gcps " + d.file("xy.csv") +
                       " --correction rotation -o " + d.file("o.RPB")),
                   &out);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(
      out.find("expected auto, shift, shift-drift, affine, radial or radial-k2, found 'rotation'"),
      std::string::npos)
      << out;
}

// GCPs imaged by `truth` at random places and heights of its domain.
void write_csv(const std::string& path, const RfmModel& truth, const AffineCorrection& a, int n,
               double sigma, unsigned seed) {
  const GroundBox b = truth.ground_domain();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::normal_distribution<double> noise(0.0, sigma);
  std::ostringstream os;
  os.precision(17);
  os << "id,col,row,lon,lat,h\n";
  const ImageBox ib = truth.image_domain();
  for (int i = 0; i < n;) {
    const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * u(rng),
                        b.min_lat + (b.max_lat - b.min_lat) * u(rng),
                        b.min_height + (b.max_height - b.min_height) * u(rng)};
    const ImagePoint p = corrected_ground_to_image(truth, a, g);
    if (p.col < ib.min_col || p.col > ib.max_col || p.row < ib.min_row || p.row > ib.max_row)
      continue;  // only points inside the image
    os << "p" << i << "," << p.col + noise(rng) << "," << p.row + noise(rng) << "," << g.lon << ","
       << g.lat << "," << g.height << "\n";
    ++i;
  }
  write(path, os.str());
}

TEST(GcpCommands, RefineAttachesAStandardRpcGdalUses) {
  TempDir d;
  const std::string src = shared_data("rpc/gdal_autotest/md_dg.RPB");
  const RfmModel source = read_model(src);
  AffineCorrection a;
  a.row = {1.0001, 2e-4, 3.3};
  a.col = {-1e-4, 0.9998, -2.1};
  write_csv(d.file("g.csv"), source, a, 8, 0.0, 5);
  rfm::test::write_blank_geotiff(d.file("scene.tif"), 16, 16);
  std::string out;
  const int rc = run_command(cli("refine " + src + " --gcps " + d.file("g.csv") +
                                 " --correction affine -o " + d.file("exact.json") + " --attach " +
                                 d.file("scene.tif") + " --report " + d.file("r.json")),
                             &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("refitted (separate denominators)"), std::string::npos) << out;
  const rfm::test::GdalRpcOracle gdal(rfm::test::gdal_rpc_domain(d.file("scene.tif")));
  const RfmModel exact = read_model(d.file("exact.json"));
  ASSERT_TRUE(exact.affine_correction.has_value());
  const GroundBox b = source.ground_domain();
  double worst = 0.0;
  for (int i = 0; i <= 10; ++i)
    for (int k = 0; k <= 4; ++k) {
      const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * i / 10.0,
                          b.max_lat - (b.max_lat - b.min_lat) * i / 10.0,
                          b.min_height + (b.max_height - b.min_height) * k / 4.0};
      ImagePoint p;
      ASSERT_TRUE(gdal.ground_to_image(g, p));
      const ImagePoint q = corrected_ground_to_image(source, a, g);
      worst = std::max(worst, std::hypot(p.col - q.col, p.row - q.row));
    }
  EXPECT_LT(worst, 1e-3);
}

TEST(GcpCommands, FitFromGcpsWithAutoOrderAndCheckFraction) {
  TempDir d;
  const RfmModel truth = read_model(shared_data("rpc/rpcm/rpc_IKONOS.txt"));
  write_csv(d.file("g.csv"), truth, AffineCorrection{}, 120, 0.3, 9);
  std::string out;
  const int rc = run_command(cli("fit --gcps " + d.file("g.csv") +
                                 " --order auto --denominator auto --check-fraction 0.25 -o " +
                                 d.file("fit.RPB") + " --report " + d.file("r.json")),
                             &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("120 GCPs read"), std::string::npos) << out;
  EXPECT_NE(out.find("90 control, 30 check"), std::string::npos) << out;
  EXPECT_NE(out.find("Cross-validation"), std::string::npos) << out;
  EXPECT_NE(out.find("chosen by cross-validation"), std::string::npos) << out;
  const RfmModel fit = read_model(d.file("fit.RPB"));
  EXPECT_GT(fit.err_rand, 0.0);  // from the check points
  const GroundBox b = truth.ground_domain();
  double s2 = 0.0;
  int n = 0;
  for (int i = 1; i < 10; ++i)
    for (int j = 1; j < 10; ++j)
      for (int k = 1; k < 4; ++k) {
        const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * (0.05 + 0.9 * i / 10.0),
                            b.min_lat + (b.max_lat - b.min_lat) * (0.05 + 0.9 * j / 10.0),
                            b.min_height + (b.max_height - b.min_height) * (0.05 + 0.9 * k / 4.0)};
        const ImagePoint p = ground_to_image(fit, g), q = ground_to_image(truth, g);
        s2 += (p.col - q.col) * (p.col - q.col) + (p.row - q.row) * (p.row - q.row);
        n += 2;
      }
  const double rms = std::sqrt(s2 / n);
  std::printf("rfm fit --gcps: 90 GCPs at 0.3 px, RMS vs the IKONOS RPC %.4f px\n", rms);
  EXPECT_LT(rms, 0.15);
}

}  // namespace

namespace {

TEST(GcpCommands, QuickBirdRefineReportsTheLeaveOneOutGain) {
  TempDir d;
  const std::string dir = rfm::test::shared_data("rpc/orthority/");
  std::string out;
  const int rc = rfm::test::run_command(
      std::string(RFM_CLI) + " refine " + dir + "qb2_basic1b.tif --gcps " + dir +
          "gcps.geojson --correction shift -o " + d.file("qb.RPB") + " --json 2>/dev/null",
      &out);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  const double before = j["residuals"]["loo_before"]["rms_px"].get<double>();
  const double after = j["residuals"]["loo_after"]["rms_px"].get<double>();
  std::printf("QuickBird via rfm refine: leave-one-out RMS %.3f -> %.3f px\n", before, after);
  EXPECT_GT(before, 2.0);
  EXPECT_LT(after, 0.2 * before);
  EXPECT_EQ(j["standard_rpc"]["method"], "exact: shift folded into LINE_OFF/SAMP_OFF");
  // The written RPB is the vendor RPC moved by the shift.
  const rfm::RfmModel vendor = rfm::read_model(dir + "qb2_basic1b.tif");
  const rfm::RfmModel refined = rfm::read_model(d.file("qb.RPB"));
  EXPECT_NEAR(refined.norm.line_off - vendor.norm.line_off,
              -j["correction"]["row"][2].get<double>(), 1e-9);
  EXPECT_EQ(refined.line_num, vendor.line_num);
}

}  // namespace
