// rfm ortho with gdalwarp's options, each against gdalwarp -rpc -to RPC_DEM
// on the same inputs and grid:
// * -of VRT of a plain RPC00B model stores GDAL's own GenImgProj(RPC,
//   RPC_DEM) transformer: read back, it equals gdalwarp -of VRT's output
//   exactly (same transformer, same approximation, same warp options), and
//   it opens without the plugin. (GDAL's own GeoTIFF and VRT differ in a few
//   pixels: the approximation runs over other chunks.)
// * the GeoTIFF (and the other drivers) warps with rfm's transformer: the
//   same grid, bands, types, nodata and colours as gdalwarp; pixels equal
//   but for those whose source position lies within GDAL's and rfm's
//   mapping difference (< 0.05 px, ortho_test.cpp) of a pixel edge.
#include <gdal.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/test_data.hpp"

namespace {

using rfm::test::kCli;
using rfm::test::run_command;
namespace fs = std::filesystem;

std::string sample(const std::string& name) {
  return std::string(RFM_SOURCE_DIR) + "/samples/ortho/" + name;
}
const std::string kPluginEnv = std::string("GDAL_DRIVER_PATH=") + RFM_PLUGIN_DIR + " ";
// No plugin at all: an empty driver folder.
const std::string kNoPluginEnv = "GDAL_DRIVER_PATH=/nonexistent-rfm-plugins ";
const std::string kGrid = "-te 6.9925 44.9965 7.0075 45.0035 -tr 0.00002 0.00002";

struct Raster {
  bool opened = false;
  int width = 0, height = 0, bands = 0;
  std::array<double, 6> gt{};
  std::vector<GDALDataType> types;
  std::vector<std::string> nodata;  ///< "" when none
  std::vector<GDALColorInterp> colours;
  std::vector<std::string> metadata;  ///< the dataset's, default domain
  std::vector<double> v;              ///< all bands, band after band
};

Raster read_raster(const std::string& path) {
  Raster r;
  GDALAllRegister();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return r;
  r.opened = true;
  r.width = GDALGetRasterXSize(ds);
  r.height = GDALGetRasterYSize(ds);
  r.bands = GDALGetRasterCount(ds);
  GDALGetGeoTransform(ds, r.gt.data());
  for (char** m = GDALGetMetadata(ds, nullptr); m && *m; ++m) r.metadata.push_back(*m);
  std::sort(r.metadata.begin(), r.metadata.end());
  const std::size_t n = static_cast<std::size_t>(r.width) * r.height;
  r.v.resize(n * r.bands);
  for (int b = 1; b <= r.bands; ++b) {
    GDALRasterBandH band = GDALGetRasterBand(ds, b);
    r.types.push_back(GDALGetRasterDataType(band));
    int has = 0;
    const double nd = GDALGetRasterNoDataValue(band, &has);
    std::ostringstream s;
    if (has) s << nd;
    r.nodata.push_back(s.str());
    r.colours.push_back(GDALGetRasterColorInterpretation(band));
    if (GDALRasterIO(band, GF_Read, 0, 0, r.width, r.height, r.v.data() + n * (b - 1), r.width,
                     r.height, GDT_Float64, 0, 0) != CE_None)
      r.v.clear();
  }
  GDALClose(ds);
  return r;
}

// Everything but the pixels is equal; returns the count of values that
// differ by more than `tolerance` (0: any difference).
std::size_t compare(const Raster& want, const Raster& got, const std::string& what,
                    bool details = true, double tolerance = 0.0) {
  EXPECT_TRUE(want.opened && got.opened) << what;
  EXPECT_EQ(got.width, want.width) << what;
  EXPECT_EQ(got.height, want.height) << what;
  EXPECT_EQ(got.bands, want.bands) << what;
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(got.gt[i], want.gt[i], 1e-9 * std::max(1.0, std::fabs(want.gt[i])))
        << what << " geotransform " << i;
  EXPECT_EQ(got.types, want.types) << what;
  EXPECT_EQ(got.nodata, want.nodata) << what;

  // Colours and metadata that drivers add themselves (ENVI, PNG, GTiff's
  // AREA_OR_POINT) are compared only between the same drivers.
  if (details) {
    EXPECT_EQ(got.colours, want.colours) << what;
    EXPECT_EQ(got.metadata, want.metadata) << what;
  }
  if (got.v.size() != want.v.size()) return std::max(got.v.size(), want.v.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < got.v.size(); ++i)
    n += !(std::fabs(got.v[i] - want.v[i]) <= tolerance ||
           (std::isnan(got.v[i]) && std::isnan(want.v[i])));
  return n;
}

int run(const std::string& command, std::string* out = nullptr) {
  return run_command(kPluginEnv + command, out);
}

struct OptionCase {
  const char* name;
  std::string args;  ///< for both programs
  /// The heights for rfm ortho (gdalwarp gets -to RPC_DEM=DEM unless the
  /// case gives -to itself).
  bool heights_in_args = false;
  /// The GeoTIFF may differ from gdalwarp's by more than `tolerance` in at
  /// most `fraction` of its values.
  double tolerance = 0.5, fraction = 0.01;
};

void PrintTo(const OptionCase& c, std::ostream* os) {
  *os << c.name;
}

class GdalwarpOption : public ::testing::TestWithParam<OptionCase> {};

TEST_P(GdalwarpOption, SameOutputAsGdalwarp) {
  const OptionCase& c = GetParam();
  rfm::test::TempDir dir;
  const std::string image = sample("ortho_image.tif"), dem = sample("ortho_dem.tif");
  const std::string gdal_heights = c.heights_in_args ? "" : " -to RPC_DEM=" + dem;
  const std::string rfm_heights = c.heights_in_args ? "" : " --dem " + dem;
  std::string out;
  // The GeoTIFF against gdalwarp's exact mapping: rfm's approximation stays
  // within -et of it (ortho_approx_bound_test.cpp), GDAL's ApproxTransformer
  // only checks midpoints of the image position, which DEM cell edges bend.
  ASSERT_EQ(run("gdalwarp -q -rpc -et 0" + gdal_heights + " " + c.args + " " + image + " " +
                    dir.file("g.tif"),
                &out),
            0)
      << out;
  // rfm's VRT holds GDAL's transformer, exact over a DEM (GDAL's
  // ApproxTransformer would miss -et there), approximated at -et 0.01 at a
  // constant height.
  const bool over_dem = c.args.find("RPC_HEIGHT=") == std::string::npos;
  ASSERT_EQ(run("gdalwarp -q -rpc -of VRT -et " + std::string(over_dem ? "0" : "0.01") +
                    gdal_heights + " " + c.args + " " + image + " " + dir.file("g.vrt"),
                &out),
            0)
      << out;
  ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("v.vrt") + rfm_heights + " " + c.args +
                    " -of VRT",
                &out),
            0)
      << out;
  ASSERT_EQ(
      run(kCli + " ortho -q " + image + " " + dir.file("r.tif") + rfm_heights + " " + c.args, &out),
      0)
      << out;
  const Raster g = read_raster(dir.file("g.tif"));
  ASSERT_TRUE(g.opened);
  ASSERT_GT(g.v.size(), 0u);
  // GDAL's transformer in the VRT: exactly gdalwarp's pixels.
  EXPECT_EQ(compare(read_raster(dir.file("g.vrt")), read_raster(dir.file("v.vrt")), "VRT"), 0u);
  // rfm's transformer: the mapping differs by < 0.05 px (ortho_test.cpp).
  // Values within 0.5 count as equal (fractions of an interpolated Float32).
  const std::size_t differ =
      compare(g, read_raster(dir.file("r.tif")), "GeoTIFF", true, c.tolerance);
  std::printf("%s: %zu of %zu values differ from gdalwarp's in the GeoTIFF\n", c.name, differ,
              g.v.size());
  EXPECT_LE(static_cast<double>(differ), c.fraction * static_cast<double>(g.v.size()));
}

