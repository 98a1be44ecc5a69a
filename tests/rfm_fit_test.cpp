// The RFM fit: exact recovery of a vendor RPC (GDAL's transformer as the
// oracle), of a projective mapping by the joint common-denominator solve, of
// every variant from points of that variant; refusals and dropped terms;
// Tikhonov regularization on noisy points; the inverse form.
#include "rfm/fit/rfm_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <random>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using ImageOf = std::function<ImagePoint(const GroundPoint&)>;

// An nl x np x nh grid over a ground box (fractions `inset` in from the
// edges), image coordinates from `image_of`.
FitPoints ground_grid(const GroundBox& b, int nl, int np, int nh, const ImageOf& image_of,
                      double inset = 0.0) {
  FitPoints pts;
  auto at = [&](double lo, double hi, int i, int n) {
    const double f = n == 1 ? 0.5 : inset + (1.0 - 2.0 * inset) * i / (n - 1);
    return lo + (hi - lo) * f;
  };
  for (int k = 0; k < nh; ++k)
    for (int j = 0; j < np; ++j)
      for (int i = 0; i < nl; ++i) {
        FitPoint p;
        p.lon = at(b.min_lon, b.max_lon, i, nl);
        p.lat = at(b.min_lat, b.max_lat, j, np);
        p.height = at(b.min_height, b.max_height, k, nh);
        const ImagePoint ip = image_of({p.lon, p.lat, p.height});
        p.col = ip.col;
        p.row = ip.row;
        pts.push_back(p);
      }
  return pts;
}

// Largest image distance (pixels) between a model and the points.
double max_image_error(const RfmModel& m, const FitPoints& pts) {
  double e = 0.0;
  for (const FitPoint& p : pts) {
    const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
    e = std::max({e, std::fabs(q.col - p.col), std::fabs(q.row - p.row)});
  }
  return e;
}

double rms_image_error(const RfmModel& m, const FitPoints& pts) {
  double s = 0.0;
  for (const FitPoint& p : pts) {
    const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
    s += (q.col - p.col) * (q.col - p.col) + (q.row - p.row) * (q.row - p.row);
  }
  return std::sqrt(s / (2.0 * static_cast<double>(pts.size())));
}

FitOptions options(int order, Denominator d, Regularization r = Regularization::none()) {
  FitOptions o;
  o.order = order;
  o.denominator = d;
  o.regularization = r;
  return o;
}

const KeyValues& vendor_domain() {
  static const KeyValues kv =
      test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  return kv;
}

TEST(FitRequirements, Table1) {
  EXPECT_EQ(fit_requirements(3, Denominator::Separate).unknowns, 78);
  EXPECT_EQ(fit_requirements(3, Denominator::Separate).minimum_points, 39);
  EXPECT_EQ(fit_requirements(3, Denominator::Common).unknowns, 59);
  EXPECT_EQ(fit_requirements(3, Denominator::Common).minimum_points, 30);
  EXPECT_EQ(fit_requirements(2, Denominator::Separate).unknowns, 38);
  EXPECT_EQ(fit_requirements(2, Denominator::Separate).minimum_points, 19);
  EXPECT_EQ(fit_requirements(2, Denominator::Common).unknowns, 29);
  EXPECT_EQ(fit_requirements(2, Denominator::Common).minimum_points, 15);
  EXPECT_EQ(fit_requirements(1, Denominator::Separate).minimum_points, 7);
  EXPECT_EQ(fit_requirements(1, Denominator::Common).minimum_points, 6);
  EXPECT_EQ(fit_requirements(1, Denominator::None).minimum_points, 4);
  EXPECT_EQ(fit_requirements(3, Denominator::None).unknowns, 40);
}

