// OTB 8.1's RPCSolver on the points bench/fit_bench wrote: the OTB side of
// bench/fit-vs-peers.py. Built by that script against Debian's libotb-dev
// (not part of the CMake build: OTB is optional).
//
//   otb_fit_peer PREFIX REPEATS
//
// Prints one JSON object: the median CPU time of REPEATS fits, the time of
// reading the points (set-up), and the check error of OTB's model evaluated
// from its coefficients, in the same pixel coordinates as the points.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "otb_peer_points.hpp"

namespace {

// CPU time of the process, as bench/fit_bench measures rfm.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: otb_fit_peer PREFIX REPEATS\n");
    return 2;
  }
  const std::string prefix = argv[1];
  const int repeats = std::max(1, std::atoi(argv[2]));
  const double s0 = cpu_seconds();
  std::vector<otb_peer::Point> control, check;
  try {
    control = otb_peer::load(prefix + "_control.csv");
    check = otb_peer::load(prefix + "_check.csv");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "otb_fit_peer: %s\n", e.what());
    return 1;
  }
  otb::RPCSolver::GCPsContainerType gcps = otb_peer::to_gcps(control);
  const double setup = cpu_seconds() - s0;
  std::vector<double> times;
  otb::Projection::RPCParam rpc;
  double rms = 0.0;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpu_seconds();
    otb::RPCSolver::Solve(gcps, rms, rpc);
    times.push_back(cpu_seconds() - t0);
  }
  std::sort(times.begin(), times.end());
  double s2 = 0.0, mx = 0.0;
  for (const otb_peer::Point& p : check) {
    double col = 0.0, row = 0.0;
    otb_peer::image_point(rpc, p, col, row);
    const double dr = row - p.row, dc = col - p.col;
    s2 += dr * dr + dc * dc;
    mx = std::max({mx, std::fabs(dr), std::fabs(dc)});
  }
  std::printf(
      "{\"tool\": \"otb\", \"variant\": \"RPCSolver\", \"control\": %zu, \"check\": %zu, "
      "\"time_s\": %.6g, \"setup_s\": %.6g, \"check_rms_px\": %.6g, \"check_max_px\": %.6g}\n",
      control.size(), check.size(), times[times.size() / 2], setup,
      std::sqrt(s2 / (2.0 * static_cast<double>(check.size()))), mx);
  return 0;
}
