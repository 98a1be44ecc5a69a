// rfm ortho and the plugin gdal_RFM.so against GDAL's own tools: the same
// grid and pixels as gdalwarp -rpc -to RPC_DEM, the warped VRT read by
// gdal_translate/gdalinfo/gdalwarp, overviews, multi-threaded warps, and bad
// inputs that leave nothing behind.
#include <cpl_conv.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <gdalwarper.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/gdal_rfm_transformer.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;
namespace fs = std::filesystem;

std::string sample(const std::string& name) {
  return std::string(RFM_SOURCE_DIR) + "/samples/ortho/" + name;
}
// Every GDAL program of these tests loads the plugin from the build tree.
const std::string kEnv = std::string("GDAL_DRIVER_PATH=") + RFM_PLUGIN_DIR + " ";
using test::kCli;
// A grid over the scene (EPSG:4326), 750 x 350 pixels of 2e-5 degrees.
const std::string kTe = "-te 6.9925 44.9965 7.0075 45.0035";
const std::string kTr = "-tr 0.00002 0.00002";
constexpr double kGt[6] = {6.9925, 2e-5, 0.0, 45.0035, 0.0, -2e-5};
constexpr int kW = 750, kH = 350;

struct Raster {
  int width = 0, height = 0;
  std::array<double, 6> gt{};
  std::vector<double> v;
};

Raster read_raster(const std::string& path) {
  Raster r;
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return r;
  r.width = GDALGetRasterXSize(ds);
  r.height = GDALGetRasterYSize(ds);
  GDALGetGeoTransform(ds, r.gt.data());
  r.v.resize(static_cast<std::size_t>(r.width) * r.height);
  if (GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, r.width, r.height, r.v.data(), r.width,
                   r.height, GDT_Float64, 0, 0) != CE_None)
    r.v.clear();
  GDALClose(ds);
  return r;
}

std::size_t count_different(const Raster& a, const Raster& b) {
  EXPECT_EQ(a.v.size(), b.v.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.v.size(), b.v.size()); ++i) n += a.v[i] != b.v[i];
  return n;
}

std::size_t count_nonzero(const Raster& a) {
  std::size_t n = 0;
  for (double v : a.v) n += v != 0;
  return n;
}

int run(const std::string& command, std::string* out = nullptr) {
  return test::run_command(kEnv + command, out);
}

std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Plugin, GdalLoadsItFromTheDriverPath) {
  std::string out;
  ASSERT_EQ(run("gdalinfo --format RFM", &out), 0) << out;
  EXPECT_NE(out.find("Short Name: RFM"), std::string::npos) << out;
}

// Standard RPC + DEM: rfm ortho and gdalwarp -rpc -to RPC_DEM= on one grid.
struct Grid {
  std::string srs, te, tr;
  std::array<double, 6> gt;
  int w, h;
};