TEST(FitNormalization, FromDataWithoutMinimumScale) {
  // A 60 m x 40 m aerial footprint: no 1-degree floor on the scales.
  FitPoints pts;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      pts.push_back({18.0 + 0.0006 * i, -33.9 + 0.0004 * j, 100.0 + 20.0 * i, 1000.0 * j, 800.0 * i,
                     1.0, ""});
  const Normalization exact = normalization_from_points(pts, false);
  EXPECT_NEAR(exact.lon_off, 18.0003, 1e-12);
  EXPECT_NEAR(exact.lon_scale, 0.0003, 1e-12);
  EXPECT_NEAR(exact.lat_scale, 0.0002, 1e-12);
  EXPECT_NEAR(exact.height_off, 110.0, 1e-12);
  EXPECT_NEAR(exact.height_scale, 10.0, 1e-12);
  EXPECT_NEAR(exact.samp_off, 499.5, 1e-12);  // RPC00B: centre based
  EXPECT_NEAR(exact.line_scale, 400.0, 1e-12);
  const Normalization rounded = normalization_from_points(pts, true);
  // Rounded to RPC00B's field resolution, as the doubles nearest the
  // decimals: any writer prints them short and exact.
  EXPECT_EQ(rounded.lon_off, 18.0003);
  EXPECT_EQ(rounded.lon_scale, 0.0003);
  EXPECT_EQ(rounded.lat_off, -33.8998);
  EXPECT_EQ(format_double(rounded.lon_off), "18.0003");
  EXPECT_EQ(rounded.samp_off, 500.0);  // whole pixels, scale rounded up to cover the points
  EXPECT_EQ(rounded.samp_scale, 501.0);
  // One height layer still gets a positive height scale.
  for (FitPoint& p : pts) p.height = 50.0;
  EXPECT_GT(normalization_from_points(pts, false).height_scale, 0.0);
  // Across the antimeridian the longitudes are unwrapped.
  pts[0].lon = 179.9999;
  pts[1].lon = -179.9999;
  pts[2].lon = 179.9999;
  pts[3].lon = -179.9999;
  const Normalization am = normalization_from_points(pts, false);
  EXPECT_NEAR(std::fabs(am.lon_off), 180.0, 1e-9);
  EXPECT_NEAR(am.lon_scale, 0.0001, 1e-9);
}

TEST(FitRfm, RecoversVendorRpcExactly) {
  const RfmModel vendor = model_from_rpc_metadata(vendor_domain(), "byte_rpc.tif");
  const test::GdalRpcOracle gdal(vendor_domain());
  const ImageOf by_gdal = [&](const GroundPoint& g) {
    ImagePoint p;
    EXPECT_TRUE(gdal.ground_to_image(g, p));
    return p;
  };
  const GroundBox box = vendor.ground_domain();
  const FitPoints control = ground_grid(box, 10, 10, 5, by_gdal);
  const FitPoints check = ground_grid(box, 17, 13, 7, by_gdal, 0.03);
  const FitResult fit = fit_rfm(control, options(3, Denominator::Separate));
  EXPECT_LT(max_image_error(fit.model, control), 1e-6);
  EXPECT_LT(max_image_error(fit.model, check), 1e-6);
  EXPECT_EQ(fit.model.denominator(), Denominator::Separate);
  EXPECT_EQ(fit.model.order(), 3);
  const FitDiagnostics& d = fit.diagnostics;
  ASSERT_EQ(d.systems.size(), 2u);
  EXPECT_EQ(d.systems[0].unknowns, 39);
  EXPECT_EQ(d.systems[0].equations, 500);
  EXPECT_TRUE(d.systems[0].converged);
  EXPECT_GE(d.max_iterations(), 1);
  EXPECT_GT(d.max_condition_number(), 1.0);
  EXPECT_TRUE(std::isfinite(d.max_condition_number()));
  EXPECT_TRUE(d.dropped_terms.empty());
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  EXPECT_EQ(d.height_layers, 4);  // capped count: >= 4 layers
  // GDAL's own transformer reads the fitted model the same way.
  const test::GdalRpcOracle fitted(rpc_metadata_from_model(fit.model));
  const std::optional<double> gdal_diff = test::max_axis_difference(fitted, check);
  ASSERT_TRUE(gdal_diff.has_value());
  EXPECT_LT(*gdal_diff, 1e-6);
}

