// The fit accuracy report: closed-form image and object errors, the nine
// variants of the paper's tables on a real RPC, text and JSON layout.
#include "rfm/fit/fit_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/sensors/readers/sensor_model_io.hpp"
#include "support/affine_rfm.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::affine_rfm;

TEST(FitReport, ClosedFormImageAndObjectErrors) {
  const RfmModel m = affine_rfm();
  FitPoints pts;
  for (int i = 0; i < 5; ++i) {
    FitPoint p;
    p.lon = 7.0 + 0.03 * i;
    p.lat = 45.0;
    p.height = 0.0;
    const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
    p.col = q.col - 0.3;                    // model - reference = +0.3 px
    p.row = q.row + (i == 2 ? 0.6 : -0.2);  // -0.2 px, one point +0.6... sign flipped
    pts.push_back(p);
  }
  const AccuracyStats a = evaluate_accuracy(m, pts);
  EXPECT_EQ(a.points, 5u);
  EXPECT_NEAR(a.col_px.rms, 0.3, 1e-9);
  EXPECT_NEAR(a.col_px.max, 0.3, 1e-9);
  EXPECT_NEAR(a.row_px.max, 0.6, 1e-9);
  EXPECT_NEAR(a.row_px.rms, std::sqrt((4 * 0.04 + 0.36) / 5.0), 1e-9);
  EXPECT_EQ(a.object_failures, 0u);
  // 0.3 px = 0.3 * 0.2 / 50 degrees of longitude; one degree of longitude at
  // 45 degrees on WGS84 is 78846.81 m, of latitude 111131.75 m.
  EXPECT_NEAR(a.x_m.rms, 0.3 * 0.2 / 50.0 * 78846.81, 0.01);
  EXPECT_NEAR(a.y_m.max, 0.6 * 0.1 / 80.0 * 111131.75, 0.01);
  EXPECT_NEAR(a.horizontal_rms_per_axis_m(),
              std::sqrt(0.5 * (a.x_m.rms * a.x_m.rms + a.y_m.rms * a.y_m.rms)), 1e-12);
}

FitPoints vendor_grid(const RfmModel& m, int n, int layers, double inset) {
  FitPoints pts;
  const GroundBox b = m.ground_domain();
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        FitPoint p;
        const double fi = inset + (1 - 2 * inset) * i / (n - 1);
        const double fj = inset + (1 - 2 * inset) * j / (n - 1);
        const double fk = layers == 1 ? 0.5 : static_cast<double>(k) / (layers - 1);
        p.lon = b.min_lon + (b.max_lon - b.min_lon) * fi;
        p.lat = b.min_lat + (b.max_lat - b.min_lat) * fj;
        p.height = b.min_height + (b.max_height - b.min_height) * fk;
        const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
        p.col = q.col;
        p.row = q.row;
        pts.push_back(p);
      }
  return pts;
}

TEST(FitReport, AllVariantsOnAVendorRpc) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  const RfmModel vendor = model_from_rpc_metadata(kv, "byte_rpc.tif");
  const FitPoints control = vendor_grid(vendor, 10, 5, 0.0);
  const FitPoints check = vendor_grid(vendor, 14, 4, 0.04);
  FitReport report;
  report.title = "byte_rpc.tif";
  report.pixel_size_mm = 0.012;
  for (const auto& [order, den] : all_fit_variants()) {
    FitOptions o;
    o.order = order;
    o.denominator = den;
    o.regularization = Regularization::none();
    report.variants.push_back(fit_and_evaluate(control, check, o));
  }
  ASSERT_EQ(report.variants.size(), 9u);
  const VariantReport& best = report.variants[0];
  EXPECT_EQ(best.order, 3);
  EXPECT_EQ(best.denominator, Denominator::Separate);
  ASSERT_TRUE(best.fitted && best.check);
  EXPECT_LT(best.check->row_px.max, 1e-6);
  EXPECT_LT(best.check->col_px.max, 1e-6);
  EXPECT_LT(best.check->x_m.max, 1e-4);
  EXPECT_LT(best.check->y_m.max, 1e-4);
  const VariantReport& affine = report.variants[8];
  EXPECT_EQ(affine.order, 1);
  EXPECT_EQ(affine.denominator, Denominator::None);
  ASSERT_TRUE(affine.check);
  EXPECT_GT(affine.check->row_px.rms + affine.check->col_px.rms, 1e-3);  // an affine map is not
                                                                         // the IKONOS RPC
  const std::string text = format_fit_report_text(report);
  EXPECT_NE(text.find("Image space (pixels)"), std::string::npos) << text;
  EXPECT_NE(text.find("Image space (mm, pixel 0.0120 mm)"), std::string::npos) << text;
  EXPECT_NE(text.find("Object space (metres"), std::string::npos) << text;
  EXPECT_NE(text.find("order 2 common"), std::string::npos) << text;

  const nlohmann::json j = nlohmann::json::parse(format_fit_report_json(report));
  ASSERT_EQ(j["variants"].size(), 9u);
  EXPECT_EQ(j["variants"][0]["unknowns"], 78);
  EXPECT_EQ(j["variants"][0]["check"]["points"], 14 * 14 * 4);
  EXPECT_NEAR(j["variants"][8]["check"]["image_mm"]["row"]["rms"].get<double>(),
              affine.check->row_px.rms * 0.012, 1e-12);
  EXPECT_EQ(j["variants"][1]["systems"][0]["name"], "line+sample");
}

TEST(FitReport, VariantThatCannotBeFittedBecomesARowWithTheReason) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  const RfmModel vendor = model_from_rpc_metadata(kv, "byte_rpc.tif");
  const FitPoints control =
      vendor_grid(vendor, 3, 3, 0.0);  // 27 points, 3 values each: no L^3, P^3, H^3
  FitOptions o;
  const VariantReport r = fit_and_evaluate(control, {}, o);
  EXPECT_FALSE(r.fitted);
  EXPECT_NE(r.error.find("needs >= 33 control points (66 unknowns, after dropping"),
            std::string::npos)
      << r.error;
  FitReport report;
  report.variants.push_back(r);
  const std::string text = format_fit_report_text(report);
  EXPECT_NE(text.find("not fitted: "), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(format_fit_report_json(report));
  EXPECT_EQ(j["variants"][0]["fitted"], false);
  EXPECT_NE(j["variants"][0]["error"].get<std::string>().find("needs"), std::string::npos);
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

// Three height layers leave WorldView-1's cubic free to wander between them
// (20 px at check heights): the report must say so, and five layers must
// not trigger the warning.
TEST(FitReportWarnings, CheckPointsFarWorseThanControlPointsAreFlagged) {
  const std::unique_ptr<SensorModel> wv1 =
      read_sensor_model(test::shared_data("rigorous/rpcm_worldview/rpc_WV1.xml"));
  auto unstable_warning = [&](int layers) {
    TerrainPointOptions tp;
    tp.layers = layers;
    tp.heights = HeightRange{-418.0, 584.0};
    const TerrainIndependentPoints pts = make_terrain_independent_points(*wv1, tp);
    const VariantReport r = fit_and_evaluate(pts.control, pts.check, FitOptions{});
    EXPECT_TRUE(r.fitted) << r.error;
    for (const std::string& w : r.diagnostics.warnings)
      if (w.find("unstable between the control points") != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(unstable_warning(3));
  EXPECT_FALSE(unstable_warning(5));
}

}  // namespace
}  // namespace rfm
