// One finish for every fitted model (fitted_model_finish.hpp): GCPs across
// the antimeridian, simulated from a vendor RPC moved to 179.96 E, give a
// validity box a few kilometres wide that holds every GCP, through the
// library's GCP fit job and through `rfm fit --gcps` + `rfm info --json`.
#include "rfm/fit/fitted_model_finish.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "rfm/fit/gcp_fit_job.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "support/cli_runner.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

// The IKONOS RPC of the shared data with its LONG_OFF at 179.96: its domain
// (LONG_SCALE 0.0703) runs from 179.89 E across the antimeridian to 179.97 W.
RfmModel model_across_the_antimeridian() {
  RfmModel m = read_model(test::shared_data("rpc/rpcm/rpc_IKONOS.txt"));
  m.norm.lon_off = 179.96;
  m.ground_validity.reset();
  return m;
}

// Noise-free GCPs at random places and heights of the domain, longitudes
// in [-180, 180] as a GCP file holds them.
FitPoints simulate(const RfmModel& m, int n, unsigned seed) {
  const GroundBox b = m.ground_domain();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  FitPoints pts;
  for (int i = 0; i < n; ++i) {
    FitPoint p;
    p.lon = b.min_lon + (b.max_lon - b.min_lon) * u(rng);
    if (p.lon > 180.0) p.lon -= 360.0;
    p.lat = b.min_lat + (b.max_lat - b.min_lat) * u(rng);
    p.height = b.min_height + (b.max_height - b.min_height) * u(rng);
    const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
    p.col = q.col;
    p.row = q.row;
    p.id = "g" + std::to_string(i);
    pts.push_back(p);
  }
  return pts;
}

void write_csv(const std::string& path, const FitPoints& pts) {
  std::ostringstream os;
  os.precision(17);
  os << "id,col,row,lon,lat,h\n";
  for (const FitPoint& p : pts)
    os << p.id << "," << p.col << "," << p.row << "," << p.lon << "," << p.lat << "," << p.height
       << "\n";
  write_file_atomically(path, os.str(), false);
}

// Every GCP lies in the box, its longitude unwrapped around `lon_centre`.
void expect_box_holds(double min_lon, double max_lon, double lon_centre, const FitPoints& pts) {
  for (const FitPoint& p : pts) {
    const double lon = lon_centre + wrapped_longitude_difference(p.lon, lon_centre);
    EXPECT_GE(lon, min_lon) << p.id;
    EXPECT_LE(lon, max_lon) << p.id;
  }
}

