// What the OTB peers of bench/ share: the lon,lat,h,col,row CSV files rfm's
// benches write, OTB's GCP container, and OTB's fitted RPC evaluated from its
// coefficients in GDAL's pixel convention. Header-only: the peers are built by
// their scripts against Debian's libotb-dev, outside the CMake build.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "otbRPCSolver.h"

namespace otb_peer {

struct Point {
  double lon, lat, h, col, row;
};

inline std::vector<Point> load(const std::string& path) {
  std::vector<Point> pts;
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) throw std::runtime_error("cannot read " + path);
  char header[256];
  if (!std::fgets(header, sizeof header, f)) {
    std::fclose(f);
    throw std::runtime_error("empty " + path);
  }
  Point p;
  while (std::fscanf(f, "%lf,%lf,%lf,%lf,%lf", &p.lon, &p.lat, &p.h, &p.col, &p.row) == 5)
    pts.push_back(p);
  std::fclose(f);
  return pts;
}

inline otb::RPCSolver::GCPsContainerType to_gcps(const std::vector<Point>& control) {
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
  return gcps;
}

// RPC00B term order (OTB's RPCParam documents the same order).
inline double poly(const double* c, double x, double y, double z) {
  const double t[20] = {1,         x,         y,         z,         x * y,     x * z,     y * z,
                        x * x,     y * y,     z * z,     x * y * z, x * x * x, x * y * y, x * z * z,
                        x * x * y, y * y * y, y * z * z, x * x * z, y * y * z, z * z * z};
  double s = 0.0;
  for (int i = 0; i < 20; ++i) s += c[i] * t[i];
  return s;
}

// The image position of OTB's model at a ground point, in GDAL's corner-based
// convention: RPCSolver fits the image coordinates half a pixel lower (OTB's
// pixel-centre convention), so the half pixel is added back.
inline void image_point(const otb::Projection::RPCParam& rpc, const Point& p, double& col,
                        double& row) {
  constexpr double kOtbShift = 0.5;
  const double x = (p.lon - rpc.LonOffset) / rpc.LonScale;
  const double y = (p.lat - rpc.LatOffset) / rpc.LatScale;
  const double z = (p.h - rpc.HeightOffset) / rpc.HeightScale;
  row = rpc.LineOffset + rpc.LineScale * poly(rpc.LineNum, x, y, z) / poly(rpc.LineDen, x, y, z) +
        kOtbShift;
  col = rpc.SampleOffset +
        rpc.SampleScale * poly(rpc.SampleNum, x, y, z) / poly(rpc.SampleDen, x, y, z) + kOtbShift;
}

}  // namespace otb_peer