void compare_with_gdalwarp(const Grid& grid) {
  GDALAllRegister();
  const int width = grid.w, height = grid.h;
  const std::string te_args = grid.te + " -t_srs " + grid.srs, tr_args = grid.tr;
  test::TempDir dir;
  const std::string dem = sample("ortho_dem.tif"), image = sample("ortho_image.tif");
  std::string out;
  ASSERT_EQ(run("gdalwarp -q -rpc -to RPC_DEM=" + dem + " " + te_args + " " + tr_args +
                    " -r near " + image + " " + dir.file("gdalwarp.tif"),
                &out),
            0)
      << out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("rfm.tif") + " --dem " + dem + " " +
                    te_args + " " + tr_args + " -r near -q",
                &out),
            0)
      << out;
  const Raster g = read_raster(dir.file("gdalwarp.tif")), r = read_raster(dir.file("rfm.tif"));
  ASSERT_EQ(g.width, width);
  ASSERT_EQ(g.height, height);
  ASSERT_EQ(r.width, g.width);
  ASSERT_EQ(r.height, g.height);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.gt[i], g.gt[i], 1e-9 * std::fabs(g.gt[i])) << i;

  // The mapped source coordinates of every output pixel centre: GDAL's
  // GenImgProj(RPC, RPC_DEM) and ours, exact and approximated.
  GDALDatasetH src = GDALOpen(image.c_str(), GA_ReadOnly);
  ASSERT_NE(src, nullptr);
  const std::string dem_opt = "RPC_DEM=" + dem;
  const std::string dst_opt = "DST_SRS=" + grid.srs;
  const char* to[] = {"METHOD=RPC", dem_opt.c_str(), dst_opt.c_str(), nullptr};
  void* gdal_t = GDALCreateGenImgProjTransformer2(src, nullptr, const_cast<char**>(to));
  ASSERT_NE(gdal_t, nullptr);
  double gt[6];
  std::copy(grid.gt.begin(), grid.gt.end(), gt);
  GDALSetGenImgProjTransformerDstGeoTransform(gdal_t, gt);
  RfmTransformerOptions o;
  o.heights.dem_path = dem;
  const RfmTransformer rfm_t(read_model(image), o);
  OGRSpatialReferenceH wgs = OSRNewSpatialReference(nullptr);
  OSRSetFromUserInput(wgs, grid.srs.c_str());
  char* wkt = nullptr;
  OSRExportToWkt(wgs, &wkt);
  const std::array<double, 6> gta = grid.gt;
  GDALTransformerFunc fe = nullptr, fa = nullptr;
  void* exact = create_ortho_transformer(rfm_t, wkt, gta, 0.0, 16, &fe);
  void* approx = create_ortho_transformer(rfm_t, wkt, gta, 0.01, 16, &fa);
  GDALTransformerFunc ft = nullptr;
  void* terrain = create_ortho_transformer(rfm_t, wkt, gta, 0.01, 16, &ft, true);
  CPLFree(wkt);
  OSRDestroySpatialReference(wgs);

  std::size_t valid = 0, agree = 0, compared = 0, mismatched = 0;
  double worst_gdal = 0, worst_approx = 0;
  std::vector<double> gx(width), gy(width), gz(width), ex(width), ey(width), ez(width), ax(width),
      ay(width), az(width);
  std::vector<double> tx(width), ty(width), tz(width);
  std::vector<int> gs(width), es(width), as(width), ts(width);
  double worst_terrain = 0;
  for (int row = 0; row < height; ++row) {
    for (int c = 0; c < width; ++c) {
      gx[c] = ex[c] = ax[c] = c + 0.5;
      gy[c] = ey[c] = ay[c] = row + 0.5;
      gz[c] = ez[c] = az[c] = 0;
      tx[c] = c + 0.5, ty[c] = row + 0.5, tz[c] = 0;
    }
    ft(terrain, TRUE, width, tx.data(), ty.data(), tz.data(), ts.data());
    GDALGenImgProjTransform(gdal_t, TRUE, width, gx.data(), gy.data(), gz.data(), gs.data());
    fe(exact, TRUE, width, ex.data(), ey.data(), ez.data(), es.data());
    fa(approx, TRUE, width, ax.data(), ay.data(), az.data(), as.data());
    for (int c = 0; c < width; ++c) {
      ASSERT_EQ(es[c], as[c]);
      if (!es[c] || !gs[c]) continue;
      worst_approx = std::max(worst_approx, std::hypot(ax[c] - ex[c], ay[c] - ey[c]));
      EXPECT_EQ(ts[c], 1);
      worst_terrain = std::max(worst_terrain, std::hypot(tx[c] - ex[c], ty[c] - ey[c]));
      if (ex[c] < 0 || ey[c] < 0 || ex[c] >= 600 || ey[c] >= 400) continue;
      ++valid;
      const double d = std::hypot(gx[c] - ex[c], gy[c] - ey[c]);
      worst_gdal = std::max(worst_gdal, d);
      if (d > 0.01) continue;
      ++agree;
      // Nearest may legitimately flip within 0.02 px of a pixel edge.
      auto edge = [](double v) { return std::fabs(v - std::round(v)); };
      if (edge(ex[c]) < 0.02 || edge(ey[c]) < 0.02) continue;
      ++compared;
      const std::size_t i = static_cast<std::size_t>(row) * width + c;
      mismatched += g.v[i] != r.v[i];
    }
  }
  GDALDestroyGenImgProjTransformer(gdal_t);
  GDALDestroyTransformer(exact);
  GDALDestroyTransformer(approx);
  GDALDestroyTransformer(terrain);
  GDALClose(src);
  std::printf(
      "valid %zu, agree within 0.01 px %zu, compared %zu, mismatched %zu, "
      "max |ours - GDAL| %.3g px, max |approx - exact| %.3g px (terrain mode %.3g px)\n",
      valid, agree, compared, mismatched, worst_gdal, worst_approx, worst_terrain);
  EXPECT_GT(valid, static_cast<std::size_t>(width * height / 2));
  EXPECT_GT(agree, valid * 99 / 100);
  EXPECT_GT(compared, valid * 9 / 10);
  EXPECT_EQ(mismatched, 0u);
  EXPECT_LE(worst_approx, 0.01);  // the default geometric accuracy, everywhere
  EXPECT_LE(worst_terrain, 0.01);
  EXPECT_LT(worst_gdal, 0.05);
}