// A projective (DLT) mapping of the ground variables: an order-1 RFM with a
// common denominator represents it exactly.
ImagePoint projective(const GroundPoint& g) {
  const double x = (g.lon - 10.0) * 1000.0, y = (g.lat - 45.0) * 1000.0, z = g.height / 100.0;
  const double w = 1.0 + 0.002 * x - 0.003 * y + 0.01 * z;
  return {(1500.0 + 900.0 * x + 30.0 * y - 40.0 * z) / w,
          (1200.0 - 20.0 * x - 950.0 * y + 60.0 * z) / w};
}

TEST(FitRfm, ProjectiveMappingByJointCommonDenominator) {
  // Six points in general position: the joint system (11 unknowns, 12
  // equations) is determined, the separate one (7 per axis) is not.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  FitPoints control;
  for (int i = 0; i < 6; ++i) {
    FitPoint p;
    p.lon = 10.0 + 1e-3 * u(rng);
    p.lat = 45.0 + 1e-3 * u(rng);
    p.height = 200.0 * u(rng) + 300.0;
    const ImagePoint ip = projective({p.lon, p.lat, p.height});
    p.col = ip.col;
    p.row = ip.row;
    control.push_back(p);
  }
  const FitResult fit = fit_rfm(control, options(1, Denominator::Common));
  ASSERT_EQ(fit.diagnostics.systems.size(), 1u);
  EXPECT_EQ(fit.diagnostics.systems[0].name, "line+sample");
  EXPECT_EQ(fit.diagnostics.systems[0].unknowns, 11);
  EXPECT_EQ(fit.model.denominator(), Denominator::Common);
  GroundBox box{10.0 - 4e-4, 10.0 + 4e-4, 45.0 - 4e-4, 45.0 + 4e-4, 250.0, 350.0};
  const FitPoints check = ground_grid(box, 9, 9, 3, projective);
  EXPECT_LT(max_image_error(fit.model, check), 1e-7);
  try {
    fit_rfm(control, options(1, Denominator::Separate));
    ADD_FAILURE() << "six points accepted for order 1 separate";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("order 1 separate needs >= 7 control points"),
              std::string::npos)
        << e.what();
    // The library names the option field; the CLI says --denominator common.
    EXPECT_NE(std::string(e.what()).find("use denominator common"), std::string::npos) << e.what();
    const ErrorSuggestion::Settings common = {{"FitOptions.denominator", "common"}};
    ASSERT_EQ(e.suggestion().alternatives.size(), 1u);
    EXPECT_EQ(e.suggestion().alternatives[0], common);
  }
}

TEST(FitRfm, DltCameraInItsOwnCartesianCrsIsAnExactOrder1CommonRfm) {
  // The sample DLT (eq. 8) maps UTM X, Y, Z projectively to the image. Its
  // points in the camera's CRS, put into the ground slots by an affine map
  // (which keeps the mapping projective), are fitted exactly by the joint
  // order-1 common-denominator solve (11 unknowns).
  const auto dlt = read_rigorous_model(std::string(RFM_SOURCE_DIR) + "/samples/aerial_dlt.json");
  TerrainPointOptions tp;
  tp.heights = HeightRange{650.0, 950.0};
  tp.control_grid = 3;
  tp.layers = 2;
  tp.check_grid = 7;
  const TerrainIndependentPoints pts = make_terrain_independent_points(*dlt, tp);
  auto to_fit = [](const CartesianFitPoints& in) {
    FitPoints out;
    for (const CartesianFitPoint& c : in)
      out.push_back({c.x * 1e-5, c.y * 1e-5, c.z, c.col, c.row, 1.0, c.id});
    return out;
  };
  const FitPoints control = to_fit(pts.control_cartesian), check = to_fit(pts.check_cartesian);
  ASSERT_EQ(control.size(), 18u);
  const FitResult fit = fit_rfm(control, options(1, Denominator::Common));
  EXPECT_EQ(fit.diagnostics.systems.size(), 1u);
  EXPECT_LT(max_image_error(fit.model, check), 1e-6);
  // The same points in lon/lat carry the curvature of UTM: not exact.
  const FitResult geographic = fit_rfm(pts.control, options(1, Denominator::Common));
  EXPECT_GT(max_image_error(geographic.model, pts.check), 1e-4);
}

