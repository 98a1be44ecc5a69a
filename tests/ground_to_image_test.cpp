// Ground -> image: closed-form cases, analytic derivatives against finite
// differences, and GDAL's own RPC transformer as the oracle.
#include "rfm/model/ground_to_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "support/affine_rfm.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::affine_rfm;

TEST(GroundToImage, ClosedFormAffine) {
  const RfmModel m = affine_rfm();
  const ImagePoint p = ground_to_image(m, {7.1, 44.95, 800.0});
  EXPECT_NEAR(p.col, 100.0 + 50.0 * 0.5 + 0.5, 1e-9);
  EXPECT_NEAR(p.row, 200.0 - 80.0 * (-0.5) + 0.5, 1e-9);
  EXPECT_EQ(m.order(), 1);
  EXPECT_EQ(m.denominator(), Denominator::None);
}

TEST(GroundToImage, AntimeridianWrapsLikeGdal) {
  RfmModel m = affine_rfm();
  m.norm.lon_off = 179.9;
  const ImagePoint east = ground_to_image(m, {-179.9, 45.0, 500.0});
  const ImagePoint west = ground_to_image(m, {180.1, 45.0, 500.0});
  EXPECT_NEAR(east.col, west.col, 1e-9);
  EXPECT_NEAR(east.col, 100.0 + 50.0 * 1.0 + 0.5, 1e-9);
}

TEST(GroundToImage, JacobianMatchesFiniteDifferences) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  const RfmModel m = model_from_rpc_metadata(kv, "byte_rpc.tif");
  const GroundPoint g{m.norm.lon_off + 0.3 * m.norm.lon_scale,
                      m.norm.lat_off - 0.2 * m.norm.lat_scale, m.norm.height_off + 100.0};
  ImageJacobian j;
  ground_to_image(m, g, j);
  const double dl = 1e-7, dh = 1e-3;
  auto fd = [&](GroundPoint a, GroundPoint b, double step) {
    const ImagePoint pa = ground_to_image(m, a), pb = ground_to_image(m, b);
    return std::pair{(pb.col - pa.col) / (2 * step), (pb.row - pa.row) / (2 * step)};
  };
  auto [cl, rl] = fd({g.lon - dl, g.lat, g.height}, {g.lon + dl, g.lat, g.height}, dl);
  auto [cp, rp] = fd({g.lon, g.lat - dl, g.height}, {g.lon, g.lat + dl, g.height}, dl);
  auto [ch, rh] = fd({g.lon, g.lat, g.height - dh}, {g.lon, g.lat, g.height + dh}, dh);
  EXPECT_NEAR(j.dcol_dlon, cl, 1e-5 * std::fabs(cl) + 1e-3);
  EXPECT_NEAR(j.drow_dlon, rl, 1e-5 * std::fabs(rl) + 1e-3);
  EXPECT_NEAR(j.dcol_dlat, cp, 1e-5 * std::fabs(cp) + 1e-3);
  EXPECT_NEAR(j.drow_dlat, rp, 1e-5 * std::fabs(rp) + 1e-3);
  EXPECT_NEAR(j.dcol_dh, ch, 1e-6);
  EXPECT_NEAR(j.drow_dh, rh, 1e-6);
}

TEST(GroundToImage, BatchEqualsSinglePointAndGdal) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  const RfmModel m = model_from_rpc_metadata(kv, "byte_rpc.tif");
  const test::GdalRpcOracle gdal(kv);
  std::vector<double> lon, lat, h;
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j)
      for (int k = 0; k < 5; ++k) {
        lon.push_back(m.norm.lon_off + m.norm.lon_scale * (-1.0 + 0.2 * i));
        lat.push_back(m.norm.lat_off + m.norm.lat_scale * (-1.0 + 0.2 * j));
        h.push_back(m.norm.height_off + m.norm.height_scale * (-1.0 + 0.5 * k));
      }
  std::vector<double> col(lon.size()), row(lon.size());
  ground_to_image(m, lon.size(), lon.data(), lat.data(), h.data(), col.data(), row.data());
  double max_diff = 0.0;
  for (std::size_t i = 0; i < lon.size(); ++i) {
    const ImagePoint single = ground_to_image(m, {lon[i], lat[i], h[i]});
    ImagePoint ref;
    ASSERT_TRUE(gdal.ground_to_image({lon[i], lat[i], h[i]}, ref));
    EXPECT_NEAR(col[i], single.col, 1e-9);
    EXPECT_NEAR(row[i], single.row, 1e-9);
    max_diff = std::max({max_diff, std::fabs(col[i] - ref.col), std::fabs(row[i] - ref.row)});
  }
  EXPECT_LE(max_diff, 1e-9);
}

// The batch kernel nests the cubics in l, p and h: each of the 20 terms, alone
// in a numerator (over a denominator with a term of its own), must give what
// the sum of terms of the single-point version gives, on every SIMD level
// (tests/CMakeLists.txt runs this again with RFM_SIMD_LEVEL).
TEST(GroundToImage, BatchTermByTermEqualsSinglePoint) {
  std::vector<double> lon, lat, h;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const RfmModel base = affine_rfm();
        lon.push_back(base.norm.lon_off + base.norm.lon_scale * (-1.1 + 0.53 * i));
        lat.push_back(base.norm.lat_off + base.norm.lat_scale * (-1.2 + 0.61 * j));
        h.push_back(base.norm.height_off + base.norm.height_scale * (-1.3 + 0.67 * k));
      }
  for (int t = 0; t < kTermCount; ++t) {
    RfmModel m = affine_rfm();
    m.samp_num.fill(0.0);
    m.line_num.fill(0.0);
    m.samp_den.fill(0.0);
    m.line_den.fill(0.0);
    m.samp_num[t] = 1.5;
    m.line_num[(t + 7) % kTermCount] = -0.75;
    m.samp_den[0] = 1.0;
    m.samp_den[(t + 3) % kTermCount] += 0.125;
    m.line_den[0] = 1.0;
    m.line_den[(t + 11) % kTermCount] += -0.0625;
    std::vector<double> col(lon.size()), row(lon.size());
    ground_to_image(m, lon.size(), lon.data(), lat.data(), h.data(), col.data(), row.data());
    for (std::size_t i = 0; i < lon.size(); ++i) {
      const ImagePoint single = ground_to_image(m, {lon[i], lat[i], h[i]});
      // A few ulps of the normalized values (|u|, |v| < 4) times the scales
      // (50, 80) are ~1e-13 px; a term on the wrong coefficient is pixels off.
      EXPECT_NEAR(col[i], single.col, 1e-11) << "term " << t << " point " << i;
      EXPECT_NEAR(row[i], single.row, 1e-11) << "term " << t << " point " << i;
    }
  }
}

}  // namespace
}  // namespace rfm