TEST(FittedModelFinish, GcpsAcrossTheAntimeridianGiveABoxAFewKilometresWide) {
  const RfmModel truth = model_across_the_antimeridian();
  const FitPoints gcps = simulate(truth, 120, 7);
  int west = 0;
  for (const FitPoint& p : gcps) west += p.lon < 0.0;
  ASSERT_GT(west, 5);  // both sides of the antimeridian
  ASSERT_LT(west, 115);
  const test::TempDir dir;
  write_csv(dir.file("g.csv"), gcps);

  GcpFitJobOptions job;
  job.gcps.path = dir.file("g.csv");
  job.outputs = {dir.file("fit.json"), dir.file("fit_RPC.TXT")};
  const GcpFitJobResult r = run_gcp_fit_job(job);
  const RfmModel& m = r.fit.model;
  ASSERT_TRUE(m.ground_validity.has_value());
  const GroundBox& b = *m.ground_validity;
  // 0.14 degrees of longitude at the scene's latitude: about 15 km, not the globe.
  EXPECT_GT(b.max_lon - b.min_lon, 0.1);
  EXPECT_LT(b.max_lon - b.min_lon, 0.15);
  EXPECT_LT(b.min_lon, 180.0);
  EXPECT_GT(b.max_lon, 180.0);
  expect_box_holds(b.min_lon, b.max_lon, m.norm.lon_off, gcps);
  std::printf(
      "GCPs across the antimeridian: validity box lon %.4f .. %.4f (%.1f km)\n", b.min_lon,
      b.max_lon,
      (b.max_lon - b.min_lon) * 111.32 * std::cos(0.5 * (b.min_lat + b.max_lat) * M_PI / 180));
  // The box is the GCPs' own: image box too.
  ASSERT_TRUE(m.image_validity.has_value());
  EXPECT_EQ(m.image_validity->min_col, image_box_of_points(gcps).min_col);
  // The model reproduces the GCPs.
  double worst = 0.0;
  for (const FitPoint& p : gcps) {
    const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
    worst = std::max({worst, std::fabs(q.col - p.col), std::fabs(q.row - p.row)});
  }
  EXPECT_LT(worst, 1e-3);
  // The JSON output keeps the box.
  const RfmModel written = read_model(dir.file("fit.json"));
  ASSERT_TRUE(written.ground_validity.has_value());
  EXPECT_EQ(written.ground_validity->min_lon, b.min_lon);
  EXPECT_EQ(written.ground_validity->max_lon, b.max_lon);
  EXPECT_EQ(r.written, (std::vector<std::string>{dir.file("fit.json"), dir.file("fit_RPC.TXT")}));

  // The same through the command line, and `rfm info --json` describes it.
  std::string out;
  ASSERT_EQ(test::run_command(std::string(RFM_CLI) + " fit --gcps " + dir.file("g.csv") +
                                  " --quiet -o " + dir.file("cli.json"),
                              &out),
            0)
      << out;
  ASSERT_EQ(
      test::run_command(
          std::string(RFM_CLI) + " info --json " + dir.file("cli.json") + " 2>/dev/null", &out),
      0)
      << out;
  const nlohmann::json info = nlohmann::json::parse(out);
  const double min_lon = info["ground_domain"]["min_lon"].get<double>();
  const double max_lon = info["ground_domain"]["max_lon"].get<double>();
  EXPECT_GT(max_lon - min_lon, 0.1);
  EXPECT_LT(max_lon - min_lon, 0.15);
  const RfmModel cli = read_model(dir.file("cli.json"));
  expect_box_holds(min_lon, max_lon, cli.norm.lon_off, gcps);
  // No check points: ERR_RAND is the expected error, the cross-validation
  // RMS in metres (noise-free points: nearly 0).
  EXPECT_GE(cli.err_rand, 0.0);
  EXPECT_LT(cli.err_rand, 0.01);
}

TEST(FittedModelFinish, ErrRandNeedsACheckPointWithAGroundPosition) {
  EXPECT_EQ(err_rand_from_check(std::nullopt), -1.0);
  AccuracyStats s;
  EXPECT_EQ(err_rand_from_check(s), -1.0);  // no points
  s.points = 4;
  s.object_failures = 4;
  s.x_m.rms = 3.0;
  s.y_m.rms = 4.0;
  EXPECT_EQ(err_rand_from_check(s), -1.0);  // none recovered
  s.object_failures = 1;
  EXPECT_NEAR(err_rand_from_check(s), std::sqrt((9.0 + 16.0) / 2.0), 1e-12);
}

TEST(FittedModelFinish, RefinedModelsKeepTheirSourceDomain) {
  RfmModel source = model_across_the_antimeridian();
  source.ground_validity = GroundBox{179.9, 180.02, 40.0, 40.1, 0.0, 500.0};
  source.err_bias = 2.0;
  source.source_path = "x.RPB";
  FittedModelFinish f = finish_like(source);
  f.err_rand = 0.5;
  RfmModel refined = source;
  finish_fitted_model(refined, f);
  ASSERT_TRUE(refined.ground_validity.has_value());
  EXPECT_EQ(refined.ground_validity->max_lon, 180.02);
  EXPECT_FALSE(refined.image_validity.has_value());
  EXPECT_EQ(refined.err_bias, 2.0);
  EXPECT_EQ(refined.err_rand, 0.5);
  EXPECT_TRUE(refined.source_path.empty());
}

}  // namespace
}  // namespace rfm
