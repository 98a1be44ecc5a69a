// The DEM's longitude wrap on geographic DEMs (against GDAL's RPC transformer
// with RPC_DEM) and its tiled reading of a DEM too large to hold (a VRT of
// 100,000 x 100,000 cells), checked against GDAL's own reads of the cells.
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/terrain/dem.hpp"
#include "support/affine_rfm.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

// A Float32 GeoTIFF in EPSG:4326 whose pixel centres hold f(lon, lat).
void write_lonlat_dem(const std::string& path, const std::array<double, 6>& gt, int width,
                      int height, double (*f)(double, double)) {
  GDALAllRegister();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), width, height, 1,
                               GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, 4326);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  std::array<double, 6> g = gt;
  GDALSetGeoTransform(ds, g.data());
  std::vector<float> v(static_cast<std::size_t>(width) * height);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      v[static_cast<std::size_t>(j) * width + i] =
          static_cast<float>(f(gt[0] + (i + 0.5) * gt[1], gt[3] + (j + 0.5) * gt[5]));
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, width, height, v.data(), width,
                         height, GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
}

// Heights that tell east from west: 1000 m + 2 m per degree of longitude.
double by_longitude(double lon, double) {
  return 1000.0 + 2.0 * lon;
}

// An RPC centred on lon 180 whose column depends on the height, so that the
// column tells which DEM height GDAL used: col = 50 + 50 (L + 0.1 H).
KeyValues antimeridian_rpc() {
  auto terms = [](std::vector<std::pair<int, double>> set) {
    std::array<double, 20> c{};
    for (const auto& [one_based, value] : set) c[static_cast<std::size_t>(one_based - 1)] = value;
    std::string s;
    for (const double v : c) s += std::to_string(v) + " ";
    return s;
  };
  return {{"LINE_OFF", "50"},
          {"SAMP_OFF", "50"},
          {"LAT_OFF", "10"},
          {"LONG_OFF", "180"},
          {"HEIGHT_OFF", "0"},
          {"LINE_SCALE", "50"},
          {"SAMP_SCALE", "50"},
          {"LAT_SCALE", "0.1"},
          {"LONG_SCALE", "0.1"},
          {"HEIGHT_SCALE", "1000"},
          {"LINE_NUM_COEFF", terms({{3, -1.0}})},
          {"LINE_DEN_COEFF", terms({{1, 1.0}})},
          {"SAMP_NUM_COEFF", terms({{2, 1.0}, {4, 0.1}})},
          {"SAMP_DEN_COEFF", terms({{1, 1.0}})}};
}

TEST(DemWrap, LongitudeBeyondTheDemWrapsBy360AsGdalRpcDem) {
  test::TempDir dir;
  const std::string world = dir.file("world.tif"), east = dir.file("east.tif");
  // Longitudes [-180, 180] and [0, 360] at 0.01 degree, latitudes 9.95..10.05.
  write_lonlat_dem(world, {-180.0, 0.01, 0.0, 10.05, 0.0, -0.01}, 36000, 10, by_longitude);
  write_lonlat_dem(east, {0.0, 0.01, 0.0, 10.05, 0.0, -0.01}, 36000, 10, by_longitude);
  const KeyValues kv = antimeridian_rpc();
  const RfmModel m = model_from_rpc_metadata(kv, "antimeridian");
  // Where the wrapped point lies between cell centres, bilinear reproduces
  // the DEM's own longitude: 180.023 reads at -179.977 on the world DEM.
  struct Case {
    std::string dem;
    double lon, expected_height;
    bool gdal_wraps;  // GDAL 3.6 wraps lon > 180 onto [-180, 180] only
  };
  const std::vector<Case> cases = {{world, 180.023, by_longitude(-179.977, 0), true},
                                   {world, 180.6, by_longitude(-179.4, 0), true},
                                   {world, 179.6, by_longitude(179.6, 0), true},
                                   {east, -179.4, by_longitude(180.6, 0), false}};
  for (const Case& c : cases) {
    const Dem dem(c.dem);
    const DemSample s = dem.sample(c.lon, 10.02);
    ASSERT_TRUE(s.ok()) << c.dem << " at " << c.lon << ": " << to_string(s.status);
    EXPECT_NEAR(s.height, c.expected_height, 1e-3) << c.lon;
    if (!c.gdal_wraps) continue;
    // GDAL's RPC transformer with RPC_DEM: the column it gives is the one of
    // our height.
    const test::GdalRpcOracle gdal(kv, {"RPC_DEM=" + c.dem});
    ImagePoint theirs;
    ASSERT_TRUE(gdal.ground_to_image({c.lon, 10.02, 0.0}, theirs)) << c.lon;
    const ImagePoint ours = ground_to_image(m, {c.lon, 10.02, s.height});
    EXPECT_NEAR(ours.col, theirs.col, 1e-6) << c.dem << " lon " << c.lon;
    EXPECT_NEAR(ours.row, theirs.row, 1e-6) << c.dem << " lon " << c.lon;
  }
  // The batch path wraps the same way.
  const Dem dem(world);
  const double lon[2] = {180.023, -179.977}, lat[2] = {10.02, 10.02};
  double h[2] = {0, 0};
  dem.sample(2, lon, lat, h, nullptr);
  EXPECT_NEAR(h[0], h[1], 1e-9);
}