INSTANTIATE_TEST_SUITE_P(
    Options, GdalwarpOption,
    ::testing::Values(
        OptionCase{"srcnodata", kGrid + " -srcnodata 90"},
        OptionCase{"srcnodata_none", kGrid + " -srcnodata None"},
        OptionCase{"dstnodata", kGrid + " -dstnodata 17"},
        OptionCase{"srcnodata_dstnodata", kGrid + " -srcnodata 200 -dstnodata 17"},
        OptionCase{"dstalpha", kGrid + " -dstalpha"},
        OptionCase{"dstalpha_dstnodata", kGrid + " -dstalpha -dstnodata 5"},
        OptionCase{"nomd", kGrid + " -nomd"},
        OptionCase{"ts", "-te 6.9925 44.9965 7.0075 45.0035 -ts 300 140"},
        OptionCase{"ts_width_only", "-te 6.99251 44.99651 7.00749 45.00349 -ts 300 0"},
        OptionCase{"ts_height_only", "-te 6.99251 44.99651 7.00749 45.00349 -ts 0 100"},
        OptionCase{"tap", "-te 6.99251 44.99651 7.00749 45.00349 -tr 0.00002 0.00002 -tap"},
        OptionCase{"ot_float32", kGrid + " -ot Float32 -r bilinear"},
        OptionCase{"ot_uint16", kGrid + " -ot UInt16 -dstnodata 65535"},
        OptionCase{"wm", kGrid + " -wm 1"},
        OptionCase{"te_srs",
                   "-t_srs EPSG:4326 -te 341800 4984100 342800 4984900 -te_srs EPSG:32632 -tr "
                   "0.00002 0.00002"},
        OptionCase{"t_srs_utm", "-t_srs EPSG:32632 -te 341800 4984100 342800 4984900 -tr 2 2"},
        OptionCase{"to_dem", kGrid + " -to RPC_DEM=" + sample("ortho_dem.tif"), true},
        OptionCase{"to_missing_value",
                   "-te 6.984 44.9965 7.0075 45.0035 -tr 0.00004 0.00004 -to RPC_DEM=" +
                       sample("ortho_dem.tif") + " -to RPC_DEM_MISSING_VALUE=500",
                   true},
        OptionCase{"to_height", kGrid + " -to RPC_HEIGHT=650", true},
        OptionCase{"co", kGrid + " -co COMPRESS=DEFLATE -co TILED=YES"},
        OptionCase{"wo", kGrid + " -wo NUM_THREADS=2"},
        OptionCase{"config", kGrid + " --config GDAL_CACHEMAX 32"},
        OptionCase{"r_near", kGrid + " -r near"}, OptionCase{"r_bilinear", kGrid + " -r bilinear"},
        OptionCase{"r_cubic", kGrid + " -r cubic"},
        OptionCase{"r_cubicspline", kGrid + " -r cubicspline"},
        OptionCase{"r_lanczos", kGrid + " -r lanczos"},
        OptionCase{"r_average", kGrid + " -r average"}, OptionCase{"r_rms", kGrid + " -r rms"},
        OptionCase{"r_mode", kGrid + " -r mode"}, OptionCase{"r_max", kGrid + " -r max"},
        OptionCase{"r_min", kGrid + " -r min"}, OptionCase{"r_med", kGrid + " -r med"},
        OptionCase{"r_q1", kGrid + " -r q1"}, OptionCase{"r_q3", kGrid + " -r q3"},
        // sum weighs by the footprint's area, which follows the mapping's
        // derivatives: median difference 0.13 (of 90..255), edges up to 27.
        OptionCase{"r_sum", kGrid + " -r sum", false, 2.0, 0.05}),
    [](const ::testing::TestParamInfo<OptionCase>& i) { return std::string(i.param.name); });