// A random model of a given variant whose denominators stay near 1.
RfmModel random_model(int order, Denominator d, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RfmModel m;
  m.norm = {5000.0, 4000.0, 36.5, -118.2, 1500.0, 5100.0, 4100.0, 0.05, 0.06, 800.0};
  const int k = term_count_for_order(order);
  for (int j = 0; j < k; ++j) {
    const double size = j == 0 ? 0.02 : j < 4 ? 1.0 : 0.03;
    m.line_num[j] = size * u(rng);
    m.samp_num[j] = size * u(rng);
    if (d != Denominator::None && j > 0) {
      m.line_den[j] = 0.05 * u(rng);
      m.samp_den[j] = 0.05 * u(rng);
    }
  }
  m.line_num[2] += 1.0;
  m.samp_num[1] += 1.0;
  m.line_den[0] = m.samp_den[0] = 1.0;
  if (d == Denominator::Common) m.samp_den = m.line_den;
  return m;
}

TEST(FitRfm, EveryVariantFitsItsOwnPointsExactly) {
  for (int order = 1; order <= 3; ++order) {
    for (Denominator d : {Denominator::Separate, Denominator::Common, Denominator::None}) {
      SCOPED_TRACE("order " + std::to_string(order) + " " + to_string(d));
      const RfmModel truth = random_model(order, d, static_cast<unsigned>(order * 10 + int(d)));
      const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
      const GroundBox box = truth.ground_domain();
      const FitPoints control = ground_grid(box, 8, 7, 5, image_of);
      const FitPoints check = ground_grid(box, 11, 9, 6, image_of, 0.05);
      const FitResult fit = fit_rfm(control, options(order, d));
      EXPECT_LT(max_image_error(fit.model, check), 1e-6);
      EXPECT_EQ(fit.model.order(), order);
      EXPECT_EQ(fit.model.denominator(), d);
      const int systems = d == Denominator::Common ? 1 : 2;
      ASSERT_EQ(static_cast<int>(fit.diagnostics.systems.size()), systems);
      EXPECT_EQ(fit.diagnostics.systems[0].unknowns * systems, fit_requirements(order, d).unknowns);
      EXPECT_TRUE(fit.diagnostics.warnings.empty());
    }
  }
}