double plane(double lon, double lat) {
  return 200.0 + 30.0 * lon - 20.0 * lat;
}

long max_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

TEST(DemTiles, HugeVrtIsReadByTilesInBoundedMemory) {
  test::TempDir dir;
  const std::string small = dir.file("small.tif"), vrt = dir.file("huge.vrt");
  write_lonlat_dem(small, {10.0, 0.01, 0.0, 50.0, 0.0, -0.01}, 1000, 1000, plane);
  // The small DEM stretched over 100,000 x 100,000 cells (nearest neighbour:
  // blocks of 100 x 100 equal cells), 40 GB as float.
  {
    std::ofstream out(vrt);
    out << R"(<VRTDataset rasterXSize="100000" rasterYSize="100000">
  <SRS>EPSG:4326</SRS>
  <GeoTransform>10.0, 0.0001, 0.0, 50.0, 0.0, -0.0001</GeoTransform>
  <VRTRasterBand dataType="Float32" band="1">
    <SimpleSource>
      <SourceFilename relativeToVRT="1">small.tif</SourceFilename>
      <SourceBand>1</SourceBand>
      <SrcRect xOff="0" yOff="0" xSize="1000" ySize="1000"/>
      <DstRect xOff="0" yOff="0" xSize="100000" ySize="100000"/>
    </SimpleSource>
  </VRTRasterBand>
</VRTDataset>
)";
  }
  const long rss_before = max_rss_kb();
  const Dem dem(vrt);
  ASSERT_EQ(dem.width(), 100000);
  // The bounds hold every height of the DEM (sampled bounds widened).
  EXPECT_LE(dem.min_height(), plane(20.0, 50.0));
  EXPECT_GE(dem.max_height(), plane(10.0, 40.0));

  GDALDatasetH ds = GDALOpen(vrt.c_str(), GA_ReadOnly);
  ASSERT_NE(ds, nullptr);
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 100000.0);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    // A cell centre gives the cell's value; a point inside a block of equal
    // cells gives that value too (bilinear between equal values).
    const int i = static_cast<int>(u(rng)), j = static_cast<int>(u(rng));
    float cell = 0;
    ASSERT_EQ(GDALRasterIO(band, GF_Read, i, j, 1, 1, &cell, 1, 1, GDT_Float32, 0, 0), CE_None);
    const DemSample s = dem.sample_pixel(i + 0.5, j + 0.5);
    ASSERT_TRUE(s.ok()) << i << " " << j;
    worst = std::max(worst, std::fabs(s.height - cell));
    // The same through lon/lat.
    const double lon = 10.0 + (i + 0.5) * 0.0001, lat = 50.0 - (j + 0.5) * 0.0001;
    EXPECT_NEAR(dem.sample(lon, lat).height, s.height, 1e-6);
  }
  EXPECT_EQ(worst, 0.0);
  // Cubic through the tiles: Keys' kernel passes through the cell values,
  // across a tile corner too (cells 255..256 of both axes).
  DemOptions cubic;
  cubic.interpolation = DemInterpolation::Cubic;
  const Dem dem_cubic(vrt, cubic);
  for (const auto& [i, j] :
       {std::pair{255, 255}, std::pair{256, 256}, std::pair{25599, 5}, std::pair{25600, 25600}}) {
    float cell = 0;
    ASSERT_EQ(GDALRasterIO(band, GF_Read, i, j, 1, 1, &cell, 1, 1, GDT_Float32, 0, 0), CE_None);
    const DemSample s = dem_cubic.sample_pixel(i + 0.5, j + 0.5);
    ASSERT_TRUE(s.ok());
    EXPECT_NEAR(s.height, cell, 1e-9) << i << " " << j;
  }
  // Between two different cells: bilinear, across a tile edge (column 255|256
  // lies inside the block 200..299 of equal values, so use a block edge that
  // is also a tile edge: column 25599|25600, row 5 -> blocks 255 and 256).
  float pair[2] = {0, 0};
  ASSERT_EQ(GDALRasterIO(band, GF_Read, 25599, 5, 2, 1, pair, 2, 1, GDT_Float32, 0, 0), CE_None);
  ASSERT_NE(pair[0], pair[1]);
  const DemSample mid = dem.sample_pixel(25600.0, 5.5);
  ASSERT_TRUE(mid.ok());
  EXPECT_NEAR(mid.height, 0.5 * (pair[0] + pair[1]), 1e-4);
  GDALClose(ds);
  // Far below the 40 GB (or 80 GB in doubles) a whole read would take.
  const long grown_mb = (max_rss_kb() - rss_before) / 1024;
  EXPECT_LE(grown_mb, 300) << "peak RSS grew by " << grown_mb << " MB";
}

