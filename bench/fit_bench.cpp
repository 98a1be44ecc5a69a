// rfm's side of bench/fit-vs-peers.py: writes the terrain-independent points
// of a rigorous model as CSV (the same files go to every tool), and times
// rfm's RFM fit on them.
//
//   fit_bench points MODEL.json MIN_H MAX_H GRID LAYERS CHECK_GRID PREFIX
//   fit_bench fit PREFIX REGULARIZATION REPEATS
//
// `fit` prints one JSON object: the median CPU time of REPEATS fits (order 3,
// separate denominators, the given regularization), the time of reading the
// points (set-up), the check error and the solver's diagnostics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/error.hpp"

namespace {

// CPU time of the process: on a shared machine wall time would include the
// time spent waiting for a core. Every tool of the benchmark is timed so.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void write_csv(const std::string& path, const rfm::FitPoints& pts) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw rfm::Error(rfm::ErrorKind::Io, path, "cannot write");
  std::fprintf(f, "lon,lat,h,col,row\n");
  for (const rfm::FitPoint& p : pts)
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", p.lon, p.lat, p.height, p.col, p.row);
  std::fclose(f);
}

rfm::FitPoints read_csv(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) throw rfm::Error(rfm::ErrorKind::Io, path, "cannot read");
  char header[256];
  if (!std::fgets(header, sizeof header, f)) throw rfm::Error(rfm::ErrorKind::Io, path, "empty");
  rfm::FitPoints pts;
  rfm::FitPoint p;
  while (std::fscanf(f, "%lf,%lf,%lf,%lf,%lf", &p.lon, &p.lat, &p.height, &p.col, &p.row) == 5)
    pts.push_back(p);
  std::fclose(f);
  return pts;
}

int write_points(char** argv) {
  const auto sensor = rfm::read_rigorous_model(argv[0]);
  rfm::TerrainPointOptions tp;
  tp.heights = rfm::HeightRange{std::atof(argv[1]), std::atof(argv[2])};
  tp.control_grid = std::atoi(argv[3]);
  tp.layers = std::atoi(argv[4]);
  tp.check_grid = std::atoi(argv[5]);
  const rfm::TerrainIndependentPoints pts = rfm::make_terrain_independent_points(*sensor, tp);
  const std::string prefix = argv[6];
  write_csv(prefix + "_control.csv", pts.control);
  write_csv(prefix + "_check.csv", pts.check);
  return 0;
}

int time_fit(char** argv) {
  const std::string prefix = argv[0];
  rfm::FitOptions o;  // order 3, separate denominators
  o.regularization = rfm::regularization_from_string(argv[1]);
  const int repeats = std::max(1, std::atoi(argv[2]));
  const double s0 = cpu_seconds();
  const rfm::FitPoints control = read_csv(prefix + "_control.csv");
  const rfm::FitPoints check = read_csv(prefix + "_check.csv");
  const double setup = cpu_seconds() - s0;
  std::vector<double> times;
  rfm::FitResult fit;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpu_seconds();
    fit = rfm::fit_rfm(control, o);
    times.push_back(cpu_seconds() - t0);
  }
  std::sort(times.begin(), times.end());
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
      "\"time_s\": %.6g, \"setup_s\": %.6g, \"check_rms_px\": %.6g, \"check_max_px\": %.6g, "
      "\"lambda\": %.3g, \"condition\": %.3g, \"iterations\": %d}\n",
      argv[1], control.size(), check.size(), times[times.size() / 2], setup, rms, mx,
      fit.diagnostics.max_lambda(), fit.diagnostics.max_condition_number(),
      fit.diagnostics.max_iterations());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "points" && argc == 9) return write_points(argv + 2);
    if (mode == "fit" && argc == 5) return time_fit(argv + 2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fit_bench: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr,
               "usage: fit_bench points MODEL.json MIN_H MAX_H GRID LAYERS CHECK_GRID PREFIX\n"
               "       fit_bench fit PREFIX none|auto|LAMBDA REPEATS\n");
  return 2;
}
