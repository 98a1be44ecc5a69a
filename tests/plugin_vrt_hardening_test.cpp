// Crafted warped VRTs: every value the plugin's deserializer reads is checked
// (type, range, finiteness, integer conversion), and a bad one makes the GDAL
// program fail with a message naming the element, never abort or run away.
// The crafted files stay as they were.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/file_snapshot.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;

const std::string kEnv = std::string("GDAL_DRIVER_PATH=") + RFM_PLUGIN_DIR + " ";

// A warped VRT of the ortho sample (affine-corrected model, DEM), as rfm
// ortho -of VRT writes it.
std::string make_vrt(const test::TempDir& dir) {
  const std::string out = dir.file("good.vrt");
  std::string log;
  const int rc =
      test::run_command(test::kCli + " ortho " + test::sample("ortho/ortho_image.tif") + " " + out +
                            " --model " + test::sample("ortho/ortho_affine.json") + " --dem " +
                            test::sample("ortho/ortho_dem.tif") +
                            " -te 6.9925 44.9965 7.0075 45.0035 -tr 0.00002 0.00002 -of VRT -q",
                        &log);
  EXPECT_EQ(rc, 0) << log;
  return test::read_all(out);
}

// `xml` with the text of the first <element> replaced by `value`, or the
// element removed when `value` is null.
std::string with_element(std::string xml, const std::string& element, const char* value) {
  const std::string open = "<" + element + ">", close = "</" + element + ">";
  const std::size_t b = xml.find(open);
  const std::size_t e = xml.find(close, b);
  if (b == std::string::npos || e == std::string::npos) {
    ADD_FAILURE() << "no element " << element;
    return xml;
  }
  if (value)
    xml.replace(b + open.size(), e - b - open.size(), value);
  else
    xml.erase(b, e + close.size() - b);
  return xml;
}

struct Crafted {
  const char* element;
  const char* value;     // null: the element is removed
  const char* expected;  // part of the message
};

// gdalinfo (and gdal_translate, which reads pixels) on each crafted VRT:
// exit status 1 (a crash is a signal, -1 here), the message names the
// element and what is expected, the file is untouched.
void expect_refused(const std::string& good, const Crafted& c) {
  test::TempDir dir;
  const std::string vrt = dir.file("crafted.vrt");
  test::write_all(vrt, with_element(good, c.element, c.value));
  const test::FolderSnapshot before(dir.path());
  for (const char* program : {"gdalinfo ", "gdal_translate -q "}) {
    std::string out;
    const auto start = std::chrono::steady_clock::now();
    const std::string target = std::string(program) == "gdalinfo " ? "" : " " + dir.file("o.tif");
    const int rc = test::run_command(kEnv + program + vrt + target, &out);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    SCOPED_TRACE(std::string(program) + c.element + "=" + (c.value ? c.value : "(removed)"));
    EXPECT_EQ(rc, 1) << out;
    EXPECT_NE(out.find(c.expected), std::string::npos) << out;
    EXPECT_EQ(out.find("terminate"), std::string::npos) << out;
    // Opening fails at once; the bound only catches a run-away (1e7 knots
    // ran for minutes), it is not a timing.
    EXPECT_LT(seconds, 20.0);
  }
  EXPECT_EQ(before.differences(), "");
}

TEST(PluginVrt, EveryDeserializedValueIsValidated) {
  test::TempDir dir;
  const std::string good = make_vrt(dir);
  ASSERT_NE(good.find("<KnotSpacing>"), std::string::npos);
  {
    std::string out;
    test::write_all(dir.file("good.vrt"), good);
    ASSERT_EQ(test::run_command(kEnv + "gdalinfo " + dir.file("good.vrt"), &out), 0) << out;
  }
  const std::vector<Crafted> cases = {
      // Knot spacing: 1e8 threw std::bad_alloc out of the transform callback
      // (std::terminate), 1e7 ran for minutes; fractions and values beyond
      // int were undefined conversions.
      {"KnotSpacing", "100000000", "element KnotSpacing: expected an integer 1..4096, found "},
      {"KnotSpacing", "10000000", "element KnotSpacing: expected an integer 1..4096"},
      {"KnotSpacing", "1e30", "element KnotSpacing: expected an integer 1..4096"},
      {"KnotSpacing", "1.5", "element KnotSpacing: expected an integer 1..4096, found '1.5'"},
      {"KnotSpacing", "0", "element KnotSpacing"},
      {"KnotSpacing", "-3", "element KnotSpacing"},
      {"KnotSpacing", "nan", "element KnotSpacing"},
      {"KnotSpacing", "1e400", "element KnotSpacing"},
      {"KnotSpacing", "", "element KnotSpacing"},
      {"MaxError", "-1", "element MaxError: expected a number in [0, 1000000], found '-1'"},
      {"MaxError", "inf", "element MaxError"},
      {"MaxError", "1e300", "element MaxError"},
      {"MaxError", nullptr, "RFMApproxTransformer, element MaxError: missing"},
      {"BaseTransformer", "", "element BaseTransformer: missing the base transformer"},
      {"Height", "1e300", "RFMTransformer, element Height: expected a number in [-100000, 100000]"},
      {"Height", "nan", "element Height"},
      {"DEMBand", "1e10", "element DEMBand: expected an integer 1..2147483647, found '1e10'"},
      {"DEMBand", "0", "element DEMBand"},
      {"DEMBand", "2.5", "element DEMBand"},
      {"DEMBand", "2", "band"},
      {"DEMInterpolation", "spline", "element DEMInterpolation: expected one of bilinear, cubic"},
      {"DEM", "", "element DEM: empty"},
      {"DEM", "/nonexistent/dem.tif", "/nonexistent/dem.tif"},
      {"RatioX", "0", "element RatioX: expected a number in [1e-06, 1000000], found '0'"},
      {"RatioX", "-1", "element RatioX"},
      {"RatioY", "1e300", "element RatioY"},
      {"PixelTolerance", "0", "element PixelTolerance"},
      {"PixelTolerance", "-1e-9", "element PixelTolerance"},
      {"Model", "{", "RFMTransformer.Model"},
      {"Model", "{}", "RFMTransformer.Model"},
      {"Model", nullptr, "element Model: missing"},
  };
  for (const Crafted& c : cases) expect_refused(good, c);
}

