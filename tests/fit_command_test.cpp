// `rfm fit` end to end: the sample frame camera fitted, the written RPB read
// back by GDAL's own RPC transformer and compared with the rigorous model;
// refusals with their messages and exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/inverse_rfm.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/atomic_file.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::sample;

std::string rfm_fit(const std::string& args) {
  return std::string(RFM_CLI) + " fit " + args;
}

TEST(FitCommand, FrameCameraToRpbThatGdalReproduces) {
  test::TempDir dir;
  const std::string rpb = dir.file("frame.RPB"), json = dir.file("frame.json");
  std::string out;
  const int rc = test::run_command(
      rfm_fit("--model " + sample("aerial_frame.json") + " --height-range 650 950 -o " + rpb +
              " -o " + json + " --report " + dir.file("report.json")),
      &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("order 3 separate"), std::string::npos) << out;
  EXPECT_NE(out.find("wrote " + rpb), std::string::npos) << out;

  // Independent check points from the rigorous model, at heights between
  // the layers, through GDAL's transformer reading the written RPB.
  const auto sensor = read_rigorous_model(sample("aerial_frame.json"));
  TerrainPointOptions tp;
  tp.heights = HeightRange{650.0, 950.0};
  tp.check_grid = 13;
  const TerrainIndependentPoints pts = make_terrain_independent_points(*sensor, tp);
  const RfmModel written = read_model(rpb);
  const test::GdalRpcOracle gdal(rpc_metadata_from_model(written));
  const std::optional<double> worst = test::max_axis_difference(gdal, pts.check);
  ASSERT_TRUE(worst.has_value());
  EXPECT_LT(*worst, 1e-5);
  EXPECT_GE(written.err_rand, 0.0);
  EXPECT_LT(written.err_rand, 1e-6);
  // The JSON output is the same model.
  const RfmModel from_json = read_model(json);
  EXPECT_EQ(from_json.line_num, written.line_num);
  EXPECT_EQ(from_json.samp_den, written.samp_den);

  const nlohmann::json report = nlohmann::json::parse(read_text_file(dir.file("report.json")));
  ASSERT_EQ(report["variants"].size(), 1u);
  EXPECT_EQ(report["variants"][0]["control"]["points"], 500);
  EXPECT_LT(report["variants"][0]["check"]["image_px"]["row"]["max"].get<double>(), 1e-5);
  EXPECT_NEAR(report["pixel_size_mm"].get<double>(), 0.025, 1e-12);

  // Without --overwrite an existing output is refused and left alone.
  const auto before = std::filesystem::last_write_time(rpb);
  const int again = test::run_command(
      rfm_fit("--model " + sample("aerial_frame.json") + " --height-range 650 950 -o " + rpb),
      &out);
  EXPECT_EQ(again, 1);
  EXPECT_NE(out.find(rpb), std::string::npos) << out;
  EXPECT_NE(out.find("--overwrite"), std::string::npos) << out;
  EXPECT_EQ(std::filesystem::last_write_time(rpb), before);
}

TEST(FitCommand, AllVariantsAsJson) {
  test::TempDir dir;
  std::string out;
  const int rc = test::run_command(
      "{ " +
          rfm_fit("--model " + sample("aerial_dlt.json") + " --height-range 700 900 --layers 3 " +
                  "--grid 6x6 --order 1 --denominator common --all-variants --json -o " +
                  dir.file("dlt_RPC.TXT")) +
          " 2>/dev/null; }",
      &out);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["order"], 1);
  EXPECT_EQ(j["denominator"], "common");
  ASSERT_EQ(j["report"]["variants"].size(), 9u);
  // A DLT in UTM is an order-1 common-denominator RFM up to the curvature
  // of UTM -> lon/lat over the scene: far better than the affine one.
  const nlohmann::json& o1c = j["report"]["variants"][7];
  const nlohmann::json& o1n = j["report"]["variants"][8];
  EXPECT_EQ(o1c["order"], 1);
  EXPECT_EQ(o1c["denominator"], "common");
  EXPECT_EQ(o1n["denominator"], "none");
  EXPECT_LT(o1c["check"]["image_px"]["col"]["max"].get<double>(), 0.2);
  EXPECT_LT(100.0 * o1c["check"]["image_px"]["col"]["rms"].get<double>(),
            o1n["check"]["image_px"]["col"]["rms"].get<double>());
  // 108 points on 3 layers: order 3 loses H^3 and still fits.
  EXPECT_EQ(j["report"]["variants"][0]["dropped_terms"][0], "H^3");
  EXPECT_TRUE(std::filesystem::exists(dir.file("dlt_RPC.TXT")));
}