std::string checksum(const std::string& env, const std::string& path, int* rc) {
  std::string out;
  *rc = run_command(env + "gdalinfo -checksum " + path, &out);
  std::string sums;
  for (std::size_t at = out.find("Checksum="); at != std::string::npos;
       at = out.find("Checksum=", at + 1))
    sums += out.substr(at, out.find_first_of(" \n", at) - at) + " ";
  return sums;
}

// A plain RPC00B model: the VRT opens without the plugin, with gdalwarp's
// checksum; rfm's own GeoTIFF at -et 0 (the exact mapping) is compared too.
TEST(OrthoVrt, PlainRpcOpensWithoutThePlugin) {
  rfm::test::TempDir dir;
  const std::string image = sample("ortho_image.tif"), dem = sample("ortho_dem.tif");
  std::string out;
  ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("v.vrt") + " --dem " + dem + " " +
                    kGrid + " -of VRT --json",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("\"vrt_transformer\": \"RPC\""), std::string::npos) << out;
  std::ifstream in(dir.file("v.vrt"));
  const std::string vrt((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(vrt.find("<RPCTransformer>"), std::string::npos);
  EXPECT_EQ(vrt.find("RFM"), std::string::npos);
  // Over a DEM the VRT maps exactly, as gdalwarp's own VRT with RPC_DEM and
  // no -et: GDAL's ApproxTransformer is pixels off there.
  EXPECT_EQ(vrt.find("ApproxTransformer"), std::string::npos);
  ASSERT_EQ(run("gdalwarp -q -rpc -of VRT -to RPC_DEM=" + dem + " " + kGrid + " " + image + " " +
                    dir.file("g.vrt"),
                &out),
            0)
      << out;
  int rc = 0;
  const std::string without = checksum(kNoPluginEnv, dir.file("v.vrt"), &rc);
  ASSERT_EQ(rc, 0) << without;
  EXPECT_EQ(without, checksum(kNoPluginEnv, dir.file("g.vrt"), &rc));
  EXPECT_EQ(without, checksum(kPluginEnv, dir.file("v.vrt"), &rc));
  // gdal_translate of the VRT without the plugin: a GeoTIFF, same checksum.
  ASSERT_EQ(
      run_command(kNoPluginEnv + "gdal_translate -q " + dir.file("v.vrt") + " " + dir.file("t.tif"),
                  &out),
      0)
      << out;
  EXPECT_EQ(without, checksum(kNoPluginEnv, dir.file("t.tif"), &rc));
  std::printf("plain RPC VRT without the plugin: %s\n", without.c_str());
  // rfm's GeoTIFF, its own transformer: the same but for pixel-edge cases.
  ASSERT_EQ(
      run(kCli + " ortho -q " + image + " " + dir.file("r.tif") + " --dem " + dem + " " + kGrid,
          &out),
      0)
      << out;
  const std::size_t differ =
      compare(read_raster(dir.file("r.tif")), read_raster(dir.file("v.vrt")), "rfm GeoTIFF", false);
  std::printf("rfm GeoTIFF vs the VRT: %zu pixels differ; checksums %s / %s\n", differ,
              checksum(kNoPluginEnv, dir.file("r.tif"), &rc).c_str(), without.c_str());
  EXPECT_LE(differ, static_cast<std::size_t>(750 * 350 / 100));
  // The exact mapping (-et 0, no approximation anywhere): the VRT without
  // the plugin, rfm's GeoTIFF and gdalwarp's GeoTIFF have one checksum.
  for (const std::string f : {"e.vrt -of VRT", "e.tif"})
    ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file(f) + " --dem " + dem + " " + kGrid +
                      " -et 0",
                  &out),
              0)
        << out;
  ASSERT_EQ(run("gdalwarp -q -rpc -et 0 -to RPC_DEM=" + dem + " " + kGrid + " " + image + " " +
                    dir.file("ge.tif"),
                &out),
            0)
      << out;
  const std::string exact = checksum(kNoPluginEnv, dir.file("e.vrt"), &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(exact, checksum(kNoPluginEnv, dir.file("e.tif"), &rc));
  EXPECT_EQ(exact, checksum(kNoPluginEnv, dir.file("ge.tif"), &rc));
  std::printf("-et 0: VRT without the plugin %s, rfm GeoTIFF and gdalwarp GeoTIFF the same\n",
              exact.c_str());
  // --vrt-plugin asks for the plugin's transformer: then the plugin is needed.
  ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("p.vrt") + " --dem " + dem + " " +
                    kGrid + " -of VRT --vrt-plugin",
                &out),
            0)
      << out;
  checksum(kNoPluginEnv, dir.file("p.vrt"), &rc);
  EXPECT_NE(rc, 0);
  EXPECT_EQ(checksum(kPluginEnv, dir.file("p.vrt"), &rc),
            checksum(kNoPluginEnv, dir.file("r.tif"), &rc));
}