// A fallback height, a nodata override and the boolean elements are checked the same way
// when present (rfm ortho writes them only when asked).
TEST(PluginVrt, OptionalDemValuesAreValidated) {
  test::TempDir dir;
  const std::string good = make_vrt(dir);
  const std::string dem = "<DEMInterpolation>";
  for (const auto& [extra, expected] : std::vector<std::pair<std::string, std::string>>{
           {"<DEMFallbackHeight>1e300</DEMFallbackHeight>", "element DEMFallbackHeight"},
           {"<DEMFallbackHeight>inf</DEMFallbackHeight>", "element DEMFallbackHeight"},
           {"<DEMNoData>1e400</DEMNoData>", "element DEMNoData"},
           {"<DEMAssumeEllipsoidal>maybe</DEMAssumeEllipsoidal>",
            "element DEMAssumeEllipsoidal: expected one of 0, no"},
       }) {
    std::string xml = good;
    xml.insert(xml.find(dem), extra);
    test::TempDir d;
    test::write_all(d.file("crafted.vrt"), xml);
    const test::FolderSnapshot before(d.path());
    std::string out;
    EXPECT_EQ(test::run_command(kEnv + "gdalinfo " + d.file("crafted.vrt"), &out), 1) << out;
    EXPECT_NE(out.find(expected), std::string::npos) << out;
    EXPECT_EQ(before.differences(), "");
  }
  // TerrainMode is a boolean too.
  std::string xml = good;
  xml.insert(xml.find("<KnotSpacing>"), "<TerrainMode>2</TerrainMode>");
  test::write_all(dir.file("t.vrt"), xml);
  std::string out;
  EXPECT_EQ(test::run_command(kEnv + "gdalinfo " + dir.file("t.vrt"), &out), 1) << out;
  EXPECT_NE(out.find("element TerrainMode: expected one of"), std::string::npos) << out;
}

// The embedded model is checked like a model file: impossible offsets.
TEST(PluginVrt, TheEmbeddedModelIsValidated) {
  test::TempDir dir;
  std::string xml = make_vrt(dir);
  const std::string lat = "\"lat_off\": 45.0";
  ASSERT_NE(xml.find(lat), std::string::npos);
  xml.replace(xml.find(lat), lat.size(), "\"lat_off\": 200");
  test::write_all(dir.file("m.vrt"), xml);
  std::string out;
  EXPECT_EQ(test::run_command(kEnv + "gdalinfo " + dir.file("m.vrt"), &out), 1) << out;
  EXPECT_NE(out.find("RFMTransformer.Model, key LAT_OFF: expected a latitude offset (degrees) in "
                     "[-90, 90], found 200"),
            std::string::npos)
      << out;
}

// A DEM that is the VRT itself: GDAL's recursion guard refuses it, no
// endless recursion.
TEST(PluginVrt, ADemThatIsTheVrtItselfFails) {
  test::TempDir dir;
  const std::string vrt = dir.file("self.vrt");
  test::write_all(vrt, with_element(make_vrt(dir), "DEM", vrt.c_str()));
  std::string out;
  EXPECT_EQ(test::run_command(kEnv + "gdalinfo " + vrt, &out), 1) << out;
  EXPECT_NE(out.find("self.vrt"), std::string::npos) << out;
}

// The fuzzer's slowest input: the model's ground CRS a realisation of WGS 84
// (EPSG:9055, G1150), for which PROJ searches many operations from
// EPSG:4979. The VRT opens, and its pixels are those of the EPSG:4979 VRT
// (the transformation between them is a no-op in PROJ 9.1).
TEST(PluginVrt, AModelInARealisationOfWgs84Opens) {
  test::TempDir dir;
  std::string xml = make_vrt(dir);
  const std::string crs = "\"ground_crs\": \"EPSG:4979\"";
  ASSERT_NE(xml.find(crs), std::string::npos);
  test::write_all(dir.file("a.vrt"), xml);
  xml.replace(xml.find(crs), crs.size(), "\"ground_crs\": \"EPSG:9055\"");
  test::write_all(dir.file("b.vrt"), xml);
  std::string out;
  for (const char* name : {"a", "b"})
    ASSERT_EQ(test::run_command(kEnv + "gdal_translate -q " + dir.file(std::string(name) + ".vrt") +
                                    " " + dir.file(std::string(name) + ".tif"),
                                &out),
              0)
        << out;
  EXPECT_EQ(test::read_all(dir.file("a.tif")), test::read_all(dir.file("b.tif")));
}

}  // namespace
