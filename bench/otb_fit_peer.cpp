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

#include "otbRPCSolver.h"

namespace {

// CPU time of the process, as bench/fit_bench measures rfm.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Point {
  double lon, lat, h, col, row;
};

std::vector<Point> load(const std::string& path) {
  std::vector<Point> pts;
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    std::fprintf(stderr, "otb_fit_peer: cannot read %s\n", path.c_str());
    std::exit(1);
  }
  char header[256];
  if (!std::fgets(header, sizeof header, f)) std::exit(1);
  Point p;
  while (std::fscanf(f, "%lf,%lf,%lf,%lf,%lf", &p.lon, &p.lat, &p.h, &p.col, &p.row) == 5)
    pts.push_back(p);
  std::fclose(f);
  return pts;
}

// RPC00B term order (OTB's RPCParam documents the same order).
double poly(const double* c, double x, double y, double z) {
  const double t[20] = {1,         x,         y,         z,         x * y,     x * z,     y * z,
                        x * x,     y * y,     z * z,     x * y * z, x * x * x, x * y * y, x * z * z,
                        x * x * y, y * y * y, y * z * z, x * x * z, y * y * z, z * z * z};
  double s = 0.0;
  for (int i = 0; i < 20; ++i) s += c[i] * t[i];
  return s;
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
  const std::vector<Point> control = load(prefix + "_control.csv");
  const std::vector<Point> check = load(prefix + "_check.csv");
  otb::RPCSolver::GCPsContainerType gcps;
  gcps.reserve(control.size());
  for (const Point& p : control) {
    otb::RPCSolver::Point2DType img;
    img[0] = p.col;
    img[1] = p.row;
    otb::RPCSolver::Point3DType gr;
    gr[0] = p.lon;
    gr[1] = p.lat;
    gr[2] = p.h;
    gcps.emplace_back(img, gr);
  }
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
  // RPCSolver fits the image coordinates half a pixel lower (OTB's
  // pixel-centre convention; GCPs here are GDAL corner-based): its model is
  // judged after adding the half pixel back.
  constexpr double kOtbShift = 0.5;
  double s2 = 0.0, mx = 0.0;
  for (const Point& p : check) {
    const double x = (p.lon - rpc.LonOffset) / rpc.LonScale;
    const double y = (p.lat - rpc.LatOffset) / rpc.LatScale;
    const double z = (p.h - rpc.HeightOffset) / rpc.HeightScale;
    const double row =
        rpc.LineOffset + rpc.LineScale * poly(rpc.LineNum, x, y, z) / poly(rpc.LineDen, x, y, z);
    const double col = rpc.SampleOffset + rpc.SampleScale * poly(rpc.SampleNum, x, y, z) /
                                              poly(rpc.SampleDen, x, y, z);
    const double dr = row + kOtbShift - p.row, dc = col + kOtbShift - p.col;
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