// The VRT, its source and its DEM moved together: with --vrt-relative-dem
// the VRT names the DEM relative to itself, and it opens from its new folder
// (GDAL 3.6 resolves the DEM path against the current directory), with the
// plugin's transformer as with GDAL's.
TEST(OrthoVrt, VrtAndDemMovedTogetherStillOpen) {
  rfm::test::TempDir dir;
  const fs::path a = fs::path(dir.path()) / "a";
  fs::create_directories(a);
  for (const char* f : {"ortho_image.tif", "ortho_image.RPB", "ortho_dem.tif", "ortho_affine.json"})
    fs::copy_file(sample(f), a / f);
  std::string out;
  const std::string common =
      " --dem " + (a / "ortho_dem.tif").string() + " " + kGrid + " -of VRT --vrt-relative-dem -q";
  ASSERT_EQ(run(kCli + " ortho " + (a / "ortho_image.tif").string() + " " +
                    (a / "rpc.vrt").string() + common,
                &out),
            0)
      << out;
  ASSERT_EQ(
      run(kCli + " ortho " + (a / "ortho_image.tif").string() + " " + (a / "rfm.vrt").string() +
              common + " --model " + (a / "ortho_affine.json").string(),
          &out),
      0)
      << out;
  std::ifstream in(a / "rpc.vrt");
  const std::string vrt((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(vrt.find("<DEMPath>ortho_dem.tif</DEMPath>"), std::string::npos) << vrt;
  int rc = 0;
  const std::string cd_a = "cd " + a.string() + " && ";
  const std::string rpc_sum = checksum(cd_a + kNoPluginEnv, "rpc.vrt", &rc);
  ASSERT_EQ(rc, 0) << rpc_sum;
  const std::string rfm_sum = checksum(cd_a + kPluginEnv, "rfm.vrt", &rc);
  ASSERT_EQ(rc, 0) << rfm_sum;
  const fs::path b = fs::path(dir.path()) / "moved" / "b";
  fs::create_directories(b.parent_path());
  fs::rename(a, b);
  const std::string cd_b = "cd " + b.string() + " && ";
  EXPECT_EQ(checksum(cd_b + kNoPluginEnv, "rpc.vrt", &rc), rpc_sum);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(checksum(cd_b + kPluginEnv, "rfm.vrt", &rc), rfm_sum);
  EXPECT_EQ(rc, 0);
  std::printf("moved: GDAL RPC VRT %s, plugin VRT %s\n", rpc_sum.c_str(), rfm_sum.c_str());
}

// -of COG: valid per GDAL's own validator, gdalwarp -of COG's grid.
TEST(OrthoFormats, CogIsValidPerGdal) {
  if (run_command(
          "/usr/bin/python3 -c 'import osgeo_utils.samples.validate_cloud_optimized_geotiff'") != 0)
    GTEST_FAIL() << "python3-gdal (osgeo_utils) is missing; scripts/install-deps.sh installs it";
  rfm::test::TempDir dir;
  const std::string image = sample("ortho_image.tif"), dem = sample("ortho_dem.tif");
  std::string out;
  ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("c.tif") + " --dem " + dem + " " +
                    kGrid + " -of COG -co COMPRESS=DEFLATE -dstalpha",
                &out),
            0)
      << out;
  ASSERT_EQ(
      run_command("/usr/bin/python3 -m osgeo_utils.samples.validate_cloud_optimized_geotiff " +
                      dir.file("c.tif"),
                  &out),
      0)
      << out;
  EXPECT_NE(out.find("is a valid cloud optimized GeoTIFF"), std::string::npos) << out;
  ASSERT_EQ(run("gdalwarp -q -rpc -et 0.01 -to RPC_DEM=" + dem + " " + kGrid +
                    " -of COG -co COMPRESS=DEFLATE -dstalpha " + image + " " + dir.file("g.tif"),
                &out),
            0)
      << out;
  const std::size_t differ =
      compare(read_raster(dir.file("g.tif")), read_raster(dir.file("c.tif")), "COG");
  EXPECT_LE(differ, static_cast<std::size_t>(2 * 750 * 350 / 100));
  // Nothing but the output is left behind.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path())) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"c.tif", "g.tif"}));
}

