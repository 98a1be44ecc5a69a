// Image + height -> ground: closed-form affine inverses, round trips over the
// domain of real RPCs read by GDAL, GDAL's own inverse as the oracle, and the
// per-point failure reasons.
#include "rfm/model/image_to_ground.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "support/affine_rfm.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

constexpr double kMetresPerDegree = 111319.49079327357;  // WGS84 equatorial arc

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double ground_distance_m(const GroundPoint& a, const GroundPoint& b) {
  const double dn = (a.lat - b.lat) * kMetresPerDegree;
  const double de = (a.lon - b.lon) * kMetresPerDegree * std::cos(a.lat * M_PI / 180.0);
  return std::hypot(dn, de);
}

// col = samp_off + samp_scale * (0.9 L + 0.2 P + 0.1 H) + 0.5,
// row = line_off + line_scale * (0.05 + 0.3 L - 1.1 P + 0.02 H) + 0.5.
RfmModel affine_model() {
  RfmModel m = test::unit_denominator_rfm();
  m.samp_num[1] = 0.9;
  m.samp_num[2] = 0.2;
  m.samp_num[3] = 0.1;
  m.line_num[0] = 0.05;
  m.line_num[1] = 0.3;
  m.line_num[2] = -1.1;
  m.line_num[3] = 0.02;
  return m;
}

TEST(ImageToGround, ClosedFormAffineInverse) {
  const RfmModel m = affine_model();
  const ImageToGround inv(m);
  for (double col : {0.0, 73.25, 150.5})
    for (double row : {120.0, 200.0, 281.75})
      for (double h : {200.0, 500.0, 800.0}) {
        // Solve the 2x2 linear system by hand (Cramer's rule).
        const double u = (col - 0.5 - 100.0) / 50.0, v = (row - 0.5 - 200.0) / 80.0;
        const double hn = (h - 500.0) / 300.0;
        const double ru = u - 0.1 * hn, rv = v - 0.05 - 0.02 * hn;
        const double det = 0.9 * -1.1 - 0.2 * 0.3;
        const double l = (ru * -1.1 - 0.2 * rv) / det, p = (0.9 * rv - 0.3 * ru) / det;
        const InverseResult r = inv.solve({col, row}, h);
        ASSERT_TRUE(r.ok()) << to_string(r.status);
        EXPECT_NEAR(r.ground.lon, 7.0 + 0.2 * l, 1e-12);
        EXPECT_NEAR(r.ground.lat, 45.0 + 0.1 * p, 1e-12);
        EXPECT_EQ(r.ground.height, h);
        EXPECT_LE(r.residual_px, 1e-9);
        // An affine model is fitted exactly: the start is already the answer.
        EXPECT_LE(r.iterations, 1);
      }
  EXPECT_LE(inv.initial_fit_residual_px(), 1e-9);
}

struct RealCase {
  const char* file;
};

class RealRpc : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealRpc, RoundTripClosesOverTheDomain) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data(GetParam().file));
  const RfmModel m = model_from_rpc_metadata(kv, GetParam().file);
  const ImageToGround inv(m);
  const GroundBox dom = m.ground_domain();
  double worst_px = 0.0, worst_m = 0.0;
  int max_iter = 0, count = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 4; ++k) {
        const GroundPoint g{dom.min_lon + (dom.max_lon - dom.min_lon) * i / 10.0,
                            dom.min_lat + (dom.max_lat - dom.min_lat) * j / 10.0,
                            dom.min_height + (dom.max_height - dom.min_height) * k / 4.0};
        const ImagePoint p = ground_to_image(m, g);
        const InverseResult r = inv.solve(p, g.height);
        ASSERT_TRUE(r.ok()) << GetParam().file << " at " << g.lon << " " << g.lat << " " << g.height
                            << ": " << to_string(r.status);
        // Independent forward check of the residual the solver reports.
        const ImagePoint back = ground_to_image(m, r.ground);
        const double px = std::hypot(back.col - p.col, back.row - p.row);
        EXPECT_NEAR(px, r.residual_px, 1e-10);
        worst_px = std::max(worst_px, px);
        worst_m = std::max(worst_m, ground_distance_m(r.ground, g));
        max_iter = std::max(max_iter, r.iterations);
        ++count;
      }
  EXPECT_LE(worst_px, 1e-9) << GetParam().file;
  EXPECT_LE(worst_m, 1e-6) << GetParam().file;
  // The cubic start is good: Newton needs few steps.
  EXPECT_LE(max_iter, 4) << GetParam().file;
  RecordProperty("worst_px", sci(worst_px));
  RecordProperty("worst_m", sci(worst_m));
  EXPECT_EQ(count, 11 * 11 * 5);
}