TEST(FitRfm, SmallAerialFrameFitsAsWellAsASatelliteScene) {
  // A pinhole camera 300 m above a 150 m footprint (about 0.0014 degrees):
  // ground -> ECEF -> camera. Curvature makes it not quite projective in
  // lon/lat; an order-3 RFM absorbs that without any scale floor.
  constexpr double kPi = 3.14159265358979323846;
  auto ecef = [&](double lon, double lat, double h, double out[3]) {
    const double a = 6378137.0, e2 = 6.69437999014e-3;
    const double sl = std::sin(lat * kPi / 180), cl = std::cos(lat * kPi / 180);
    const double n = a / std::sqrt(1 - e2 * sl * sl);
    out[0] = (n + h) * cl * std::cos(lon * kPi / 180);
    out[1] = (n + h) * cl * std::sin(lon * kPi / 180);
    out[2] = (n * (1 - e2) + h) * sl;
  };
  const double lon0 = 25.1, lat0 = -29.6;
  double c0[3];
  ecef(lon0, lat0, 1300.0, c0);
  const double sl = std::sin(lat0 * kPi / 180), cl = std::cos(lat0 * kPi / 180);
  const double so = std::sin(lon0 * kPi / 180), co = std::cos(lon0 * kPi / 180);
  const ImageOf camera = [&](const GroundPoint& g) {
    double x[3];
    ecef(g.lon, g.lat, g.height, x);
    const double d[3] = {x[0] - c0[0], x[1] - c0[1], x[2] - c0[2]};
    const double east = -so * d[0] + co * d[1];
    const double north = -sl * co * d[0] - sl * so * d[1] + cl * d[2];
    const double up = cl * co * d[0] + cl * so * d[1] + sl * d[2];
    const double f = 4000.0;  // pixels; a slightly tilted view
    const double depth = -up + 0.05 * east;
    return ImagePoint{2000.0 + f * east / depth, 1500.0 - f * north / depth};
  };
  const GroundBox box{lon0 - 0.0008, lon0 + 0.0008, lat0 - 0.0006, lat0 + 0.0006, 950.0, 1050.0};
  const FitPoints control = ground_grid(box, 10, 10, 5, camera);
  const FitPoints check = ground_grid(box, 15, 15, 7, camera, 0.03);
  const FitResult fit = fit_rfm(control, options(3, Denominator::Separate));
  EXPECT_LT(fit.model.norm.lon_scale, 0.001);
  EXPECT_LT(max_image_error(fit.model, check), 1e-4);
  // Nearly projective points leave a common factor of the separate
  // numerators and denominators undetermined: without regularization the
  // reweighting wanders along that family and says so; the iterate kept has
  // no pole inside the domain, or the pole is reported.
  bool pole_reported = false, wandering_reported = false;
  for (const std::string& w : fit.diagnostics.warnings) {
    pole_reported |= w.find("changes sign inside the domain") != std::string::npos;
    wandering_reported |= w.find("did not converge") != std::string::npos;
  }
  EXPECT_TRUE(wandering_reported);
  EXPECT_TRUE(pole_reported || fit.diagnostics.min_denominator > 0.0);
  // --regularization auto raises lambda until the denominators keep away
  // from zero, and stays accurate.
  const FitResult stable =
      fit_rfm(control, options(3, Denominator::Separate, Regularization::automatic()));
  EXPECT_GE(stable.diagnostics.min_denominator, 0.05);
  EXPECT_GT(stable.diagnostics.max_lambda(), 0.0);
  EXPECT_LT(max_image_error(stable.model, check), 1e-5);
  // The order-1 common-denominator RFM (a DLT) leaves only the curvature.
  const FitResult dlt = fit_rfm(control, options(1, Denominator::Common));
  EXPECT_LT(max_image_error(dlt.model, check), 0.05);
}