// Drivers that can only CreateCopy (PNG) and multi-file ones (ENVI): the
// files gdalwarp writes, the same pixels; --config reaches GDAL (no PAM
// side file with GDAL_PAM_ENABLED NO).
TEST(OrthoFormats, CreateCopyAndMultiFileDrivers) {
  rfm::test::TempDir dir;
  const std::string image = sample("ortho_image.tif"), dem = sample("ortho_dem.tif");
  std::string out;
  for (const std::string f : {"PNG", "ENVI"}) {
    const std::string ext = f == "PNG" ? ".png" : ".envi";
    ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("r" + ext) + " --dem " + dem + " " +
                      kGrid + " -of " + f + " -dstnodata 7",
                  &out),
              0)
        << out;
    ASSERT_EQ(run("gdalwarp -q -rpc -et 0.01 -to RPC_DEM=" + dem + " " + kGrid + " -of " + f +
                      " -dstnodata 7 " + image + " " + dir.file("g" + ext),
                  &out),
              0)
        << out;
    // gdalwarp leaves the colour interpretation of these formats undefined.
    const std::size_t differ =
        compare(read_raster(dir.file("g" + ext)), read_raster(dir.file("r" + ext)), f, false);
    EXPECT_LE(differ, static_cast<std::size_t>(750 * 350 / 100)) << f;
  }
  EXPECT_TRUE(fs::exists(dir.file("r.png.aux.xml")));
  EXPECT_TRUE(fs::exists(dir.file("r.hdr")));
  ASSERT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("n.png") + " --dem " + dem + " " +
                    kGrid + " -of PNG --config GDAL_PAM_ENABLED NO",
                &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir.file("n.png")));
  EXPECT_FALSE(fs::exists(dir.file("n.png.aux.xml")));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find("rfm-tmp"), std::string::npos) << e.path();
  // A driver that cannot write, and one that does not exist: usage errors.
  EXPECT_EQ(run(kCli + " ortho -q " + image + " " + dir.file("x.x") + " --dem " + dem +
                    " -of NOSUCHDRIVER",
                &out),
            2)
      << out;
  EXPECT_NE(out.find("NOSUCHDRIVER"), std::string::npos) << out;
}

}  // namespace