TEST(FitCommand, HeightsFromTheDem) {
  test::TempDir dir;
  std::string out;
  const int rc = test::run_command(
      "{ " +
          rfm_fit("--model " + sample("aerial_frame.json") + " --dem " + sample("aerial_dem.tif") +
                  " --check-grid 9x9 --json -o " + dir.file("f.json")) +
          " 2>/dev/null; }",
      &out);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  const nlohmann::json& v = j["report"]["variants"][0];
  EXPECT_EQ(v["check"]["points"], 81);
  EXPECT_LT(v["check"]["image_px"]["row"]["max"].get<double>(), 1e-5);
  EXPECT_LT(v["check"]["object_m"]["x"]["max"].get<double>(), 1e-5);
  // The layers span the DEM under the footprint (the sample's relief: about
  // 650 to 950 m).
  const RfmModel m = read_model(dir.file("f.json"));
  ASSERT_TRUE(m.ground_validity);
  EXPECT_GT(m.ground_validity->max_height - m.ground_validity->min_height, 100.0);
  EXPECT_NEAR(m.err_rand, j["err_rand_m"].get<double>(), 1e-15);
}

TEST(FitCommand, TooFewPointsNamesTheNeedAndExitsOne) {
  test::TempDir dir;
  std::string out;
  const int rc = test::run_command(
      rfm_fit("--model " + sample("aerial_frame.json") +
              " --height-range 650 950 --grid 2x2 --layers 6 --quiet -o " + dir.file("x.RPB")),
      &out);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("aerial_frame.json"), std::string::npos) << out;
  EXPECT_NE(out.find("order 3 separate needs >= 39 control points (78 unknowns, Table 1), got 24"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--order 2"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.RPB")));
}

