// OTB 8.1's RPCSolver on the GCP sets that bench/gcp_accuracy_bench wrote: the
// OTB column of bench/gcp_accuracy.sh, which compiles it against Debian's
// libotb-dev (not part of the CMake build: OTB is optional).
//
//   otb_gcp_peer PREFIX CASE...
//
// For each case, fits otb::RPCSolver::Solve with its defaults on
// PREFIX_CASE_control.csv and evaluates OTB's model from its coefficients at
// PREFIX_CASE_check.csv (lon,lat,h,col,row). Prints one JSON object per case:
// check RMS (per axis) and max (Euclidean) px, as bench/gcp_accuracy_rpcfit.py
// judges rpcfit, or result = the error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "itkStdStreamLogOutput.h"
#include "otbLogger.h"
#include "otb_peer_points.hpp"

namespace {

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

// Fits OTB on the case's GCPs; returns (per-axis RMS, Euclidean max) px.
void fit_case(const std::string& base, double& rms, double& worst) {
  const std::vector<otb_peer::Point> control = otb_peer::load(base + "_control.csv");
  const std::vector<otb_peer::Point> check = otb_peer::load(base + "_check.csv");
  if (check.empty()) throw std::runtime_error("no check points");
  otb::RPCSolver::GCPsContainerType gcps = otb_peer::to_gcps(control);
  otb::Projection::RPCParam rpc;
  double otb_rms = 0.0;
  otb::RPCSolver::Solve(gcps, otb_rms, rpc);
  double s2 = 0.0;
  worst = 0.0;
  for (const otb_peer::Point& p : check) {
    double col = 0.0, row = 0.0;
    otb_peer::image_point(rpc, p, col, row);
    const double dr = row - p.row, dc = col - p.col;
    s2 += dr * dr + dc * dc;
    worst = std::max(worst, std::hypot(dc, dr));
  }
  rms = std::sqrt(s2 / (2.0 * static_cast<double>(check.size())));
  if (!std::isfinite(rms) || !std::isfinite(worst))
    throw std::runtime_error("non-finite model at the check points");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: otb_gcp_peer PREFIX CASE...\n");
    return 2;
  }
  // OTB logs its warnings (e.g. no elevation support under 40 GCPs) to
  // stdout: send them to stderr, so that stdout is only the JSON lines.
  otb::Logger::Instance()->ResetOutputs();
  const itk::StdStreamLogOutput::Pointer to_stderr = itk::StdStreamLogOutput::New();
  to_stderr->SetStream(std::cerr);
  otb::Logger::Instance()->AddLogOutput(to_stderr);
  const std::string prefix = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string name = argv[i];
    double rms = NAN, worst = NAN;
    std::string result = "fitted";
    try {
      fit_case(prefix + "_" + name, rms, worst);
    } catch (const std::exception& e) {  // a peer failure is a row, not the end of the table
      rms = worst = NAN;
      result = std::string("failed: ") + e.what();
    }
    std::printf(
        "{\"case\": \"%s\", \"tool\": \"otb\", \"check_rms_px\": %s, \"check_max_px\": %s, "
        "\"result\": \"%s\"}\n",
        json_safe(name).c_str(), json_number(rms).c_str(), json_number(worst).c_str(),
        json_safe(result.substr(0, 60)).c_str());
    std::fflush(stdout);
  }
  return 0;
}
