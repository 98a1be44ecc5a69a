// `rfm fit --gcps` and `rfm refine` through the command line with their
// defaults: the written RPB has no pole (its denominators on a 21^3 grid,
// and GDAL's own RPC transformer agreeing with rfm everywhere on it), the
// --plot SVG has one residual vector per GCP, and GCPs with latitude and
// longitude swapped are refused with that cause.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "support/cli_runner.hpp"
#include "support/gcp_simulation.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;

void write_csv(const std::string& path, const FitPoints& pts, bool swapped = false) {
  std::ostringstream os;
  os.precision(17);
  os << "id,col,row,lon,lat,h\n";
  for (const FitPoint& p : pts)
    os << p.id << "," << p.col << "," << p.row << "," << (swapped ? p.lat : p.lon) << ","
       << (swapped ? p.lon : p.lat) << "," << p.height << "\n";
  write_file_atomically(path, os.str(), false);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(GcpCommandDefaults, FitWritesNoPoleAndOneVectorPerGcp) {
  const SensorModel& s = test::sample_sensor("spot_pushbroom.json");
  FitPoints gcps = test::simulate_gcps(s, 40, {500.0, 1375.0, 2250.0, 3125.0, 4000.0}, 0.5, 701);
  test::add_blunders(gcps, 3, 702);
  const test::TempDir dir;
  write_csv(dir.file("g.csv"), gcps);
  std::string out;
  ASSERT_EQ(test::run_command(std::string(RFM_CLI) + " fit --gcps " + dir.file("g.csv") + " -o " +
                                  dir.file("fit.RPB") + " --plot " + dir.file("fit.svg"),
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("Expected error away from the GCPs"), std::string::npos) << out;
  EXPECT_NE(out.find("high-breakdown screen"), std::string::npos) << out;
  const std::string svg = slurp(dir.file("fit.svg"));
  ASSERT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "<line class=\"residual "), 40u);
  EXPECT_EQ(count(svg, "<line class=\"residual removed"), 3u);

  // The written RPB: denominators on 21^3 over its domain, and GDAL's own
  // transformer giving rfm's positions (finite) on the same grid.
  const RfmModel m = read_model(dir.file("fit.RPB"));
  EXPECT_GT(check_denominators(m, 21).min_ratio(), kDenominatorMargin);
  EXPECT_GT(m.err_rand, 0.0);  // the expected error, in metres
  const test::GdalRpcOracle gdal(rpc_metadata_from_model(m));
  const GroundBox b = m.ground_domain();
  double worst = 0.0;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j)
      for (int k = 0; k < 21; ++k) {
        const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * i / 20.0,
                            b.min_lat + (b.max_lat - b.min_lat) * j / 20.0,
                            b.min_height + (b.max_height - b.min_height) * k / 20.0};
        ImagePoint q;
        ASSERT_TRUE(gdal.ground_to_image(g, q));
        const ImagePoint r = ground_to_image(m, g);
        worst = std::max({worst, std::fabs(q.col - r.col), std::fabs(q.row - r.row)});
      }
  EXPECT_LT(worst, 1e-6);
}

TEST(GcpCommandDefaults, RefineRefusesSwappedLatLonAndPlotsBeforeAfter) {
  const std::string source = test::shared_data("rpc/gdal_autotest/md_dg.RPB");
  const RfmModel m = read_model(source);
  const GroundBox b = m.ground_domain();
  FitPoints gcps;
  for (int i = 0; i < 12; ++i) {
    FitPoint p;
    p.id = "r" + std::to_string(i);
    p.lon = b.min_lon + (b.max_lon - b.min_lon) * (0.1 + 0.07 * i);
    p.lat = b.min_lat + (b.max_lat - b.min_lat) * (0.9 - 0.065 * i + 0.02 * (i % 3));
    p.height = 0.5 * (b.min_height + b.max_height);
    const ImagePoint q = ground_to_image(m, {p.lon, p.lat, p.height});
    p.col = q.col + 2.0;
    p.row = q.row - 1.0;
    gcps.push_back(p);
  }
  const test::TempDir dir;
  write_csv(dir.file("ok.csv"), gcps);
  write_csv(dir.file("swapped.csv"), gcps, true);
  std::string out;
  EXPECT_NE(test::run_command(std::string(RFM_CLI) + " refine " + source + " --gcps " +
                                  dir.file("swapped.csv") + " --allow-outside -o " +
                                  dir.file("s.RPB") + " 2>&1",
                              &out),
            0);
  EXPECT_NE(out.find("longitude and latitude swapped"), std::string::npos) << out;
  ASSERT_EQ(test::run_command(std::string(RFM_CLI) + " refine " + source + " --gcps " +
                                  dir.file("ok.csv") + " -o " + dir.file("r.RPB") + " --plot " +
                                  dir.file("r.svg"),
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("* shift "), std::string::npos) << out;  // a pure shift: the simplest
  const std::string svg = slurp(dir.file("r.svg"));
  EXPECT_EQ(count(svg, "<line class=\"residual "), 24u);  // before and after
}

}  // namespace