TEST(Ortho, SameGridAndPixelsAsGdalwarpRpcDemInLonLat) {
  compare_with_gdalwarp(
      {"EPSG:4326", kTe, kTr, {kGt[0], kGt[1], kGt[2], kGt[3], kGt[4], kGt[5]}, kW, kH});
}

TEST(Ortho, SameGridAndPixelsAsGdalwarpRpcDemInUtm) {
  compare_with_gdalwarp({"EPSG:32632",
                         "-te 341800 4984100 342800 4984900",
                         "-tr 2 2",
                         {341800, 2, 0, 4984900, 0, -2},
                         500,
                         400});
}

struct AffineOutputs {
  test::TempDir dir;
  std::string vrt, tif;
};

// The affine-corrected model: the warped VRT and the GeoTIFF of rfm ortho.
TEST(Ortho, AffineCorrectedVrtMatchesGeoTiffInEveryGdalProgram) {
  GDALAllRegister();
  test::TempDir dir;
  const std::string common = " --model " + sample("ortho_affine.json") + " --dem " +
                             sample("ortho_dem.tif") + " " + kTe + " " + kTr + " -q";
  const std::string image = sample("ortho_image.tif");
  std::string out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("a.tif") + common, &out), 0) << out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("a.vrt") + common + " -of VRT", &out), 0)
      << out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("plain.tif") + " --dem " +
                    sample("ortho_dem.tif") + " " + kTe + " " + kTr + " -q",
                &out),
            0);
  // gdalinfo opens it without a warning or error.
  ASSERT_EQ(run("gdalinfo " + dir.file("a.vrt"), &out), 0) << out;
  EXPECT_EQ(out.find("Warning"), std::string::npos) << out;
  EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
  EXPECT_NE(out.find("Size is 750, 350"), std::string::npos) << out;
  ASSERT_EQ(run("gdal_translate -q " + dir.file("a.vrt") + " " + dir.file("t.tif"), &out), 0)
      << out;
  const Raster a = read_raster(dir.file("a.tif")), t = read_raster(dir.file("t.tif"));
  ASSERT_EQ(t.width, kW);
  EXPECT_EQ(count_different(a, t), 0u);
  EXPECT_GT(count_nonzero(a), a.v.size() / 2);
  // The correction matters: the plain RFM gives another picture.
  EXPECT_GT(count_different(a, read_raster(dir.file("plain.tif"))), a.v.size() / 20);
  // gdalwarp takes the VRT as input (onto the same grid: the same pixels).
  ASSERT_EQ(
      run("gdalwarp -q " + kTe + " " + kTr + " " + dir.file("a.vrt") + " " + dir.file("w.tif"),
          &out),
      0)
      << out;
  EXPECT_EQ(count_different(a, read_raster(dir.file("w.tif"))), 0u);
  // Multi-threaded warps (the transformer is cloned through its XML).
  ASSERT_EQ(
      run(kCli + " ortho " + image + " " + dir.file("m.tif") + common + " -multi -wo NUM_THREADS=2",
          &out),
      0)
      << out;
  EXPECT_EQ(count_different(a, read_raster(dir.file("m.tif"))), 0u);
  ASSERT_EQ(run("gdalwarp -q -multi -wo NUM_THREADS=2 " + kTe + " " + kTr + " " +
                    dir.file("a.vrt") + " " + dir.file("wm.tif"),
                &out),
            0)
      << out;
  EXPECT_EQ(count_different(a, read_raster(dir.file("wm.tif"))), 0u);
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("m.vrt") + common +
                    " -of VRT -wo NUM_THREADS=2",
                &out),
            0)
      << out;
  ASSERT_EQ(run("gdal_translate -q " + dir.file("m.vrt") + " " + dir.file("mt.tif"), &out), 0)
      << out;
  EXPECT_EQ(count_different(a, read_raster(dir.file("mt.tif"))), 0u);
}

