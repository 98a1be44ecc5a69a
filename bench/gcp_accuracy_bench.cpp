// The GCP fit with its defaults on the simulated cases of the GCP fit's
// acceptance list: GCPs from the repository's rigorous samples (SPOT-like
// pushbroom, aerial frame), Gaussian image noise, blunders of 20-50 px in
// random directions. For each case it writes the GCPs and exact check points
// (lon,lat,h,col,row CSV) for the peers (gcp_accuracy.sh) and prints one
// JSON line: rfm's check RMS and max over the image and height range, the
// variant chosen, the blunders found. Not run by CI.
//   gcp_accuracy_bench SAMPLES_DIR PREFIX
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "rfm/fit/gcp_fit.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/error.hpp"
#include "support/gcp_simulation.hpp"

using namespace rfm;

namespace {

void write_csv(const std::string& path, const FitPoints& pts) {
  std::ofstream out(path);
  out.precision(17);
  out << "lon,lat,h,col,row\n";
  for (const FitPoint& p : pts)
    out << p.lon << "," << p.lat << "," << p.height << "," << p.col << "," << p.row << "\n";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string json_safe(std::string s) {
  for (char& c : s)
    if (c == '"' || c == '\\' || static_cast<unsigned char>(c) < 0x20) c = '\'';
  return s;
}

struct Case {
  const char* name;
  const char* sample;
  std::size_t n, blunders;
  std::vector<double> heights;
  double sigma;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: gcp_accuracy_bench SAMPLES_DIR PREFIX\n");
    return 2;
  }
  const std::string samples = argv[1], prefix = argv[2];
  const std::vector<double> h5{500, 1375, 2250, 3125, 4000}, h3{500, 2250, 4000}, h2{500, 4000},
      a4{650, 750, 850, 950};
  const std::vector<Case> cases{
      {"40gcp_5h_0.5px", "spot_pushbroom.json", 40, 0, h5, 0.5},
      {"60gcp_3h_1px", "spot_pushbroom.json", 60, 0, h3, 1.0},
      {"72gcp_2h_0.3px", "spot_pushbroom.json", 72, 0, h2, 0.3},
      {"200gcp_5h_0.3px", "spot_pushbroom.json", 200, 0, h5, 0.3},
      {"aerial_50gcp_4h_0.5px", "aerial_frame.json", 50, 0, a4, 0.5},
      {"3_blunders_in_40", "spot_pushbroom.json", 40, 3, h5, 0.5},
      {"10_blunders_in_100", "spot_pushbroom.json", 100, 10, h5, 0.5},
      {"aerial_4_blunders_in_50", "aerial_frame.json", 50, 4, a4, 0.5},
      {"9_blunders_in_30", "spot_pushbroom.json", 30, 9, h5, 0.5},
  };
  unsigned seed = 1000;
  for (const Case& c : cases) {
    const std::unique_ptr<SensorModel> s = read_rigorous_model(samples + "/" + c.sample);
    FitPoints gcps = test::simulate_gcps(*s, c.n, c.heights, c.sigma, ++seed, false);
    const std::set<std::string> planted = test::add_blunders(gcps, c.blunders, ++seed);
    const FitPoints check = test::simulate_gcps(*s, 1000, c.heights, 0.0, ++seed, true);
    const std::string base = prefix + "_" + c.name;
    write_csv(base + "_control.csv", gcps);
    write_csv(base + "_check.csv", check);
    std::string variant, result = "fitted";
    double rms = NAN, worst = NAN;
    std::size_t found = 0, good_removed = 0;
    try {
      const GcpFitResult r = fit_rfm_to_gcps(gcps, {}, GcpFitOptions{});
      variant = "order " + std::to_string(r.report.order) + " " + to_string(r.report.denominator);
      rms = test::rms_against(r.model, check);
      worst = test::max_against(r.model, check);
      for (const GcpOutlier& o : r.outliers) (planted.count(o.id) ? found : good_removed)++;
    } catch (const Error& e) {
      result = std::string("refused: ") + e.what();
    }
    std::printf(
        "{\"case\": \"%s\", \"tool\": \"rfm\", \"variant\": \"%s\", \"check_rms_px\": %s, "
        "\"check_max_px\": %s, \"blunders\": %zu, \"found\": %zu, \"good_removed\": %zu, "
        "\"result\": \"%s\"}\n",
        c.name, variant.c_str(), json_number(rms).c_str(), json_number(worst).c_str(), c.blunders,
        found, good_removed, json_safe(result.substr(0, 90)).c_str());
    std::fflush(stdout);
  }
  return 0;
}