TEST_P(RealRpc, AgreesWithGdalWhereGdalConverges) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data(GetParam().file));
  const RfmModel m = model_from_rpc_metadata(kv, GetParam().file);
  const ImageToGround inv(m);
  const test::GdalRpcOracle gdal(kv, {"RPC_PIXEL_ERROR_THRESHOLD=1e-9", "RPC_MAX_ITERATIONS=100"});
  const ImageBox box = m.image_domain();
  const GroundBox dom = m.ground_domain();
  int gdal_ok = 0, total = 0;
  double worst_excess = -INFINITY;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j)
      for (int k = 0; k <= 2; ++k) {
        // Image points over the central part of the image domain.
        const ImagePoint p{box.min_col + (box.max_col - box.min_col) * (0.1 + 0.1 * i),
                           box.min_row + (box.max_row - box.min_row) * (0.1 + 0.1 * j)};
        const double h = dom.min_height + (dom.max_height - dom.min_height) * k / 2.0;
        ++total;
        const InverseResult ours = inv.solve(p, h);
        ASSERT_TRUE(ours.ok()) << to_string(ours.status);
        EXPECT_LE(ours.residual_px, std::max(1e-9, degree_rounding_limit_px(m, ours.ground)));
        GroundPoint g;
        if (!gdal.image_to_ground(p, h, g)) continue;
        ++gdal_ok;
        // How close GDAL got, judged by the forward model.
        const ImagePoint gp = ground_to_image(m, g);
        const double gdal_px = std::hypot(gp.col - p.col, gp.row - p.row);
        // The difference between the two solutions, expressed in pixels.
        ImageJacobian jac;
        ground_to_image(m, ours.ground, jac);
        const double dlon = g.lon - ours.ground.lon, dlat = g.lat - ours.ground.lat;
        const double dc = jac.dcol_dlon * dlon + jac.dcol_dlat * dlat;
        const double dr = jac.drow_dlon * dlon + jac.drow_dlat * dlat;
        const double diff_px = std::hypot(dc, dr);
        // Triangle inequality: both are within their residuals of the exact
        // solution (plus a linearization margin).
        const double allowed = gdal_px + ours.residual_px + 1e-10;
        worst_excess = std::max(worst_excess, diff_px - allowed);
        EXPECT_LE(diff_px, allowed) << "GDAL reached " << gdal_px << " px";
      }
  EXPECT_GE(gdal_ok, total / 3) << "GDAL's inverse should converge on much of the image";
  RecordProperty("gdal_converged", gdal_ok);
  RecordProperty("worst_excess_px", sci(worst_excess));
}

INSTANTIATE_TEST_SUITE_P(
    Files, RealRpc,
    ::testing::Values(RealCase{"rpc/gdal_autotest/byte_rpc.tif"},
                      RealCase{"rpc/gdal_autotest/rpc.vrt"}, RealCase{"rpc/shareloc/wv3_20.NTF"},
                      RealCase{"rpc/shareloc/PHR1B_P_201709281038393_SEN_PRG_FC_178609-001.tif"},
                      RealCase{"rpc/orthority/qb2_basic1b.tif"}),
    [](const ::testing::TestParamInfo<RealCase>& param_info) {
      std::string s = param_info.param.file;
      s = s.substr(s.rfind('/') + 1);
      for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return s;
    });

