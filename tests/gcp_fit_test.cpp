// The terrain-dependent fit (gcp_fit.hpp) on GCPs simulated from the
// SPOT-like rigorous pushbroom sample: noise-free, 0.3 px noise at 4, 2 and 1
// heights, gross outliers. Accuracy is always measured against the rigorous
// model at independent points.
#include "rfm/fit/gcp_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <set>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/error.hpp"
#include "support/gcp_simulation.hpp"

namespace {

using namespace rfm;

const SensorModel& spot() {
  return test::sample_sensor("spot_pushbroom.json");
}

// GCPs from the SPOT-like sample (tests/support/gcp_simulation.hpp).
FitPoints simulate(std::size_t n, const std::vector<double>& heights, double sigma, unsigned seed,
                   bool uniform = false) {
  return test::simulate_gcps(spot(), n, heights, sigma, seed, uniform);
}

double rms(const RfmModel& m, const FitPoints& truth) {
  return test::rms_against(m, truth);
}

// The given variant, not chosen.
GcpFitOptions fixed_variant(int order, Denominator d) {
  GcpFitOptions o;
  o.auto_order = o.auto_denominator = false;
  o.fit.order = order;
  o.fit.denominator = d;
  return o;
}

const std::vector<double> kFourHeights{500.0, 1650.0, 2800.0, 4000.0};

TEST(GcpFit, NoiseFreeGcpsReproduceTheModelAsWellAsTheRigorousFit) {
  // The rigorous-model fit: 10 x 10 grid x 5 layers, 500-4000 m.
  TerrainPointOptions tp;
  tp.heights = HeightRange{500.0, 4000.0};
  const TerrainIndependentPoints grid =
      make_terrain_independent_points(spot(), tp, nullptr, nullptr);
  const FitResult rigorous = fit_rfm(grid.control, FitOptions{});
  // The same number of GCPs, at random places and heights.
  const FitPoints gcps = simulate(500, {500.0, 4000.0}, 0.0, 11, true);
  GcpFitOptions o;
  const GcpFitResult r = fit_rfm_to_gcps(gcps, {}, o);
  const FitPoints check = simulate(400, {500.0, 4000.0}, 0.0, 12, true);
  const double e_rigorous = rms(rigorous.model, check);
  const double e_gcp = rms(r.model, check);
  std::printf("noise-free check RMS: rigorous-model fit %.3g px, GCP fit %.3g px\n", e_rigorous,
              e_gcp);
  EXPECT_LT(e_gcp, 1e-3);
  EXPECT_LT(e_gcp, 3.0 * e_rigorous + 1e-4);
  EXPECT_TRUE(r.outliers.empty());
}

// The fit choosing both order and denominator by cross-validation.
GcpFitResult fit_choosing_variant(const FitPoints& gcps) {
  GcpFitOptions o;
  o.auto_order = true;
  o.auto_denominator = true;
  return fit_rfm_to_gcps(gcps, {}, o);
}

TEST(GcpFit, NoisyGcpsAtFourHeightsAutoOrder) {
  const FitPoints gcps = simulate(144, kFourHeights, 0.3, 21);
  const FitPoints check = simulate(400, {500.0, 4000.0}, 0.0, 22, true);
  const GcpFitResult r = fit_choosing_variant(gcps);
  const double e = rms(r.model, check);
  std::printf("144 GCPs, 4 heights, 0.3 px: order %d %s, check RMS %.4f px\n", r.report.order,
              to_string(r.report.denominator), e);
  EXPECT_LE(e, 0.15);
  EXPECT_FALSE(r.candidates.empty());
  for (const CandidateScore& c : r.candidates)
    if (c.fitted) {
      EXPECT_GT(c.cv_rms_px, 0.2);  // held out: at least the noise
    }
  // The fixed order 3 separate model overfits and is worse than the choice.
  const GcpFitOptions fixed = fixed_variant(3, Denominator::Separate);
  const GcpFitResult r3 = fit_rfm_to_gcps(gcps, {}, fixed);
  EXPECT_GE(rms(r3.model, check), e);
  EXPECT_TRUE(r.outliers.empty());
}

TEST(GcpFit, TwoHeightsDropTheHigherHeightTermsAndHoldInsideTheRange) {
  const FitPoints gcps = simulate(72, {800.0, 3600.0}, 0.3, 31);
  const FitPoints check = simulate(300, {800.0, 3600.0}, 0.0, 32, true);
  const GcpFitResult r = fit_choosing_variant(gcps);
  const double e = rms(r.model, check);
  std::printf("72 GCPs, 2 heights, 0.3 px: order %d %s, check RMS %.4f px\n", r.report.order,
              to_string(r.report.denominator), e);
  EXPECT_LE(e, 0.5);
  // A fixed order 3 drops every power of H above 1 and says so.
  const GcpFitResult r3 = fit_rfm_to_gcps(gcps, {}, fixed_variant(3, Denominator::Separate));
  bool said = false;
  for (const std::string& n : r3.notes) said |= n.find("2 heights") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_LE(rms(r3.model, check), 0.5);
}

TEST(GcpFit, OneHeightIsRefusedWithTheReason) {
  const FitPoints gcps = simulate(25, {1200.0}, 0.3, 41);
  GcpFitOptions o;
  o.auto_order = true;
  try {
    fit_rfm_to_gcps(gcps, {}, o);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lie at one height"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rfm refine"), std::string::npos) << e.what();
  }
}

