// Fit time and check accuracy of rfm's RFM fit, on the terrain-independent
// points of a rigorous model; writes the same points as CSV so that
// bench/fit_vs_rpcfit.sh can give them to rpcfit (PyPI) side by side.
//
//   fit_bench MODEL.json MIN_H MAX_H GRID LAYERS CHECK_GRID OUT_PREFIX
//
// Prints one JSON object per fit on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/error.hpp"

namespace {

void write_csv(const std::string& path, const rfm::FitPoints& pts) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw rfm::Error(rfm::ErrorKind::Io, path, "cannot write");
  std::fprintf(f, "lon,lat,h,col,row\n");
  for (const rfm::FitPoint& p : pts)
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", p.lon, p.lat, p.height, p.col, p.row);
  std::fclose(f);
}

void run(const char* label, const rfm::FitPoints& control, const rfm::FitPoints& check,
         rfm::FitOptions o, int repeats) {
  double best = 1e300;
  rfm::FitResult fit;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    fit = rfm::fit_rfm(control, o);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  double s2 = 0.0, mx = 0.0;
  for (const rfm::FitPoint& p : check) {
    const rfm::ImagePoint q = rfm::ground_to_image(fit.model, {p.lon, p.lat, p.height});
    const double dc = q.col - p.col, dr = q.row - p.row;
    s2 += dc * dc + dr * dr;
    mx = std::max({mx, std::fabs(dc), std::fabs(dr)});
  }
  const double rms = std::sqrt(s2 / (2.0 * static_cast<double>(check.size())));
  std::printf(
      "{\"tool\": \"rfm\", \"variant\": \"%s\", \"control\": %zu, \"check\": %zu, "
      "\"time_s\": %.6g, \"check_rms_px\": %.6g, \"check_max_px\": %.6g, \"lambda\": %.3g, "
      "\"iterations\": %d}\n",
      label, control.size(), check.size(), best, rms, mx, fit.diagnostics.max_lambda(),
      fit.diagnostics.max_iterations());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr,
                 "usage: fit_bench MODEL.json MIN_H MAX_H GRID LAYERS CHECK_GRID OUT_PREFIX\n");
    return 2;
  }
  try {
    const auto sensor = rfm::read_rigorous_model(argv[1]);
    rfm::TerrainPointOptions tp;
    tp.heights = rfm::HeightRange{std::atof(argv[2]), std::atof(argv[3])};
    tp.control_grid = std::atoi(argv[4]);
    tp.layers = std::atoi(argv[5]);
    tp.check_grid = std::atoi(argv[6]);
    const rfm::TerrainIndependentPoints pts = rfm::make_terrain_independent_points(*sensor, tp);
    const std::string prefix = argv[7];
    write_csv(prefix + "_control.csv", pts.control);
    write_csv(prefix + "_check.csv", pts.check);
    const int repeats = pts.control.size() > 10000 ? 1 : 5;
    rfm::FitOptions o;  // order 3, separate denominators
    o.regularization = rfm::Regularization::automatic();
    run("order 3 separate, auto (GCV)", pts.control, pts.check, o, repeats);
    o.regularization = rfm::Regularization::none();
    run("order 3 separate, none", pts.control, pts.check, o, repeats);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