// Runs a shell command with standard input from `in` and standard output to
// `out`; its exit code and peak RSS (MB) from wait4.
int run_measured(const std::string& command, const std::string& in, const std::string& out,
                 long& peak_mb) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string full = command + " < " + in + " > " + out;
    execl("/bin/sh", "sh", "-c", full.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage u{};
  wait4(pid, &status, 0, &u);
  peak_mb = u.ru_maxrss / 1024;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(DemTiles, EvalWithAHugeVrtDemStaysInBoundedMemory) {
  test::TempDir dir;
  const std::string small = dir.file("small.tif"), vrt = dir.file("huge.vrt");
  // Around the affine test model (lon 7 +- 0.2, lat 45 +- 0.1).
  write_lonlat_dem(small, {6.5, 0.001, 0.0, 45.5, 0.0, -0.001}, 1000, 1000, plane);
  {
    std::ofstream out(vrt);
    out << R"(<VRTDataset rasterXSize="100000" rasterYSize="100000">
  <SRS>EPSG:4326</SRS>
  <GeoTransform>6.5, 0.00001, 0.0, 45.5, 0.0, -0.00001</GeoTransform>
  <VRTRasterBand dataType="Float32" band="1">
    <SimpleSource>
      <SourceFilename relativeToVRT="1">small.tif</SourceFilename>
      <SourceBand>1</SourceBand>
      <SrcRect xOff="0" yOff="0" xSize="1000" ySize="1000"/>
      <DstRect xOff="0" yOff="0" xSize="100000" ySize="100000"/>
    </SimpleSource>
  </VRTRasterBand>
</VRTDataset>
)";
  }
  const std::string model = dir.file("affine.json"), points = dir.file("points.txt");
  write_model(test::affine_rfm(), model, false);
  {
    std::ofstream out(points);
    for (int k = 0; k < 2000; ++k)
      out << 6.85 + 0.3 * (k % 53) / 53.0 << " " << 44.93 + 0.14 * (k % 47) / 47.0 << "\n";
  }
  long peak_mb = 0;
  const std::string result = dir.file("result.txt");
  ASSERT_EQ(run_measured(test::kCli + " eval " + model + " --dem " + vrt, points, result, peak_mb),
            0);
  std::ifstream in(result);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_EQ(line.find("failed"), std::string::npos) << line;
  }
  EXPECT_EQ(lines, 2000);
  // 40 GB as float if it were read whole.
  EXPECT_LE(peak_mb, 300) << "rfm eval --dem peaked at " << peak_mb << " MB";
}

}  // namespace
}  // namespace rfm
