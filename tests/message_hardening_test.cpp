// Messages that say what is wrong and what to do, for inputs that used to get
// a misleading one: a number in a model JSON that underflows a double
// (1e-400 was read as 0: "expected a positive number, found 0.0"), and GCPs
// on one straight line of the image in `rfm refine` (the affine correction
// was singular: "no points given"), a DEM too large for the memory left (a
// bare "out of memory"); and the messages of the same pass that had no test:
// a height of 1e300 in `rfm eval`, a DEM with no data under the image centre
// or nowhere any data in `rfm ortho`. Each case checks the exit status, the
// message and that the folder is left as it was.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "support/cli_runner.hpp"
#include "support/file_snapshot.hpp"
#include "support/test_data.hpp"
#include "support/text_edit.hpp"

namespace {

using rfm::test::line_of;
using rfm::test::replaced;

using namespace rfm;
using test::kCli;

TEST(MessageHardening, ANumberThatUnderflowsIsRefusedNamingTheLineAndKey) {
  const std::string frame = test::read_all(test::sample("aerial_frame.json"));
  test::TempDir dir;
  struct Case {
    std::string from, to, literal, key;
  };
  // A value that must be positive, and one that 0 would silently replace.
  for (const Case& c : {Case{"\"focal_length_mm\": 152.0", "\"focal_length_mm\": 1e-400", "1e-400",
                             "focal_length_mm"},
                        Case{"0.008,", "-1.5E-400,", "-1.5E-400", "principal_point_mm"}}) {
    const std::string bad = replaced(frame, c.from, c.to);
    const std::string file = dir.file(c.key + ".json");
    test::write_all(file, bad);
    const test::FolderSnapshot before(dir.path());
    std::string out;
    EXPECT_EQ(test::run_command(
                  kCli + " fit --model " + file + " --height-range 650 950 -o " + dir.file("o.RPB"),
                  &out),
              1)
        << out;
    EXPECT_NE(out.find(file + ", line " + std::to_string(line_of(bad, c.to)) + ", key " + c.key +
                       ": the number " + c.literal + " underflows a double"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("write 0 if zero is meant"), std::string::npos) << out;
    EXPECT_EQ(before.differences(), "");
  }
  // The same in an rfm-model JSON, and a number that is merely small is read.
  std::string out;
  ASSERT_EQ(
      test::run_command(kCli + " convert -q " + test::kDgRpb + " " + dir.file("m.json"), &out), 0)
      << out;
  const std::string model = test::read_all(dir.file("m.json"));
  const std::size_t key = model.find("\"line_num_coeff\"");
  ASSERT_NE(key, std::string::npos);
  const std::size_t first = model.find_first_of("-0123456789", key + 16);
  const std::size_t end = model.find_first_of(",\n]", first);
  const std::string under = model.substr(0, first) + "1e-400" + model.substr(end);
  test::write_all(dir.file("under.json"), under);
  EXPECT_EQ(test::run_command(
                kCli + " convert " + dir.file("under.json") + " " + dir.file("under.RPB"), &out),
            1)
      << out;
  EXPECT_NE(out.find(dir.file("under.json") + ", line " + std::to_string(line_of(under, "1e-400")) +
                     ", key line_num_coeff: the number 1e-400 underflows a double"),
            std::string::npos)
      << out;
  const std::string small = model.substr(0, first) + "1e-300" + model.substr(end);
  test::write_all(dir.file("small.json"), small);
  EXPECT_EQ(test::run_command(
                kCli + " convert -q " + dir.file("small.json") + " " + dir.file("small.RPB"), &out),
            0)
      << out;
}

// GCPs whose image positions lie on one line: ground positions from the
// IKONOS RPC at its mean height, so that every GCP agrees with the model.
std::string collinear_gcps(const RfmModel& m, const std::string& path, bool one_row) {
  std::string csv = "id,col,row,lon,lat,h\n";
  for (int i = 0; i < 8; ++i) {
    const double t = (i + 0.5) / 8.0;
    const double col = m.norm.samp_off + m.norm.samp_scale * (1.6 * t - 0.8);
    const double row =
        one_row ? m.norm.line_off : m.norm.line_off + m.norm.line_scale * (0.8 - 1.6 * t);
    const InverseResult g = image_to_ground(m, {col, row}, m.norm.height_off);
    EXPECT_TRUE(g.ok());
    char line[200];
    std::snprintf(line, sizeof line, "g%d,%.6f,%.6f,%.12f,%.12f,%.3f\n", i, col, row, g.ground.lon,
                  g.ground.lat, m.norm.height_off);
    csv += line;
  }
  test::write_all(path, csv);
  return path;
}

TEST(MessageHardening, RefiningWithCollinearGcpsSaysSoAndWhatToDo) {
  const std::string ikonos = test::shared_data("rpc/rpcm/rpc_IKONOS.txt");
  const RfmModel m = read_model(ikonos);
  test::TempDir dir;
  const std::string line = collinear_gcps(m, dir.file("line.csv"), false);
  const std::string row = collinear_gcps(m, dir.file("row.csv"), true);
  const test::FolderSnapshot before(dir.path());
  std::string out;
  EXPECT_EQ(test::run_command(kCli + " refine " + ikonos + " --gcps " + line +
                                  " --correction affine -o " + dir.file("a.RPB"),
                              &out),
            1)
      << out;
  EXPECT_NE(out.find("GCPs: the 8 control points are collinear: they lie on one straight line of "
                     "the image (0 px RMS across it, "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("so the affine correction is undetermined; add GCPs off that line, or use "
                     "the shift correction"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--correction"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(kCli + " refine " + ikonos + " --gcps " + row +
                                  " --correction shift-drift -o " + dir.file("b.RPB"),
                              &out),
            1)
      << out;
  EXPECT_NE(out.find("GCPs: the 8 control points lie on one image row (rows spread 0 px RMS"),
            std::string::npos)
      << out;
  EXPECT_EQ(before.differences(), "");
  // The default (auto) leaves the undetermined corrections out and writes a
  // model that reproduces the RPC the GCPs came from.
  ASSERT_EQ(
      test::run_command(
          kCli + " refine " + ikonos + " --gcps " + line + " -o " + dir.file("auto.RPB"), &out),
      0)
      << out;
  EXPECT_NE(out.find("are collinear"), std::string::npos) << out;
  const RfmModel refined = read_model(dir.file("auto.RPB"));
  const GroundPoint g{m.norm.lon_off, m.norm.lat_off, m.norm.height_off};
  EXPECT_NEAR(ground_to_image(refined, g).col, ground_to_image(m, g).col, 0.01);
  EXPECT_NEAR(ground_to_image(refined, g).row, ground_to_image(m, g).row, 0.01);
}

TEST(MessageHardening, AHeightOutOfAnyRangeSaysSo) {
  const std::string ikonos = test::shared_data("rpc/rpcm/rpc_IKONOS.txt");
  std::string out;
  EXPECT_EQ(test::run_command("echo '-56.1 -34.8 1e300' | " + kCli + " eval " + ikonos, &out), 0)
      << out;
  EXPECT_NE(out.find("failed: the point is out of any range the model can evaluate (check its "
                     "longitude, latitude and height)"),
            std::string::npos)
      << out;
}

// The ortho sample's DEM with a hole (no data) around the image centre, and
// with no data anywhere: rfm ortho names the DEM and what to give.
TEST(MessageHardening, OrthoOnADemWithoutDataNamesTheDemAndTheRemedy) {
  const std::string s = test::sample("ortho/");
  test::TempDir dir;
  const std::string hole = dir.file("hole.tif"), none = dir.file("none.tif");
  std::string out;
  ASSERT_EQ(
      test::run_command("gdal_translate -q -a_nodata -9999 " + s + "ortho_dem.tif " + hole, &out),
      0)
      << out;
  test::write_all(
      dir.file("hole.geojson"),
      "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\","
      "\"properties\":{},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":"
      "[[[6.995,44.997],[7.005,44.997],[7.005,45.003],[6.995,45.003],[6.995,44.997]]]}}]}");
  ASSERT_EQ(test::run_command(
                "gdal_rasterize -q -burn -9999 " + dir.file("hole.geojson") + " " + hole, &out),
            0)
      << out;
  ASSERT_EQ(test::run_command("gdal_translate -q -a_nodata -9999 -scale 0 10000 -9999 -9999 " + s +
                                  "ortho_dem.tif " + none,
                              &out),
            0)
      << out;
  const test::FolderSnapshot before(dir.path());
  const std::string ortho = kCli + " ortho " + s + "ortho_image.tif " + dir.file("o.tif") +
                            " --model " + s + "ortho_affine.json -q --dem ";
  EXPECT_EQ(test::run_command(ortho + hole, &out), 1) << out;
  EXPECT_NE(out.find(hole + ": the line of sight of the image centre (pixel 300.000000, "
                            "200.000000) meets no height of the DEM (no data or outside it)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("give a fallback height for the holes, or the output resolution"),
            std::string::npos)
      << out;
  EXPECT_EQ(test::run_command(ortho + none, &out), 1) << out;
  // Every valid height is gone: the message says so, not that the DEM is
  // too small, and names the ground point of the image corner it tried.
  EXPECT_NE(out.find(none + ": the DEM has no data under the image: the line of sight of image "
                            "point (0.000000, 0.000000) meets no height of it (at lon 6.99"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("it has no data; give a DEM with heights there, or a fallback height"),
            std::string::npos)
      << out;
  EXPECT_EQ(before.differences(), "");
  // With the fallback height the hole is filled.
  EXPECT_EQ(test::run_command(ortho + hole + " --fallback-height 500", &out), 0) << out;
}

// A 5000 x 5000 Float32 DEM (100 MB, read whole) under an address-space
// limit a little above what the program needs to start: the limit is found
// by raising it 10 MB at a time from where the shared libraries do not load.
// Not under AddressSanitizer, whose shadow memory needs terabytes of
// address space.
#if defined(__SANITIZE_ADDRESS__)
#define RFM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RFM_TEST_ASAN 1
#endif
#endif
TEST(MessageHardening, ADemTooLargeForMemoryNamesTheFileAndTheBytesNeeded) {
#ifdef RFM_TEST_ASAN
  GTEST_SKIP() << "an address-space limit cannot be set under AddressSanitizer";
#endif
  test::TempDir dir;
  const std::string dem = dir.file("big.vrt");
  test::write_all(dem,
                  "<VRTDataset rasterXSize=\"5000\" rasterYSize=\"5000\">\n"
                  "  <SRS>EPSG:32650</SRS>\n"
                  "  <GeoTransform>397000, 1, 0, 3273000, 0, -1</GeoTransform>\n"
                  "  <VRTRasterBand dataType=\"Float32\" band=\"1\"/>\n"
                  "</VRTDataset>\n");
  const test::FolderSnapshot before(dir.path());
  const std::string command = kCli + " fit --model " + test::sample("aerial_frame.json") +
                              " --dem " + dem + " -q -o " + dir.file("o.RPB");
  std::string out, seen;
  int rc = 0;
  for (int mb = 150; mb <= 400; mb += 10) {
    rc = test::run_command("ulimit -v " + std::to_string(mb * 1024) + "; " + command, &out);
    if (out.find("while loading shared libraries") != std::string::npos) continue;
    seen += std::to_string(mb) + " MB: " + out + "\n";
    if (out.find("out of memory") != std::string::npos) break;
  }
  EXPECT_EQ(rc, 1) << seen;
  EXPECT_NE(out.find(dem + ": out of memory while reading the DEM whole: 5000 x 5000 pixels of 4 "
                           "bytes need 100000000 bytes (96 MiB); free that much memory, or cut the "
                           "DEM to the area needed"),
            std::string::npos)
      << seen;
  EXPECT_EQ(before.differences(), "");
}

}  // namespace