// Overviews: gdaladdo on the source, then gdal_translate -outsize through the
// VRT uses the source overview with the transformer's CreateSimilar.
TEST(Ortho, VrtOverviewsWarpTheSourceOverview) {
  GDALAllRegister();
  test::TempDir dir;
  const std::string img = dir.file("img.tif");
  std::string out;
  ASSERT_EQ(run("gdal_translate -q " + sample("ortho_image.tif") + " " + img, &out), 0) << out;
  // Averaged overviews hold values (edges of squares) that decimating the
  // full resolution image never gives.
  ASSERT_EQ(run("gdaladdo -q -r average " + img + " 2", &out), 0) << out;
  ASSERT_EQ(run(kCli + " ortho " + img + " " + dir.file("a.vrt") + " --model " +
                    sample("ortho_affine.json") + " --dem " + sample("ortho_dem.tif") + " " + kTe +
                    " " + kTr + " -of VRT -q",
                &out),
            0)
      << out;
  ASSERT_EQ(run("gdalinfo " + dir.file("a.vrt"), &out), 0) << out;
  EXPECT_NE(out.find("Overviews: 375x175"), std::string::npos) << out;
  ASSERT_EQ(run("gdal_translate -q -outsize 50% 50% " + dir.file("a.vrt") + " " + dir.file("o.tif"),
                &out),
            0)
      << out;
  const Raster o = read_raster(dir.file("o.tif"));
  ASSERT_EQ(o.width, kW / 2);
  ASSERT_EQ(o.height, kH / 2);

  // Expected: the overview level itself, warped with similar(2, 2) onto the
  // half-resolution grid.
  ASSERT_EQ(run("gdal_translate -q -oo OVERVIEW_LEVEL=0 " + img + " " + dir.file("ovr.tif"), &out),
            0)
      << out;
  RfmTransformerOptions topt;
  topt.heights.dem_path = sample("ortho_dem.tif");
  const RfmTransformer full(read_model(sample("ortho_affine.json")), topt);
  const auto half = full.similar(2.0, 2.0);
  OGRSpatialReferenceH wgs = OSRNewSpatialReference(nullptr);
  OSRSetFromUserInput(wgs, "EPSG:4326");
  char* wkt = nullptr;
  OSRExportToWkt(wgs, &wkt);
  const std::array<double, 6> gt2{kGt[0], 2 * kGt[1], 0.0, kGt[3], 0.0, 2 * kGt[5]};
  GDALTransformerFunc f = nullptr;
  void* targ = create_ortho_transformer(*half, wkt, gt2, 0.0, 16, &f);
  GDALDatasetH src = GDALOpen(dir.file("ovr.tif").c_str(), GA_ReadOnly);
  ASSERT_NE(src, nullptr);
  EXPECT_EQ(GDALGetRasterXSize(src), 300);
  GDALDatasetH dst =
      GDALCreate(GDALGetDriverByName("MEM"), "", kW / 2, kH / 2, 1, GDT_Byte, nullptr);
  double g2[6] = {gt2[0], gt2[1], gt2[2], gt2[3], gt2[4], gt2[5]};
  GDALSetGeoTransform(dst, g2);
  GDALSetProjection(dst, wkt);
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->hSrcDS = src;
  wo->hDstDS = dst;
  wo->nBandCount = 1;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  wo->panSrcBands[0] = wo->panDstBands[0] = 1;
  wo->pfnTransformer = f;
  wo->pTransformerArg = targ;
  GDALWarpOperationH op = GDALCreateWarpOperation(wo);
  ASSERT_EQ(GDALChunkAndWarpImage(op, 0, 0, kW / 2, kH / 2), CE_None);
  GDALDestroyWarpOperation(op);
  Raster e;
  e.width = kW / 2;
  e.height = kH / 2;
  e.v.resize(static_cast<std::size_t>(e.width) * e.height);
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(dst, 1), GF_Read, 0, 0, e.width, e.height, e.v.data(),
                         e.width, e.height, GDT_Float64, 0, 0),
            CE_None);
  GDALDestroyWarpOptions(wo);
  GDALDestroyTransformer(targ);
  GDALClose(dst);
  GDALClose(src);
  CPLFree(wkt);
  OSRDestroySpatialReference(wgs);
  const std::size_t diff = count_different(o, e), nonzero = count_nonzero(e);
  std::printf("overview: %zu of %zu pixels differ from the warped overview level\n", diff,
              e.v.size());
  EXPECT_GT(nonzero, e.v.size() / 2);
  // Only nearest-neighbour flips at pixel edges (0.01 px approximation).
  EXPECT_LT(diff, e.v.size() / 500);
}

