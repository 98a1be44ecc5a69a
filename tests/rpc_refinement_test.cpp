// RPC refinement (rpc_refinement.hpp) on real vendor RPCs: a known affine
// distortion of the image, GCPs simulated from it, the refined standard RPC
// written as .RPB and read back by GDAL's own RPC transformer, compared with
// the truth over the whole domain. And the real QuickBird crop with its GCPs.
#include "rfm/fit/rpc_refinement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "rfm/formats/model_io.hpp"
#include "rfm/gcps/gcp_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;
using rfm::test::GdalRpcOracle;
using rfm::test::shared_data;
using rfm::test::TempDir;

// The distortion the GCPs reveal: true -> RFM, RPC00B pixels.
RefineOptions fixed_correction(CorrectionKind k) {
  RefineOptions o;
  o.auto_kind = false;
  o.kind = k;
  return o;
}

AffineCorrection distortion() {
  AffineCorrection a;
  a.row = {1.00021, 3.1e-4, -4.37};
  a.col = {-2.4e-4, 0.99968, 7.21};
  return a;
}

// GCPs at random places of the ground domain, imaged by the distorted model.
FitPoints simulate(const RfmModel& m, const AffineCorrection& a, std::size_t n, double sigma,
                   unsigned seed) {
  const GroundBox b = m.ground_domain();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::normal_distribution<double> noise(0.0, sigma);
  FitPoints pts;
  for (std::size_t i = 0; i < n; ++i) {
    FitPoint p;
    p.lon = b.min_lon + (b.max_lon - b.min_lon) * u(rng);
    p.lat = b.min_lat + (b.max_lat - b.min_lat) * u(rng);
    p.height = b.min_height + (b.max_height - b.min_height) * u(rng);
    const ImagePoint q = corrected_ground_to_image(m, a, {p.lon, p.lat, p.height});
    p.col = q.col + (sigma > 0 ? noise(rng) : 0.0);
    p.row = q.row + (sigma > 0 ? noise(rng) : 0.0);
    p.id = "p" + std::to_string(i);
    pts.push_back(p);
  }
  return pts;
}

// Writes `model` as IMAGE.RPB beside a blank GeoTIFF and returns GDAL's
// transformer built from what GDAL reads there.
std::unique_ptr<GdalRpcOracle> gdal_reads(const RfmModel& model, const TempDir& dir) {
  rfm::test::write_blank_geotiff(dir.file("scene.tif"), 16, 16);
  write_model(model, dir.file("scene.RPB"), false);
  return std::make_unique<GdalRpcOracle>(rfm::test::gdal_rpc_domain(dir.file("scene.tif")));
}

// Largest |GDAL(standard RPC) - truth| (px) over a 3D grid of the domain.
double max_gdal_error(const GdalRpcOracle& gdal, const RfmModel& source,
                      const AffineCorrection& truth) {
  const GroundBox b = source.ground_domain();
  double worst = 0.0;
  const int n = 25, layers = 7;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * j / (n - 1),
                            b.min_lat + (b.max_lat - b.min_lat) * i / (n - 1),
                            b.min_height + (b.max_height - b.min_height) * k / (layers - 1)};
        ImagePoint p;
        EXPECT_TRUE(gdal.ground_to_image(g, p));
        const ImagePoint q = corrected_ground_to_image(source, truth, g);
        worst = std::max(worst, std::hypot(p.col - q.col, p.row - q.row));
      }
  return worst;
}

double rms_vs_truth(const RefineResult& r, const RfmModel& source, const AffineCorrection& truth,
                    const FitPoints& at) {
  double s2 = 0.0;
  for (const FitPoint& p : at) {
    const GroundPoint g{p.lon, p.lat, p.height};
    const ImagePoint a = corrected_ground_to_image(source, r.correction, g);
    const ImagePoint b = corrected_ground_to_image(source, truth, g);
    s2 += (a.col - b.col) * (a.col - b.col) + (a.row - b.row) * (a.row - b.row);
  }
  return std::sqrt(s2 / (2.0 * static_cast<double>(at.size())));
}

struct Case {
  const char* path;
  FoldMethod expected;
};

class RefineVendorRpc : public ::testing::TestWithParam<Case> {};