namespace {

// QGIS (headless) renders the plain-RPC VRT with no plugin anywhere, with
// the pixels GDAL reads from it.
TEST(OrthoVrt, QgisRendersThePlainRpcVrtWithoutThePlugin) {
  if (run_command("QT_QPA_PLATFORM=offscreen /usr/bin/python3 -c 'import qgis.core'") != 0)
    GTEST_SKIP() << "python3-qgis is not installed (scripts/install-deps.sh installs it)";
  rfm::test::TempDir dir;
  std::string out;
  ASSERT_EQ(run(kCli + " ortho -q " + sample("ortho_image.tif") + " " + dir.file("v.vrt") +
                    " --dem " + sample("ortho_dem.tif") + " " + kGrid + " -of VRT",
                &out),
            0)
      << out;
  ASSERT_EQ(
      run_command(kNoPluginEnv + "gdal_translate -q " + dir.file("v.vrt") + " " + dir.file("v.tif"),
                  &out),
      0)
      << out;
  ASSERT_EQ(run_command(kNoPluginEnv + "QT_QPA_PLATFORM=offscreen /usr/bin/python3 " +
                            std::string(RFM_SOURCE_DIR) + "/tests/qgis_render.py " +
                            dir.file("v.vrt") + " " + dir.file("v.png") + " " + dir.file("v.tif"),
                        &out),
            0)
      << out;
  EXPECT_NE(out.find("rendered"), std::string::npos) << out;
}

}  // namespace

namespace {

// A source whose last band is alpha: gdalwarp takes it as the source alpha
// and writes an output alpha band (with or without -dstalpha); -nosrcalpha
// warps it as data.
TEST(OrthoAlpha, SourceAlphaAsGdalwarp) {
  rfm::test::TempDir dir;
  const std::string img = dir.file("rgba.tif"), dem = sample("ortho_dem.tif");
  std::string out;
  ASSERT_EQ(run("gdal_translate -q -b 1 -b 1 -b 1 -b 1 -colorinterp red,green,blue,alpha " +
                    sample("ortho_image.tif") + " " + img,
                &out),
            0)
      << out;
  fs::copy_file(sample("ortho_image.RPB"), dir.file("rgba.RPB"));
  int i = 0;
  for (const std::string args : {"", "-dstalpha", "-nosrcalpha", "-nosrcalpha -dstalpha"}) {
    const std::string n = std::to_string(i++);
    ASSERT_EQ(run("gdalwarp -q -rpc -et 0.01 -to RPC_DEM=" + dem + " " + kGrid + " " + args + " " +
                      img + " " + dir.file(n + "g.tif") + " && gdalwarp -q -of VRT -rpc -et 0 " +
                      "-to RPC_DEM=" + dem + " " + kGrid + " " + args + " " + img + " " +
                      dir.file(n + "g.vrt"),
                  &out),
              0)
        << out;
    for (const std::string& f : {n + "r.tif", n + "r.vrt -of VRT"})
      ASSERT_EQ(run(kCli + " ortho -q " + img + " " + dir.file(f) + " --dem " + dem + " " + kGrid +
                        " " + args,
                    &out),
                0)
          << out;
    const Raster g = read_raster(dir.file(n + "g.tif"));
    EXPECT_EQ(g.bands, args.find("-nosrcalpha -dstalpha") != std::string::npos ? 5 : 4) << args;
    EXPECT_EQ(compare(read_raster(dir.file(n + "g.vrt")), read_raster(dir.file(n + "r.vrt")),
                      "VRT " + args),
              0u);
    EXPECT_LE(compare(g, read_raster(dir.file(n + "r.tif")), "GeoTIFF " + args), g.v.size() / 100);
  }
}

}  // namespace