void expect_failure_leaves_nothing(const std::string& args, const std::string& dir,
                                   const std::vector<std::string>& expected_in_message) {
  const std::vector<std::string> before = listing(dir);
  std::string out;
  const int rc = run(kCli + " ortho " + args, &out);
  EXPECT_EQ(rc, 1) << out;
  for (const std::string& s : expected_in_message)
    EXPECT_NE(out.find(s), std::string::npos) << "missing '" << s << "' in: " << out;
  EXPECT_EQ(listing(dir), before) << "files left behind";
}

TEST(Ortho, BadInputsAreClearErrorsAndLeaveNothingBehind) {
  test::TempDir dir;
  std::string out;
  const std::string image = sample("ortho_image.tif"), dem = sample("ortho_dem.tif");
  // A DEM that covers only a corner of the footprint.
  ASSERT_EQ(
      run("gdal_translate -q -srcwin 0 0 40 30 " + dem + " " + dir.file("small_dem.tif"), &out), 0)
      << out;
  expect_failure_leaves_nothing(
      image + " " + dir.file("o.tif") + " --dem " + dir.file("small_dem.tif") + " -q", dir.path(),
      {"small_dem.tif", "the DEM does not cover the image footprint",
       "passes outside it (near lon"});
  // An output area far from the model's domain.
  expect_failure_leaves_nothing(
      image + " " + dir.file("o.tif") + " --height 500 -te 10 10 10.01 10.01 -tr 0.0001 0.0001 -q",
      dir.path(), {"ground domain", "misses the output area"});
  // An unreadable image.
  { std::ofstream(dir.file("broken.tif")) << "this is not an image\n"; }
  expect_failure_leaves_nothing(
      dir.file("broken.tif") + " " + dir.file("o.tif") + " --height 500 -q", dir.path(),
      {"broken.tif", "cannot open"});
  // An image without a model.
  test::write_blank_geotiff(dir.file("blank.tif"), 20, 10);
  expect_failure_leaves_nothing(
      dir.file("blank.tif") + " " + dir.file("o.tif") + " --height 500 -q", dir.path(),
      {"blank.tif", "--model"});
  // An existing output is kept without -overwrite, replaced with it.
  { std::ofstream(dir.file("keep.tif")) << "keep"; }
  expect_failure_leaves_nothing(image + " " + dir.file("keep.tif") + " --height 500 -q", dir.path(),
                                {"keep.tif", "-overwrite"});
  EXPECT_EQ(test::run_command("cat " + dir.file("keep.tif"), &out), 0);
  EXPECT_EQ(out, "keep");
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("keep.tif") + " --height 500 -q " +
                    "-overwrite",
                &out),
            0)
      << out;
  EXPECT_EQ(read_raster(dir.file("keep.tif")).width > 0, true);
  // A usage error (exit code 2) names what is missing.
  EXPECT_EQ(run(kCli + " ortho " + image + " " + dir.file("x.tif"), &out), 2);
  EXPECT_NE(out.find("--dem DEM or --height H"), std::string::npos) << out;
}