TEST(GcpFit, NarrowHeightRangeIsReported) {
  // 60 GCPs between 1000 and 1003 m: about 1 px of relief displacement.
  const FitPoints gcps = simulate(60, {1000.0, 1003.0}, 0.3, 45, true);
  GcpFitOptions o;
  o.fit.order = 1;
  o.auto_order = false;
  const GcpFitResult r = fit_rfm_to_gcps(gcps, {}, o);
  bool said = false;
  for (const std::string& n : r.notes) said |= n.find("weakly determined") != std::string::npos;
  EXPECT_TRUE(said);
  // A wide range says nothing of the kind.
  const GcpFitResult wide = fit_rfm_to_gcps(simulate(60, kFourHeights, 0.3, 46), {}, o);
  for (const std::string& n : wide.notes) EXPECT_EQ(n.find("weakly determined"), std::string::npos);
}

TEST(GcpFit, TooFewPointsListsTheVariantsTheySupport) {
  const FitPoints gcps = simulate(12, kFourHeights, 0.0, 51);
  try {
    fit_rfm_to_gcps(gcps, {}, fixed_variant(3, Denominator::Separate));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("order 3 separate needs >= 39"), std::string::npos) << m;
    EXPECT_NE(m.find("these points support: order 2 none, order 1 separate, order 1 common, "
                     "order 1 none"),
              std::string::npos)
        << m;
  }
}

TEST(GcpFit, GrossOutliersAreFoundAndDoNotChangeTheResult) {
  FitPoints gcps = simulate(100, kFourHeights, 0.3, 61);
  const FitPoints clean = gcps;
  std::set<std::string> planted;
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> size(15.0, 60.0), angle(0.0, 6.283185307179586);
  for (std::size_t i = 3; i < 100; i += 20) {
    const double s = size(rng), a = angle(rng);
    gcps[i].col += s * std::cos(a);
    gcps[i].row += s * std::sin(a);
    planted.insert(gcps[i].id);
  }
  const FitPoints check = simulate(300, {500.0, 4000.0}, 0.0, 63, true);
  GcpFitOptions o;
  o.fit.order = 2;
  o.auto_order = false;
  const GcpFitResult with = fit_rfm_to_gcps(gcps, {}, o);
  const GcpFitResult without = fit_rfm_to_gcps(clean, {}, o);
  std::set<std::string> found;
  for (const GcpOutlier& x : with.outliers) found.insert(x.id);
  EXPECT_EQ(found, planted);
  const double e_with = rms(with.model, check), e_without = rms(without.model, check);
  std::printf("outliers: check RMS with %.4f px, without %.4f px\n", e_with, e_without);
  EXPECT_NEAR(e_with, e_without, 0.1 * e_without);
  EXPECT_LT(e_with, 0.2);
}

}  // namespace