TEST(ImageToGround, BatchEqualsSinglePoint) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/rpc.vrt"));
  const RfmModel m = model_from_rpc_metadata(kv, "rpc.vrt");
  const ImageToGround inv(m);
  std::vector<double> col, row, h;
  for (int i = 0; i < 37; ++i) {
    col.push_back(100.0 + 850.0 * i);
    row.push_back(31000.0 - 777.0 * i);
    h.push_back(-300.0 + 25.0 * i);
  }
  // Points the SIMD lanes hand to the scalar solver: far outside the domain,
  // and an invalid one (last).
  col.push_back(1e9);
  row.push_back(1e9);
  h.push_back(0.0);
  col.push_back(std::nan(""));
  row.push_back(1.0);
  h.push_back(0.0);
  std::vector<double> lon(col.size()), lat(col.size());
  std::vector<InverseStatus> st(col.size());
  inv.solve(col.size(), col.data(), row.data(), h.data(), lon.data(), lat.data(), st.data());
  for (std::size_t i = 0; i + 2 < col.size(); ++i) {
    const InverseResult r = inv.solve({col[i], row[i]}, h[i]);
    ASSERT_EQ(st[i], InverseStatus::Converged);
    ASSERT_TRUE(r.ok());
    const ImagePoint back = ground_to_image(m, {lon[i], lat[i], h[i]});
    // Arbitrary image points: 1e-9 px or the rounding limit of degrees.
    const double limit = std::max(1e-9, degree_rounding_limit_px(m, {lon[i], lat[i], h[i]}));
    EXPECT_LE(std::hypot(back.col - col[i], back.row - row[i]), limit);
    EXPECT_NEAR(lon[i], r.ground.lon, 1e-12);
    EXPECT_NEAR(lat[i], r.ground.lat, 1e-12);
  }
  EXPECT_EQ(st[st.size() - 2], inv.solve({1e9, 1e9}, 0.0).status);
  EXPECT_NE(st[st.size() - 2], InverseStatus::Converged);
  EXPECT_TRUE(std::isnan(lon[lon.size() - 2]));
  EXPECT_EQ(st.back(), InverseStatus::InvalidInput);
  EXPECT_TRUE(std::isnan(lon.back()));
}

TEST(ImageToGround, BatchOnArbitraryImagePointsMeetsTheTolerance) {
  // Image points that are not images of representable degrees: the rounding
  // check and the 3x3 polish run; every point ends within 1e-9 px or the
  // rounding limit, as the single-point solver does.
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/shareloc/wv3_20.NTF"));
  const RfmModel m = model_from_rpc_metadata(kv, "wv3_20.NTF");
  const ImageToGround inv(m);
  std::vector<double> col, row, h;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      col.push_back(5000.0 + 1700.123456789 * i);
      row.push_back(4000.0 + 1500.987654321 * j);
      h.push_back(-200.0 + 37.0 * ((i + j) % 13));
    }
  std::vector<double> lon(col.size()), lat(col.size());
  std::vector<InverseStatus> st(col.size());
  inv.solve(col.size(), col.data(), row.data(), h.data(), lon.data(), lat.data(), st.data());
  int over_tolerance = 0;
  for (std::size_t i = 0; i < col.size(); ++i) {
    ASSERT_EQ(st[i], InverseStatus::Converged) << i;
    const ImagePoint back = ground_to_image(m, {lon[i], lat[i], h[i]});
    const double px = std::hypot(back.col - col[i], back.row - row[i]);
    EXPECT_LE(px, std::max(1e-9, degree_rounding_limit_px(m, {lon[i], lat[i], h[i]})));
    const InverseResult single = inv.solve({col[i], row[i]}, h[i]);
    EXPECT_NEAR(px, single.residual_px, 1e-10);
    if (px > 1e-9) ++over_tolerance;
  }
  // At 0.3 m pixels near lon -58.6 a third of arbitrary image points have no
  // (lon, lat) pair of doubles within 1e-9 px; they are within the limit.
  RecordProperty("over_1e-9_px", over_tolerance);
}