TEST(FitRfm, TooFewPointsSaysWhatIsNeeded) {
  const RfmModel truth = random_model(3, Denominator::Separate, 3);
  const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
  const FitPoints control = ground_grid(truth.ground_domain(), 5, 5, 1, image_of);
  FitPoints layered = control;  // 25 points on 5 layers
  for (std::size_t i = 0; i < layered.size(); ++i)
    layered[i].height = truth.norm.height_off + 100.0 * static_cast<double>(i % 5);
  try {
    fit_rfm(layered, options(3, Denominator::Separate));
    ADD_FAILURE() << "25 points accepted for order 3 separate";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(
        msg.find("order 3 separate needs >= 39 control points (78 unknowns, Table 1), got 25"),
        std::string::npos)
        << msg;
    EXPECT_NE(msg.find("use order 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("add points"), std::string::npos) << msg;
    const ErrorSuggestion::Settings order2 = {{"FitOptions.order", "2"}};
    ASSERT_EQ(e.suggestion().alternatives.size(), 1u);
    EXPECT_EQ(e.suggestion().alternatives[0], order2);
    EXPECT_EQ(e.suggestion().otherwise, "add points");
  }
}

TEST(FitRfm, OneHeightLayerDropsEveryHeightTerm) {
  const RfmModel truth = random_model(3, Denominator::Separate, 5);
  const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
  GroundBox box = truth.ground_domain();
  box.min_height = box.max_height = 700.0;
  const FitPoints control = ground_grid(box, 9, 9, 1, image_of);
  const FitResult fit = fit_rfm(control, options(3, Denominator::Separate));
  const FitDiagnostics& d = fit.diagnostics;
  EXPECT_EQ(d.height_layers, 1);
  EXPECT_EQ(d.dropped_terms.size(), 10u);  // every term with H
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings[0].find("1 height layer"), std::string::npos) << d.warnings[0];
  for (int j = 0; j < kTermCount; ++j) {
    if (kTermExponents[j].h == 0) continue;
    EXPECT_EQ(fit.model.line_num[j], 0.0) << term_name(j);
    EXPECT_EQ(fit.model.samp_den[j], 0.0) << term_name(j);
  }
  EXPECT_GT(fit.model.norm.height_scale, 0.0);
  // Exact on the layer; off the layer the model does not move (no wild
  // height extrapolation).
  const FitPoints check = ground_grid(box, 13, 11, 1, image_of, 0.05);
  EXPECT_LT(max_image_error(fit.model, check), 1e-6);
  const GroundPoint g{check[40].lon, check[40].lat, 2500.0};
  const ImagePoint far = ground_to_image(fit.model, g);
  EXPECT_NEAR(far.col, check[40].col, 1e-6);
  EXPECT_NEAR(far.row, check[40].row, 1e-6);
}

TEST(FitRfm, TwoHeightLayersDropHigherPowersOfHeight) {
  const RfmModel truth = random_model(3, Denominator::Separate, 6);
  const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
  const FitPoints control = ground_grid(truth.ground_domain(), 9, 9, 2, image_of);
  const FitResult fit = fit_rfm(control, options(3, Denominator::Separate));
  const std::vector<std::string> expected = {"H^2", "LH^2", "PH^2", "H^3"};
  EXPECT_EQ(fit.diagnostics.dropped_terms, expected);
  EXPECT_EQ(fit.diagnostics.height_layers, 2);
  EXPECT_EQ(fit.diagnostics.systems[0].unknowns, 2 * 16 - 1);
}

TEST(FitRfm, DenominatorNearZeroInsideTheDomainIsReported) {
  RfmModel truth = random_model(1, Denominator::Common, 9);
  truth.line_den = {};
  truth.line_den[0] = 1.0;
  truth.line_den[1] = 0.97;  // 0.03 at the western edge
  truth.samp_den = truth.line_den;
  const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
  const FitPoints control = ground_grid(truth.ground_domain(), 6, 6, 3, image_of);
  FitOptions o = options(1, Denominator::Common);
  o.rpc00b_normalization = false;  // the domain of the fit = that of the truth
  const FitResult fit = fit_rfm(control, o);
  EXPECT_NEAR(fit.diagnostics.min_denominator, 0.03, 1e-6);
  ASSERT_EQ(fit.diagnostics.warnings.size(), 1u);
  EXPECT_NE(fit.diagnostics.warnings[0].find("comes near zero"), std::string::npos);
  // A well-behaved model has no warning.
  const FitResult good = fit_rfm(control, options(1, Denominator::None));
  EXPECT_TRUE(good.diagnostics.warnings.empty());
}

TEST(FitRfm, RegularizationChoosesLambdaAndReducesCheckErrorOnNoisyPoints) {
  const RfmModel vendor = model_from_rpc_metadata(vendor_domain(), "byte_rpc.tif");
  const ImageOf truth = [&](const GroundPoint& g) { return ground_to_image(vendor, g); };
  const GroundBox box = vendor.ground_domain();
  FitPoints control = ground_grid(box, 7, 7, 3, truth);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (FitPoint& p : control) {
    p.col += noise(rng);
    p.row += noise(rng);
  }
  const FitPoints check = ground_grid(box, 21, 21, 7, truth);
  const FitResult plain = fit_rfm(control, options(3, Denominator::Separate));
  const FitResult reg =
      fit_rfm(control, options(3, Denominator::Separate, Regularization::automatic()));
  const double plain_rms = rms_image_error(plain.model, check);
  const double reg_rms = rms_image_error(reg.model, check);
  EXPECT_GT(reg.diagnostics.max_lambda(), 0.0);
  EXPECT_EQ(plain.diagnostics.max_lambda(), 0.0);
  EXPECT_LT(reg_rms, 0.8 * plain_rms) << "plain " << plain_rms << " regularized " << reg_rms;
  // A fixed value is used as given.
  const FitResult fixed =
      fit_rfm(control, options(3, Denominator::Separate, Regularization::fixed(1e-3)));
  EXPECT_EQ(fixed.diagnostics.systems[0].lambda, 1e-3);
  EXPECT_EQ(to_string(regularization_from_string("1e-3")), "0.001");
  EXPECT_THROW(regularization_from_string("-1"), Error);
}

TEST(FitRfm, APrioriSigmaWeighsThePoints) {
  const RfmModel truth = random_model(2, Denominator::Common, 13);
  const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
  FitPoints control = ground_grid(truth.ground_domain(), 6, 6, 4, image_of);
  const FitPoints check = ground_grid(truth.ground_domain(), 9, 9, 5, image_of, 0.05);
  control[17].col += 25.0;  // a blunder...
  const FitOptions o = options(2, Denominator::Common);
  EXPECT_GT(max_image_error(fit_rfm(control, o).model, check), 0.1);
  control[17].sigma_px = 1e9;  // ...that its sigma weighs out
  EXPECT_LT(max_image_error(fit_rfm(control, o).model, check), 1e-6);
}

TEST(FitRfm, AutoRegularizationKeepsExactDataExact) {
  const RfmModel truth = random_model(3, Denominator::Separate, 11);
  const ImageOf image_of = [&](const GroundPoint& g) { return ground_to_image(truth, g); };
  const FitPoints control = ground_grid(truth.ground_domain(), 8, 8, 5, image_of);
  const FitPoints check = ground_grid(truth.ground_domain(), 11, 9, 6, image_of, 0.05);
  const FitResult fit =
      fit_rfm(control, options(3, Denominator::Separate, Regularization::automatic()));
  EXPECT_LT(max_image_error(fit.model, check), 1e-5);
}

TEST(FitInverseRfm, ProjectiveInverseIsExactWithCommonDenominator) {
  // The inverse of a DLT at a given height is a plane homography whose
  // entries are polynomials in the height: a ratio of cubics in (col, row,
  // h) with one denominator.
  const GroundBox box{10.0 - 5e-4, 10.0 + 5e-4, 45.0 - 5e-4, 45.0 + 5e-4, 200.0, 400.0};
  const FitPoints control = ground_grid(box, 8, 8, 5, projective);
  const InverseFitResult fit = fit_inverse_rfm(control, options(3, Denominator::Common));
  EXPECT_EQ(fit.diagnostics.systems[0].name, "lon+lat");
  const FitPoints check = ground_grid(box, 11, 11, 4, projective, 0.05);
  double err = 0.0;
  for (const FitPoint& p : check) {
    const GroundPoint g = evaluate_inverse_rfm(fit.inverse, fit.norm, {p.col, p.row}, p.height);
    err = std::max({err, std::fabs(g.lon - p.lon) * 1e5, std::fabs(g.lat - p.lat) * 1e5});
  }
  EXPECT_LT(err, 1e-5);  // about a metre per 1e5: sub-0.1 mm
}

TEST(FitInverseRfm, VendorInverseToCentimetres) {
  const RfmModel vendor = model_from_rpc_metadata(vendor_domain(), "byte_rpc.tif");
  const ImageOf truth = [&](const GroundPoint& g) { return ground_to_image(vendor, g); };
  const GroundBox box = vendor.ground_domain();
  const FitPoints control = ground_grid(box, 12, 12, 5, truth);
  const InverseFitResult fit = fit_inverse_rfm(control, options(3, Denominator::Separate));
  const FitPoints check = ground_grid(box, 15, 15, 6, truth, 0.05);
  double err_m = 0.0;
  for (const FitPoint& p : check) {
    const GroundPoint g = evaluate_inverse_rfm(fit.inverse, fit.norm, {p.col, p.row}, p.height);
    err_m = std::max({err_m, std::fabs(g.lon - p.lon) * 111000.0 * std::cos(p.lat * 0.01745),
                      std::fabs(g.lat - p.lat) * 111000.0});
  }
  EXPECT_LT(err_m, 0.01);
}

}  // namespace
}  // namespace rfm