TEST(FitCommand, UsageErrorsExitTwo) {
  test::TempDir dir;
  std::string out;
  EXPECT_EQ(test::run_command(rfm_fit("--model " + sample("aerial_frame.json") +
                                      " --height-range 650 950 --order 4 -o " + dir.file("x.RPB")),
                              &out),
            2);
  EXPECT_NE(out.find("--order expects 1, 2 or 3"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(
                rfm_fit("--model " + sample("aerial_frame.json") +
                        " --height-range 650 950 --regularization lots -o " + dir.file("x.RPB")),
                &out),
            2);
  EXPECT_NE(out.find("--regularization"), std::string::npos) << out;
  EXPECT_EQ(
      test::run_command(
          rfm_fit("--model " + sample("aerial_frame.json") + " -o " + dir.file("x.RPB")), &out),
      2);
  EXPECT_NE(out.find("--height-range MIN MAX or --dem DEM"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(rfm_fit("--model " + sample("aerial_frame.json") +
                                      " --height-range 650 950 -o " + dir.file("x.tif")),
                              &out),
            1);
  EXPECT_NE(out.find("x.tif"), std::string::npos) << out;
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

// The paper's SPOT case: order 3 separate reproduces the pushbroom to
// <= 1e-5 px RMS and <= 1e-4 px max at check points with DEM heights, all
// nine variants fit and report, and the written RPB read by GDAL's own
// transformer reproduces the rigorous model at independent check points
// within the maximum the report claims.
TEST(FitCommand, SpotPushbroomReportIsWhatGdalFinds) {
  test::TempDir dir;
  const std::string rpb = dir.file("spot.RPB");
  std::string out;
  ASSERT_EQ(test::run_command(rfm_fit("--model " + sample("spot_pushbroom.json") + " --dem " +
                                      sample("spot_dem.tif") + " --all-variants --quiet -o " + rpb +
                                      " --report " + dir.file("r.json")),
                              &out),
            0)
      << out;
  const nlohmann::json report = nlohmann::json::parse(read_text_file(dir.file("r.json")));
  ASSERT_EQ(report["variants"].size(), 9u);
  for (const nlohmann::json& v : report["variants"]) {
    EXPECT_TRUE(v["fitted"].get<bool>()) << v.dump();
    EXPECT_EQ(v["check"]["points"], 324) << v.dump();
  }
  const nlohmann::json& best = report["variants"][0];
  ASSERT_EQ(best["order"], 3);
  ASSERT_EQ(best["denominator"], "separate");
  const auto& px = best["check"]["image_px"];
  EXPECT_LE(px["row"]["rms"].get<double>(), 1e-5);
  EXPECT_LE(px["col"]["rms"].get<double>(), 1e-5);
  const double reported_max =
      std::max(px["row"]["max"].get<double>(), px["col"]["max"].get<double>());
  EXPECT_LE(reported_max, 1e-4);

  // Independent: the check points again from the rigorous model at DEM
  // heights, through GDAL reading the RPB as the sidecar of an image.
  const auto sensor = read_rigorous_model(sample("spot_pushbroom.json"));
  TerrainPointOptions tp;
  tp.dem_path = sample("spot_dem.tif");
  const TerrainIndependentPoints pts = make_terrain_independent_points(*sensor, tp);
  ASSERT_EQ(pts.check.size(), 324u);
  const std::string tif = dir.file("spot.tif");
  test::write_blank_geotiff(tif, 16, 16);
  const test::GdalRpcOracle gdal(test::gdal_rpc_domain(tif));
  const std::optional<double> worst = test::max_axis_difference(gdal, pts.check);
  ASSERT_TRUE(worst.has_value());
  EXPECT_LE(*worst, reported_max * (1.0 + 1e-6) + 1e-9);
  EXPECT_GT(*worst, 0.0);
}

TEST(FitCommand, BadRigorousModelsAndHeightRangesAreClearErrors) {
  test::TempDir dir;
  std::string out;
  write_file_atomically(dir.file("bad.json"), "{\"type\": \"frame\", \"crs\": \"EPSG:32650\"}",
                        false);
  EXPECT_EQ(test::run_command(rfm_fit("--model " + dir.file("bad.json") +
                                      " --height-range 0 100 -o " + dir.file("o.RPB")),
                              &out),
            1);
  EXPECT_NE(out.find("bad.json"), std::string::npos) << out;
  EXPECT_NE(out.find("image"), std::string::npos) << out;
  // MIN > MAX is refused before any work.
  EXPECT_EQ(test::run_command(rfm_fit("--model " + sample("aerial_frame.json") +
                                      " --height-range 900 100 -o " + dir.file("o.RPB")),
                              &out),
            2);
  EXPECT_NE(out.find("MIN <= MAX"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.RPB")));
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

// --inverse fits eq. 4 and stores it in the JSON model; evaluated directly
// it lands within millimetres of the rigorous ground points, and the RPB
// written beside it is unaffected.
TEST(FitCommand, InverseFormIsStoredInJson) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::run_command(rfm_fit("--model " + sample("spot_pushbroom.json") + " --dem " +
                                      sample("spot_dem.tif") + " --inverse -o " +
                                      dir.file("m.json") + " -o " + dir.file("m.RPB")),
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("Inverse RFM (eq. 4"), std::string::npos) << out;
  const RfmModel m = read_model(dir.file("m.json"));
  ASSERT_TRUE(m.inverse.has_value());
  EXPECT_FALSE(read_model(dir.file("m.RPB")).inverse.has_value());
  const auto sensor = read_rigorous_model(sample("spot_pushbroom.json"));
  TerrainPointOptions tp;
  tp.dem_path = sample("spot_dem.tif");
  const TerrainIndependentPoints pts = make_terrain_independent_points(*sensor, tp);
  double worst_deg = 0.0;
  for (const FitPoint& p : pts.check) {
    const GroundPoint g = evaluate_inverse_rfm(*m.inverse, m.norm, {p.col, p.row}, p.height);
    worst_deg = std::max({worst_deg, std::fabs(g.lon - p.lon), std::fabs(g.lat - p.lat)});
  }
  EXPECT_LT(worst_deg, 1e-6);  // about 0.1 m
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

// The paper's aerial case without distortion: every rational variant of
// order >= 2 reproduces the camera to <= 1e-5 px RMS at check points at DEM
// heights; the plain polynomials cannot (the paper's finding: a central
// projection is a ratio), and all nine variants report.
TEST(FitCommand, AerialFrameEveryRationalVariantOfOrderTwoOrMore) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::run_command("{ " +
                                  rfm_fit("--model " + sample("aerial_frame.json") + " --dem " +
                                          sample("aerial_dem.tif") + " --all-variants --json -o " +
                                          dir.file("a.RPB")) +
                                  " 2>/dev/null; }",
                              &out),
            0)
      << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j["report"]["variants"].size(), 9u);
  for (const nlohmann::json& v : j["report"]["variants"]) {
    ASSERT_TRUE(v["fitted"].get<bool>()) << v.dump();
    const double rms = std::max(v["check"]["image_px"]["row"]["rms"].get<double>(),
                                v["check"]["image_px"]["col"]["rms"].get<double>());
    if (v["order"].get<int>() >= 2 && v["denominator"] != "none") {
      EXPECT_LE(rms, 1e-5) << v["order"] << " " << v["denominator"];
    }
    if (v["denominator"] == "none") {
      EXPECT_GT(rms, 1.0) << v["order"];
    }
  }
}

}  // namespace
}  // namespace rfm
