// The GCP fit with its defaults on the simulated cases a user meets: few
// GCPs over strong relief, two or three heights, an aerial frame, gross
// errors (blunders) among the points; and the refusals (too many blunders,
// one image line, collinear points). GCPs come from the repository's
// rigorous samples; accuracy is measured against the rigorous model over
// the whole image and height range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <set>
#include <string>

#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/fit/gcp_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/util/error.hpp"
#include "support/gcp_simulation.hpp"

namespace {

using namespace rfm;
using rfm::test::add_blunders;
using rfm::test::rms_against;
using rfm::test::sample_sensor;
using rfm::test::simulate_gcps;

const std::vector<double> kSpotHeights5{500.0, 1375.0, 2250.0, 3125.0, 4000.0};
const std::vector<double> kSpotHeights3{500.0, 2250.0, 4000.0};
const std::vector<double> kSpotHeights2{500.0, 4000.0};
const std::vector<double> kAerialHeights4{650.0, 750.0, 850.0, 950.0};

struct Case {
  const char* name;
  const char* sample;
  std::size_t n;
  std::vector<double> heights;
  double sigma;
  double limit_px;  // check RMS over the image and the height range
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class GcpDefaults : public ::testing::TestWithParam<Case> {};

TEST_P(GcpDefaults, CheckRmsWithinTheLimitAndNoPole) {
  const Case& c = GetParam();
  const SensorModel& s = sample_sensor(c.sample);
  const FitPoints gcps = simulate_gcps(s, c.n, c.heights, c.sigma, 101);
  const FitPoints check = simulate_gcps(s, 400, c.heights, 0.0, 102, true);
  const GcpFitResult r = fit_rfm_to_gcps(gcps, {}, GcpFitOptions{});
  const double e = rms_against(r.model, check);
  std::printf(
      "%s %zu GCPs/%zu heights/%.1f px: order %d %s, check RMS %.3f px (max %.3f), "
      "expected %.3f, control %.3f\n",
      c.sample, c.n, c.heights.size(), c.sigma, r.report.order, to_string(r.report.denominator), e,
      rfm::test::max_against(r.model, check), r.expected_rms_px, control_rms_px(r));
  EXPECT_LE(e, c.limit_px);
  EXPECT_TRUE(r.outliers.empty());
  EXPECT_GT(r.expected_rms_px, 0.0);
  RfmModel m = r.model;
  m.ground_validity = ground_box_of_points(r.control, m.norm.lon_off);
  EXPECT_EQ(pole_description(m), "");
}

INSTANTIATE_TEST_SUITE_P(
    MustShow, GcpDefaults,
    ::testing::Values(
        Case{"Spot40Gcps5Heights", "spot_pushbroom.json", 40, kSpotHeights5, 0.5, 0.5},
        Case{"Spot60Gcps3Heights", "spot_pushbroom.json", 60, kSpotHeights3, 1.0, 1.2},
        Case{"Spot72Gcps2Heights", "spot_pushbroom.json", 72, kSpotHeights2, 0.3, 0.5},
        Case{"Spot200Gcps5Heights", "spot_pushbroom.json", 200, kSpotHeights5, 0.3, 0.2},
        Case{"Aerial50Gcps4Heights", "aerial_frame.json", 50, kAerialHeights4, 0.5, 0.6}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

struct BlunderCase {
  const char* name;
  const char* sample;
  std::size_t n;
  std::size_t blunders;
  std::vector<double> heights;
};

void PrintTo(const BlunderCase& c, std::ostream* os) {
  *os << c.name;
}

class GcpBlunders : public ::testing::TestWithParam<BlunderCase> {};

TEST_P(GcpBlunders, EveryBlunderFoundNoGoodPointAndTheCleanAccuracy) {
  const BlunderCase& c = GetParam();
  const SensorModel& s = sample_sensor(c.sample);
  FitPoints gcps = simulate_gcps(s, c.n, c.heights, 0.5, 201);
  const std::set<std::string> planted = add_blunders(gcps, c.blunders, 202);
  // The fit without the blunders: the same good points.
  FitPoints clean;
  for (const FitPoint& p : gcps)
    if (!planted.count(p.id)) clean.push_back(p);
  const FitPoints check = simulate_gcps(s, 400, c.heights, 0.0, 203, true);
  const GcpFitResult with = fit_rfm_to_gcps(gcps, {}, GcpFitOptions{});
  const GcpFitResult without = fit_rfm_to_gcps(clean, {}, GcpFitOptions{});
  std::set<std::string> found;
  for (const GcpOutlier& o : with.outliers) found.insert(o.id);
  EXPECT_EQ(found, planted);
  const double e_with = rms_against(with.model, check),
               e_without = rms_against(without.model, check);
  std::printf("%s %zu blunders in %zu: found %zu, check RMS %.3f px (without blunders %.3f)\n",
              c.sample, c.blunders, c.n, found.size(), e_with, e_without);
  EXPECT_LE(e_with, 1.1 * e_without);
}

INSTANTIATE_TEST_SUITE_P(
    MustShow, GcpBlunders,
    ::testing::Values(BlunderCase{"Spot3In40", "spot_pushbroom.json", 40, 3, kSpotHeights5},
                      BlunderCase{"Spot10In100", "spot_pushbroom.json", 100, 10, kSpotHeights5},
                      BlunderCase{"Aerial4In50", "aerial_frame.json", 50, 4, kAerialHeights4}),
    [](const ::testing::TestParamInfo<BlunderCase>& i) { return std::string(i.param.name); });

TEST(GcpBlunders, NineInThirtyFoundOrRefusedWithTheCount) {
  const SensorModel& s = sample_sensor("spot_pushbroom.json");
  FitPoints gcps = simulate_gcps(s, 30, kSpotHeights5, 0.5, 301);
  const std::set<std::string> planted = add_blunders(gcps, 9, 302);
  try {
    const GcpFitResult r = fit_rfm_to_gcps(gcps, {}, GcpFitOptions{});
    std::set<std::string> found;
    for (const GcpOutlier& o : r.outliers) found.insert(o.id);
    EXPECT_EQ(found, planted);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(" of 30 points disagree"), std::string::npos) << e.what();
  }
}

TEST(GcpBlunders, HalfTheGcpsWrongIsRefusedWithHowManyAndHowFar) {
  const SensorModel& s = sample_sensor("spot_pushbroom.json");
  FitPoints gcps = simulate_gcps(s, 40, kSpotHeights5, 0.5, 401);
  add_blunders(gcps, 20, 402);
  try {
    fit_rfm_to_gcps(gcps, {}, GcpFitOptions{});
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(" of 40 points disagree"), std::string::npos) << m;
    EXPECT_NE(m.find("median"), std::string::npos) << m;
  }
}

TEST(GcpGeometry, OneImageLineIsRefused) {
  const SensorModel& s = sample_sensor("spot_pushbroom.json");
  FitPoints gcps = simulate_gcps(s, 40, kSpotHeights5, 0.0, 501);
  // Every GCP on row 3000: the ground positions follow from the model.
  FitPoints line;
  for (std::size_t i = 0; i < gcps.size(); ++i) {
    const double col = 100.0 + 140.0 * static_cast<double>(i);
    const double h = kSpotHeights5[i % kSpotHeights5.size()];
    const CartesianPoint g = s.image_to_ground(ImagePoint{col, 3000.0}, h);
    const GroundPoint geo = to_wgs84_geographic(s.crs(), {g})[0];
    FitPoint p;
    p.id = "l" + std::to_string(i);
    p.col = col;
    p.row = 3000.0;
    p.lon = geo.lon;
    p.lat = geo.lat;
    p.height = h;
    line.push_back(p);
  }
  try {
    fit_rfm_to_gcps(line, {}, GcpFitOptions{});
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("one image line"), std::string::npos) << e.what();
  }
}

TEST(GcpGeometry, CollinearGcpsAreRefused) {
  const SensorModel& s = sample_sensor("spot_pushbroom.json");
  // A narrow diagonal band: 10 px across, 8000 px along.
  FitPoints band;
  for (std::size_t i = 0; i < 40; ++i) {
    const double t = static_cast<double>(i) / 39.0;
    const double col = 200.0 + 5600.0 * t + (i % 2 ? 3.0 : -3.0), row = 200.0 + 5600.0 * t;
    const double h = kSpotHeights5[i % kSpotHeights5.size()];
    const GroundPoint geo = to_wgs84_geographic(s.crs(), {s.image_to_ground({col, row}, h)})[0];
    FitPoint p;
    p.id = "b" + std::to_string(i);
    p.col = col;
    p.row = row;
    p.lon = geo.lon;
    p.lat = geo.lat;
    p.height = h;
    band.push_back(p);
  }
  try {
    fit_rfm_to_gcps(band, {}, GcpFitOptions{});
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nearly on one line in the image"), std::string::npos)
        << e.what();
  }
}

}  // namespace
