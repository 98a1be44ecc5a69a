// The batch (SIMD) inverse, ImageToGround::solve on arrays, judged against
// GDAL's own RPC transformer on the real RPCs of ../shared/data, over the
// whole image domain including its edges and corners and the ends of the
// height range: every point converges, its forward residual (the public
// ground_to_image on the returned degrees) meets the tolerance, GDAL's
// solution agrees within both sides' residuals, and at the tolerance the
// benchmark compares (1e-6 px) rfm is at least as accurate as GDAL.
// ctest runs it again with RFM_SIMD_LEVEL=avx2 and =baseline, so each
// instruction-set path is checked on one machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

struct BatchCase {
  const char* file;
  double tolerance;
};

class InverseBatchAccuracy : public ::testing::TestWithParam<BatchCase> {};

TEST_P(InverseBatchAccuracy, MeetsTheToleranceAndAgreesWithGdalUpToTheDomainEdges) {
  const BatchCase c = GetParam();
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data(c.file));
  const RfmModel m = model_from_rpc_metadata(kv, c.file);
  InverseOptions options;
  options.pixel_tolerance = c.tolerance;
  const ImageToGround inv(m, options);
  const test::GdalRpcOracle gdal(
      kv, {"RPC_PIXEL_ERROR_THRESHOLD=" + sci(c.tolerance), "RPC_MAX_ITERATIONS=100"});

  // A 13 x 13 grid over the image domain, its first and last rows and
  // columns on the domain's edges, at the lowest, middle and highest height
  // of the model's range: 507 points, not a multiple of any SIMD width.
  const ImageBox box = m.image_domain();
  const GroundBox dom = m.ground_domain();
  std::vector<double> col, row, h;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j <= 12; ++j)
      for (int k = 0; k <= 2; ++k) {
        col.push_back(box.min_col + (box.max_col - box.min_col) * i / 12.0);
        row.push_back(box.min_row + (box.max_row - box.min_row) * j / 12.0);
        h.push_back(dom.min_height + (dom.max_height - dom.min_height) * k / 2.0);
      }
  const std::size_t n = col.size();
  std::vector<double> lon(n), lat(n);
  std::vector<InverseStatus> status(n);
  inv.solve(n, col.data(), row.data(), h.data(), lon.data(), lat.data(), status.data());

  int gdal_ok = 0;
  double ours_worst = 0.0, gdal_worst = 0.0, ours_worst_where_gdal = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(status[i], InverseStatus::Converged)
        << c.file << " at col " << col[i] << " row " << row[i] << " h " << h[i] << ": "
        << to_string(status[i]);
    const GroundPoint ours{lon[i], lat[i], h[i]};
    const ImagePoint back = ground_to_image(m, ours);
    const double ours_px = std::hypot(back.col - col[i], back.row - row[i]);
    // The tolerance, or the rounding limit of degrees when no pair of doubles
    // is that close (arbitrary image points at tolerances near 1e-9 px).
    EXPECT_LE(ours_px, std::max(c.tolerance, degree_rounding_limit_px(m, ours)))
        << c.file << " at col " << col[i] << " row " << row[i] << " h " << h[i];
    ours_worst = std::max(ours_worst, ours_px);

    GroundPoint g;
    if (!gdal.image_to_ground({col[i], row[i]}, h[i], g)) continue;
    ++gdal_ok;
    const ImagePoint gp = ground_to_image(m, g);
    const double gdal_px = std::hypot(gp.col - col[i], gp.row - row[i]);
    gdal_worst = std::max(gdal_worst, gdal_px);
    ours_worst_where_gdal = std::max(ours_worst_where_gdal, ours_px);
    // Both solutions are within their residuals of the exact one: their
    // distance, through the Jacobian, is at most the sum (plus a
    // linearization margin).
    ImageJacobian jac;
    ground_to_image(m, ours, jac);
    const double dlon = g.lon - ours.lon, dlat = g.lat - ours.lat;
    const double dc = jac.dcol_dlon * dlon + jac.dcol_dlat * dlat;
    const double dr = jac.drow_dlon * dlon + jac.drow_dlat * dlat;
    EXPECT_LE(std::hypot(dc, dr), gdal_px + ours_px + 1e-9)
        << c.file << " at col " << col[i] << " row " << row[i] << " h " << h[i] << ": GDAL reached "
        << gdal_px << " px";
  }
  // GDAL's inverse fails at some points (at 1e-9 px on byte_rpc.tif at
  // about half of them); it must succeed on a good part of the grid for the
  // comparison to mean something.
  EXPECT_GE(gdal_ok, static_cast<int>(n) / 3) << c.file;
  if (c.tolerance >= 1e-6) {
    EXPECT_LE(ours_worst_where_gdal, gdal_worst) << c.file;
  }
  RecordProperty("gdal_converged", gdal_ok);
  RecordProperty("rfm_worst_px", sci(ours_worst));
  RecordProperty("gdal_worst_px", sci(gdal_worst));
}

std::vector<BatchCase> cases() {
  std::vector<BatchCase> v;
  for (const char* f :
       {"rpc/gdal_autotest/byte_rpc.tif", "rpc/gdal_autotest/rpc.vrt", "rpc/shareloc/wv3_20.NTF",
        "rpc/shareloc/PHR1B_P_201709281038393_SEN_PRG_FC_178609-001.tif",
        "rpc/orthority/qb2_basic1b.tif"})
    for (double tol : {1e-6, 1e-9}) v.push_back({f, tol});
  return v;
}

INSTANTIATE_TEST_SUITE_P(RealRpc, InverseBatchAccuracy, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BatchCase>& param_info) {
                           std::string s = param_info.param.file;
                           s = s.substr(s.rfind('/') + 1);
                           s += param_info.param.tolerance >= 1e-6 ? "_1e_6" : "_1e_9";
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace rfm
