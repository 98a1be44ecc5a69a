// The fit job of `rfm fit --model` called as a library (sensor_fit.hpp),
// without the command line: the SPOT-like pushbroom sample fitted at DEM
// heights, the written RPB read by GDAL's own RPC transformer and compared
// with the rigorous model at independent check points; what the result
// says it did; refusals before the work.
#include "rfm/fit/sensor_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::sample;

SensorFitOptions spot_job(const test::TempDir& dir) {
  SensorFitOptions o;
  o.model_path = sample("spot_pushbroom.json");
  o.dem = sample("spot_dem.tif");
  o.outputs = {dir.file("spot.RPB"), dir.file("spot.json")};
  o.report_path = dir.file("report.json");
  return o;
}

// Records the progress the job reports.
int record_progress(double done, const char*, void* data) {
  static_cast<std::vector<double>*>(data)->push_back(done);
  return 1;
}

TEST(SensorFit, SpotPushbroomRpbIsWhatGdalFinds) {
  const test::TempDir dir;
  SensorFitOptions o = spot_job(dir);
  std::vector<double> progress;
  o.progress = record_progress;
  o.progress_data = &progress;
  const SensorFitResult r = run_sensor_fit(o);

  ASSERT_EQ(r.images.size(), 1u);
  EXPECT_FALSE(r.batch);
  EXPECT_EQ(r.written, (std::vector<std::string>{dir.file("spot.RPB"), dir.file("spot.json"),
                                                 dir.file("report.json")}));
  const SensorFitImage& image = r.images.front();
  EXPECT_EQ(image.title, o.model_path);
  EXPECT_EQ(image.chosen.order, 3);
  EXPECT_EQ(image.chosen.denominator, Denominator::Separate);
  ASSERT_TRUE(image.chosen.check.has_value());
  EXPECT_EQ(image.chosen.check->points, 324u);
  EXPECT_EQ(image.report.variants.size(), 1u);
  EXPECT_FALSE(image.inverse_check.has_value());
  // The report file is the report of the result.
  EXPECT_EQ(read_text_file(dir.file("report.json")), image.report_json);
  EXPECT_EQ(nlohmann::json::parse(image.report_json)["variants"][0]["control"]["points"], 500);
  // Progress rises to the end.
  ASSERT_FALSE(progress.empty());
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);

  // The finished model: ERR_RAND from the check points, valid over the
  // control points and the whole image.
  const RfmModel& m = image.model;
  EXPECT_EQ(m.err_rand, err_rand_from_check(image.chosen.check));
  EXPECT_GT(m.err_rand, 0.0);
  EXPECT_LT(m.err_rand, 1e-3);
  EXPECT_LT(m.err_bias, 0.0);
  ASSERT_TRUE(m.ground_validity && m.image_validity);
  EXPECT_EQ(m.image_validity->max_col, 6000.0);
  EXPECT_EQ(m.image_validity->max_row, 6000.0);
  EXPECT_NEAR(m.ground_validity->min_height, 500.0, 1e-3);  // the DEM's range (samples/README)
  EXPECT_NEAR(m.ground_validity->max_height, 4000.0, 1e-3);

  // Independent check points from the rigorous model at DEM heights,
  // through GDAL reading the written RPB as the sidecar of an image.
  const auto sensor = read_rigorous_model(sample("spot_pushbroom.json"));
  TerrainPointOptions tp;
  tp.dem_path = sample("spot_dem.tif");
  tp.check_grid = 13;
  const TerrainIndependentPoints pts = make_terrain_independent_points(*sensor, tp);
  test::write_blank_geotiff(dir.file("spot.tif"), 16, 16);
  const test::GdalRpcOracle gdal(test::gdal_rpc_domain(dir.file("spot.tif")));
  const std::optional<double> worst = test::max_axis_difference(gdal, pts.check);
  ASSERT_TRUE(worst.has_value());
  EXPECT_LT(*worst, 1e-4);
  EXPECT_GT(*worst, 0.0);
  // The JSON output is the same model.
  EXPECT_EQ(read_model(dir.file("spot.json")).line_num, read_model(dir.file("spot.RPB")).line_num);
}

TEST(SensorFit, InverseAndAllVariantsAreInTheResult) {
  const test::TempDir dir;
  SensorFitOptions o;
  o.model_path = sample("aerial_frame.json");
  o.height_range = HeightRange{650.0, 950.0};
  o.all_variants = true;
  o.inverse = true;
  o.outputs = {dir.file("a.json")};
  const SensorFitResult r = run_sensor_fit(o);
  const SensorFitImage& image = r.images.front();
  ASSERT_EQ(image.report.variants.size(), 9u);
  EXPECT_EQ(image.report.variants[0].order, 3);  // Tables 2-5 order: 3 separate first
  ASSERT_TRUE(image.inverse_check.has_value());
  EXPECT_TRUE(image.inverse_check->at_check_points);
  EXPECT_LT(image.inverse_check->max_m, 0.01);
  EXPECT_TRUE(read_model(dir.file("a.json")).inverse.has_value());
  EXPECT_NEAR(*image.report.pixel_size_mm, 0.025, 1e-12);  // from the camera
}

TEST(SensorFit, RefusalsComeBeforeTheWork) {
  const test::TempDir dir;
  SensorFitOptions o = spot_job(dir);
  o.dem.reset();
  try {
    run_sensor_fit(o);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    // The library names the option fields; the command line says
    // "--height-range MIN MAX or --dem DEM" (fit_command_test.cpp).
    EXPECT_EQ(e.location().key, "SensorFitOptions.height_range") << e.what();
    EXPECT_NE(std::string(e.what()).find("a height range (min, max) or a DEM"), std::string::npos)
        << e.what();
  }
  // An existing output without overwrite: nothing is written, not even the
  // other outputs.
  o = spot_job(dir);
  write_file_atomically(dir.file("spot.json"), "{}", false);
  try {
    run_sensor_fit(o);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("spot.json") + ": the output exists"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("spot.RPB")));
  EXPECT_EQ(read_text_file(dir.file("spot.json")), "{}");
  // Several images need {name} in the outputs.
  o = SensorFitOptions{};
  o.model_path = test::shared_data("rigorous/orthority_frame/reconstruction.json");
  o.height_range = HeightRange{0.0, 100.0};
  o.outputs = {dir.file("x.RPB")};
  try {
    run_sensor_fit(o);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("holds 4 images"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rfm