// A model whose ground CRS is UTM 32N (JSON "ground_crs"): GeoTIFF and VRT
// agree, and the picture is there.
TEST(Ortho, ModelInAProjectedGroundCrs) {
  GDALAllRegister();
  test::TempDir dir;
  std::string zeros16;
  for (int i = 0; i < 16; ++i) zeros16 += ", 0";
  {
    std::ofstream(dir.file("utm.json"))
        << R"({"format": "rfm-model", "version": 1, "ground_crs": "EPSG:32632",
      "pixel_convention": "rpc00b-center",
      "normalization": {"line_off": 199.5, "samp_off": 299.5, "lat_off": 4984896.17,
        "lon_off": 342369.36, "height_off": 500, "line_scale": 200, "samp_scale": 300,
        "lat_scale": 400, "lon_scale": 600, "height_scale": 500},
      "line_num_coeff": [0, 0, -1, 0.05)"
        << zeros16 << R"(], "line_den_coeff": [1, 0, 0, 0)" << zeros16
        << R"(], "samp_num_coeff": [0, 1, 0, 0.15)" << zeros16
        << R"(], "samp_den_coeff": [1, 0.01, 0, 0)" << zeros16 << "]}";
  }
  const std::string args = " --model " + dir.file("utm.json") + " --dem " +
                           sample("ortho_dem.tif") + " -t_srs EPSG:32632 -tr 2 2 -q";
  const std::string image = sample("ortho_image.tif");
  std::string out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("u.tif") + args, &out), 0) << out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("u.vrt") + args + " -of VRT", &out), 0)
      << out;
  ASSERT_EQ(run("gdal_translate -q " + dir.file("u.vrt") + " " + dir.file("v.tif"), &out), 0)
      << out;
  const Raster a = read_raster(dir.file("u.tif"));
  EXPECT_NEAR(a.width, 600, 10);  // 2 m pixels over a 1200 m x 800 m footprint
  EXPECT_NEAR(a.height, 400, 10);
  EXPECT_GT(count_nonzero(a), a.v.size() * 8 / 10);
  EXPECT_EQ(count_different(a, read_raster(dir.file("v.tif"))), 0u);
}

TEST(Ortho, QgisRendersTheWarpedVrt) {
  if (test::run_command("QT_QPA_PLATFORM=offscreen /usr/bin/python3 -c 'import qgis.core'") != 0)
    GTEST_SKIP() << "python3-qgis is not installed (apt-get install python3-qgis); not rendering";
  test::TempDir dir;
  std::string out;
  const std::string args =
      " --model " + sample("ortho_affine.json") + " --dem " + sample("ortho_dem.tif") + " -q";
  const std::string image = sample("ortho_image.tif");
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("a.vrt") + args + " -of VRT", &out), 0)
      << out;
  ASSERT_EQ(run(kCli + " ortho " + image + " " + dir.file("a.tif") + args, &out), 0) << out;
  ASSERT_EQ(run("QT_QPA_PLATFORM=offscreen /usr/bin/python3 " + std::string(RFM_SOURCE_DIR) +
                    "/tests/qgis_render.py " + dir.file("a.vrt") + " " + dir.file("a.png") + " " +
                    dir.file("a.tif"),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("rendered"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir.file("a.png")));
  // Without the plugin QGIS cannot open it: the test above did need it.
  EXPECT_NE(test::run_command("GDAL_DRIVER_PATH=/nonexistent QT_QPA_PLATFORM=offscreen "
                              "/usr/bin/python3 " +
                                  std::string(RFM_SOURCE_DIR) + "/tests/qgis_render.py " +
                                  dir.file("a.vrt") + " " + dir.file("b.png"),
                              &out),
            0);
  EXPECT_NE(out.find("RFMApproxTransformer"), std::string::npos) << out;
}

// --json prints the output path as a JSON string: a quote or a backslash in
// it used to give invalid JSON (the path was printed as it is).
TEST(Ortho, JsonSummaryQuotesTheOutputPath) {
  test::TempDir dir;
  const std::string target = dir.file("a\"b\\c.tif");
  std::string out;
  ASSERT_EQ(
      run(kCli + " ortho " + sample("ortho_image.tif") + " '" + target + "' --model " +
              sample("ortho_image.RPB") + " --height 650 " + kTe + " -tr 0.0002 0.0002 --json",
          &out),
      0)
      << out;
  const std::size_t brace = out.find('{');
  ASSERT_NE(brace, std::string::npos) << out;
  const nlohmann::json summary = nlohmann::json::parse(out.substr(brace));
  EXPECT_EQ(summary["output"].get<std::string>(), target);
  EXPECT_EQ(summary["width"].get<int>(), 75);
  EXPECT_EQ(summary["height"].get<int>(), 35);
  EXPECT_TRUE(fs::exists(target));
}

}  // namespace