TEST_P(RefineVendorRpc, NoiseFreeFourGcpsGiveTheTruthThroughGdal) {
  const RfmModel source = read_model(shared_data(GetParam().path));
  const AffineCorrection truth = distortion();
  const FitPoints gcps = simulate(source, truth, 4, 0.0, 7);
  RefineOptions o;
  o.auto_kind = false;
  const RefineResult r = refine_rpc(source, gcps, {}, o);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.correction.row[static_cast<std::size_t>(i)],
                truth.row[static_cast<std::size_t>(i)], 1e-7);
    EXPECT_NEAR(r.correction.col[static_cast<std::size_t>(i)],
                truth.col[static_cast<std::size_t>(i)], 1e-7);
  }
  EXPECT_EQ(r.standard.method, GetParam().expected);
  EXPECT_GT(r.control_before.rms_px, 1.0);
  EXPECT_LT(r.control_after.max_px, 1e-6);
  TempDir dir;
  const auto gdal = gdal_reads(r.standard.model, dir);
  const double e = max_gdal_error(*gdal, source, truth);
  std::printf("%s: %s, GDAL vs truth max %.3g px (own estimate %.3g px)\n", GetParam().path,
              to_string(r.standard.method), e, r.standard.max_error_px);
  EXPECT_LE(e, 1e-3);
  // The exact model in JSON keeps the correction.
  write_model(r.corrected, dir.file("refined.json"), false);
  const RfmModel back = read_model(dir.file("refined.json"));
  ASSERT_TRUE(back.affine_correction.has_value());
  EXPECT_EQ(back.affine_correction->row, r.correction.row);
  EXPECT_EQ(back.affine_correction->col, r.correction.col);
}

TEST_P(RefineVendorRpc, NoisyTenGcpsAtCheckPoints) {
  const RfmModel source = read_model(shared_data(GetParam().path));
  const AffineCorrection truth = distortion();
  const FitPoints gcps = simulate(source, truth, 10, 0.3, 17);
  const FitPoints check = simulate(source, truth, 60, 0.3, 18);
  const FitPoints exact = simulate(source, truth, 60, 0.0, 18);  // same places, no noise
  const RefineResult r = refine_rpc(source, gcps, check, fixed_correction(CorrectionKind::Affine));
  const double e = rms_vs_truth(r, source, truth, exact);
  std::printf("%s: 10 GCPs at 0.3 px, check RMS vs truth %.4f px, vs measured %.4f (before %.3f)\n",
              GetParam().path, e, r.check_after.rms_px, r.check_before.rms_px);
  EXPECT_LE(e, 0.2);
  EXPECT_LT(r.check_after.rms_px, 0.45);  // measured: noise 0.3 plus the model error
  EXPECT_GT(r.check_before.rms_px, 3.0);
  EXPECT_TRUE(r.outliers.empty());
  EXPECT_EQ(r.error_source, "check points");
  EXPECT_NEAR(r.corrected.err_rand, r.gsd_m * 0.3, r.gsd_m * 0.15);
}

INSTANTIATE_TEST_SUITE_P(Vendors, RefineVendorRpc,
                         ::testing::Values(Case{"rpc/rpcm/rpc_IKONOS.txt",
                                                FoldMethod::CommonDenominator},
                                           Case{"rpc/gdal_autotest/md_dg.RPB", FoldMethod::Refit}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.expected == FoldMethod::Refit
                                                  ? "SeparateDenominators"
                                                  : "SharedDenominator");
                         });

TEST(RefineRpc, ShiftFoldsIntoTheOffsetsExactly) {
  const RfmModel source = read_model(shared_data("rpc/gdal_autotest/md_dg.RPB"));
  AffineCorrection shift;
  shift.row = {1.0, 0.0, 2.75};
  shift.col = {0.0, 1.0, -1.5};
  const FitPoints gcps = simulate(source, shift, 1, 0.0, 3);
  RefineOptions o;
  o.kind = CorrectionKind::Shift;
  o.auto_kind = false;
  const RefineResult r = refine_rpc(source, gcps, {}, o);
  EXPECT_EQ(r.standard.method, FoldMethod::Offsets);
  EXPECT_NEAR(r.standard.model.norm.line_off, source.norm.line_off - 2.75, 1e-9);
  EXPECT_NEAR(r.standard.model.norm.samp_off, source.norm.samp_off + 1.5, 1e-9);
  EXPECT_EQ(r.standard.model.line_num, source.line_num);
  TempDir dir;
  EXPECT_LE(max_gdal_error(*gdal_reads(r.standard.model, dir), source, shift), 1e-6);
}

TEST(RefineRpc, CorrectionWithoutCrossTermsFoldsIntoOffsetsAndScales) {
  const RfmModel source = read_model(shared_data("rpc/gdal_autotest/md_dg.RPB"));
  AffineCorrection scale;
  scale.row = {1.0003, 0.0, -2.0};
  scale.col = {0.0, 0.9996, 1.0};
  const FoldedModel f = fold_affine_correction(source, scale);
  EXPECT_EQ(f.method, FoldMethod::OffsetsAndScales);
  EXPECT_NEAR(f.model.norm.line_scale, source.norm.line_scale / 1.0003, 1e-9);
  TempDir dir;
  EXPECT_LE(max_gdal_error(*gdal_reads(f.model, dir), source, scale), 1e-6);
}