TEST(ImageToGround, ConfigurableTolerance) {
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/shareloc/wv3_20.NTF"));
  const RfmModel m = model_from_rpc_metadata(kv, "wv3_20.NTF");
  InverseOptions loose;
  loose.pixel_tolerance = 0.5;
  const ImageToGround inv(m, loose);
  const ImagePoint p{20000.0, 17000.0};
  // A deliberately bad start: the loose tolerance stops early, the residual
  // it reports is what the forward model says.
  const GroundPoint bad{m.norm.lon_off + 0.5 * m.norm.lon_scale, m.norm.lat_off, 0.0};
  const InverseResult r = inv.solve_from(p, 0.0, bad);
  ASSERT_TRUE(r.ok());
  EXPECT_LE(r.residual_px, 0.5);
  EXPECT_GT(r.residual_px, 1e-9);
  const ImagePoint back = ground_to_image(m, r.ground);
  EXPECT_NEAR(std::hypot(back.col - p.col, back.row - p.row), r.residual_px, 1e-9);
  EXPECT_THROW(ImageToGround(m, InverseOptions{0.0, 10, 10.0}), Error);
}

TEST(ImageToGround, FailureReasons) {
  const RfmModel affine = affine_model();
  const ImageToGround inv(affine);
  EXPECT_EQ(inv.solve({std::nan(""), 1.0}, 0.0).status, InverseStatus::InvalidInput);
  EXPECT_EQ(inv.solve({1.0, 1.0}, INFINITY).status, InverseStatus::InvalidInput);

  // A point a million pixels away needs lon/lat far outside the domain.
  const InverseResult far = inv.solve({1e6, 200.0}, 500.0);
  EXPECT_EQ(far.status, InverseStatus::LeftDomain) << to_string(far.status);
  EXPECT_TRUE(std::isnan(far.ground.lon));

  // The column does not depend on lon/lat at all: singular Jacobian.
  RfmModel flat = affine;
  flat.samp_num = {};
  flat.samp_num[0] = 0.5;
  flat.samp_num[3] = 0.1;
  const InverseResult s = ImageToGround(flat).solve({130.0, 200.0}, 500.0);
  EXPECT_EQ(s.status, InverseStatus::SingularJacobian) << to_string(s.status);

  // Sample denominator 1 + L vanishes at L = -1: starting there fails cleanly.
  RfmModel pole = affine;
  pole.samp_den[1] = 1.0;
  pole.norm.lon_scale = 0.25;  // binary-exact, so that L = -1 exactly at 6.75
  const ImageToGround pinv(pole);
  const InverseResult z = pinv.solve_from({130.0, 200.0}, 500.0, {6.75, 45.0, 500.0});
  EXPECT_EQ(z.status, InverseStatus::ZeroDenominator) << to_string(z.status);

  // One step allowed from a bad start: not enough.
  InverseOptions one;
  one.max_iterations = 1;
  const KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/rpc.vrt"));
  const RfmModel m = model_from_rpc_metadata(kv, "rpc.vrt");
  const InverseResult mi = ImageToGround(m, one).solve_from(
      {15000.0, 16000.0}, 97.0, {m.norm.lon_off + 0.9 * m.norm.lon_scale, m.norm.lat_off, 97.0});
  EXPECT_EQ(mi.status, InverseStatus::MaxIterations) << to_string(mi.status);
  EXPECT_EQ(mi.iterations, 1);
  EXPECT_STREQ(to_string(InverseStatus::SingularJacobian),
               "singular Jacobian d(col,row)/d(lon,lat)");
}

}  // namespace
}  // namespace rfm