TEST(RefineRpc, OutliersAreRemovedAndListed) {
  const RfmModel source = read_model(shared_data("rpc/rpcm/rpc_IKONOS.txt"));
  const AffineCorrection truth = distortion();
  FitPoints gcps = simulate(source, truth, 20, 0.3, 27);
  gcps[4].col += 25.0;
  gcps[11].row -= 18.0;
  const RefineResult r = refine_rpc(source, gcps, {}, RefineOptions{});
  ASSERT_EQ(r.outliers.size(), 2u);
  EXPECT_EQ(r.outliers[0].id, "p4");
  EXPECT_EQ(r.outliers[1].id, "p11");
  EXPECT_LT(r.control_after.rms_px, 0.4);
}

TEST(RefineRpc, ThirtyPercentBlundersFoundHalfRefused) {
  const RfmModel source = read_model(shared_data("rpc/rpcm/rpc_IKONOS.txt"));
  const AffineCorrection truth = distortion();
  FitPoints gcps = simulate(source, truth, 30, 0.3, 29);
  std::mt19937 rng(30);
  std::uniform_real_distribution<double> size(20.0, 50.0), angle(0.0, 2.0 * M_PI);
  auto blunder = [&](FitPoint& p) {
    const double s = size(rng), a = angle(rng);
    p.col += s * std::cos(a);
    p.row += s * std::sin(a);
  };
  for (std::size_t i = 0; i < 9; ++i) blunder(gcps[3 * i + 1]);
  const RefineResult r = refine_rpc(source, gcps, {}, RefineOptions{});
  std::set<std::string> found;
  for (const GcpOutlier& o : r.outliers) found.insert(o.id);
  std::set<std::string> planted;
  for (std::size_t i = 0; i < 9; ++i) planted.insert("p" + std::to_string(3 * i + 1));
  EXPECT_EQ(found, planted);
  EXPECT_LT(r.control_after.rms_px, 0.4);
  // Half the points wrong: refused with the count.
  for (std::size_t i = 0; i < 30; i += 2) blunder(gcps[i]);
  try {
    refine_rpc(source, gcps, {}, RefineOptions{});
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(" of 30 points disagree"), std::string::npos) << e.what();
  }
}

TEST(RefineRpc, TooFewGcpsForTheCorrection) {
  const RfmModel source = read_model(shared_data("rpc/rpcm/rpc_IKONOS.txt"));
  const FitPoints gcps = simulate(source, distortion(), 2, 0.0, 1);
  try {
    refine_rpc(source, gcps, {}, fixed_correction(CorrectionKind::Affine));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("affine correction (6 parameters) needs >= 3 control "
                                         "points, got 2"),
              std::string::npos)
        << e.what();
  }
}

TEST(RefineRpc, QuickBirdCropWithItsGcpsLowersTheLeaveOneOutResiduals) {
  const RfmModel source = read_model(shared_data("rpc/orthority/qb2_basic1b.tif"));
  const Gcps geojson = read_gcps(shared_data("rpc/orthority/gcps.geojson"));
  // The GeoTIFF carries the same GCPs (orthority writes them in its centre
  // convention too).
  GcpReadOptions centre;
  centre.pixel_convention = PixelConvention::Center;
  const Gcps tiff = read_gcps(shared_data("rpc/orthority/qb2_basic1b.tif"), centre);
  ASSERT_EQ(geojson.size(), 5u);
  ASSERT_EQ(tiff.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(geojson[i].point.col, tiff[i].point.col, 1e-9);
    EXPECT_NEAR(geojson[i].point.lat, tiff[i].point.lat, 1e-9);
  }
  FitPoints control, check;
  split_gcps(geojson, control, check);
  for (CorrectionKind k :
       {CorrectionKind::Shift, CorrectionKind::ShiftDrift, CorrectionKind::Affine}) {
    RefineOptions o;
    o.kind = k;
    o.auto_kind = false;
    const RefineResult r = refine_rpc(source, control, {}, o);
    std::printf("QuickBird %s: leave-one-out RMS %.3f -> %.3f px (max %.3f -> %.3f)\n",
                to_string(k), r.loo_before.rms_px, r.loo_after.rms_px, r.loo_before.max_px,
                r.loo_after.max_px);
    EXPECT_EQ(r.loo_before.points, 5u);
    EXPECT_LT(r.loo_after.rms_px, r.loo_before.rms_px);
    if (k == CorrectionKind::Shift) {
      EXPECT_LT(r.loo_after.rms_px, 0.2 * r.loo_before.rms_px);
    }
  }
}

}  // namespace
