// Radial terms from GCPs in the refinement (rpc_refinement.hpp; Gong & Zhang
// 2003, section 5.2): the RPC of an ideal (distortion-free) frame camera,
// GCPs simulated from the same camera with its strong lens distortion
// (samples/aerial_distorted.json). The radial kinds win the leave-one-out
// comparison and beat the affine at independent check points; with GCPs of
// a camera without distortion they are scored but not chosen; with too few
// or poorly spread GCPs they are not offered and the report says why; a
// model that already has an image correction is refined on top of it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rfm/fit/rpc_refinement.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/image_correction.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "support/error_message.hpp"
#include "support/gcp_simulation.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

const FrameCamera& distorted_camera() {
  return dynamic_cast<const FrameCamera&>(test::sample_sensor("aerial_distorted.json"));
}

// The same camera without its lens distortion.
const FrameCamera& ideal_camera() {
  static const FrameCamera ideal = [] {
    const FrameCamera& d = distorted_camera();
    InteriorOrientation io = d.interior();
    io.distortion = Distortion{};
    return FrameCamera(d.crs(), d.width(), d.height(), io, d.exterior());
  }();
  return ideal;
}

const std::vector<double> kHeights{650.0, 800.0, 950.0};

// The RPC of the ideal camera (terrain-independent fit, sub-pixel exact).
const RfmModel& ideal_rpc() {
  static const RfmModel m =
      test::fit_terrain_independent(ideal_camera(), {kHeights.front(), kHeights.back()}).fit.model;
  return m;
}

// Largest and RMS (per axis) distance of the corrected model from the truth.
struct Error2 {
  double rms = 0.0, max = 0.0;
};
Error2 against(const RfmModel& corrected, const FitPoints& truth) {
  Error2 e;
  double s2 = 0.0;
  for (const FitPoint& p : truth) {
    const ImagePoint q = ground_to_corrected_image(corrected, {p.lon, p.lat, p.height});
    const double d2 = (q.col - p.col) * (q.col - p.col) + (q.row - p.row) * (q.row - p.row);
    s2 += d2;
    e.max = std::max(e.max, std::sqrt(d2));
  }
  e.rms = std::sqrt(s2 / (2.0 * static_cast<double>(truth.size())));
  return e;
}

const CorrectionScore& score_of(const RefineResult& r, CorrectionKind k) {
  for (const CorrectionScore& s : r.scores)
    if (s.kind == k) return s;
  throw std::runtime_error("no score");
}

RefineOptions fixed(CorrectionKind k) {
  RefineOptions o;
  o.auto_kind = false;
  o.kind = k;
  return o;
}

TEST(RefineRadial, DistortedCameraRadialWinsAndBeatsAffineAtCheckPoints) {
  // The ideal RPC reproduces the ideal camera; the lens moves the corners
  // by ~100 px.
  const FitPoints ideal_truth = test::simulate_gcps(ideal_camera(), 200, kHeights, 0.0, 7, true);
  EXPECT_LT(test::max_against(ideal_rpc(), ideal_truth), 0.05);
  const FitPoints gcps = test::simulate_gcps(distorted_camera(), 30, kHeights, 0.3, 11);
  const FitPoints check = test::simulate_gcps(distorted_camera(), 400, kHeights, 0.0, 13, true);
  const double before = test::max_against(ideal_rpc(), check);
  const RefineResult r = refine_rpc(ideal_rpc(), gcps, {}, RefineOptions{});
  std::printf("%s", format_refine_text(r).c_str());
  ASSERT_TRUE(is_radial(r.kind)) << to_string(r.kind);
  ASSERT_TRUE(r.distortion.has_value());
  EXPECT_TRUE(r.outliers.empty());
  // The leave-one-out error supports it by far more than the margin.
  EXPECT_LT(score_of(r, r.kind).loo_rms_px, 0.5 * score_of(r, CorrectionKind::Affine).loo_rms_px);
  // The lens's k1 (-0.05 in focal-length units) in half-diagonal units.
  const double f_px = 24.0 / 0.006, radius = 0.5 * std::hypot(6000.0, 4000.0);
  EXPECT_NEAR(r.distortion->k1, -0.05 * (radius / f_px) * (radius / f_px), 0.01);
  // The affine alone leaves residuals of tens of px (20 of the 30 GCPs look
  // like outliers, and it is refused); without the outlier test:
  EXPECT_NE(test::message_of([&] {
              refine_rpc(ideal_rpc(), gcps, {}, fixed(CorrectionKind::Affine));
            }).find("points disagree"),
            std::string::npos);
  RefineOptions plain_affine = fixed(CorrectionKind::Affine);
  plain_affine.outlier_threshold_px = 0.0;
  const RefineResult affine = refine_rpc(ideal_rpc(), gcps, {}, plain_affine);
  const Error2 e_radial = against(r.corrected, check), e_affine = against(affine.corrected, check);
  std::printf(
      "distorted camera, %zu independent check points: source max %.1f px; %s rms %.3f max %.3f "
      "px; affine rms %.2f max %.2f px\n",
      check.size(), before, to_string(r.kind), e_radial.rms, e_radial.max, e_affine.rms,
      e_affine.max);
  EXPECT_GT(before, 50.0);
  EXPECT_LT(e_radial.max, 3.0);
  EXPECT_LT(e_radial.rms, 0.2 * e_affine.rms);
  // The exact model holds the distortion (JSON round trip); the standard RPC
  // is a refit whose error the report states.
  test::TempDir dir;
  write_model(r.corrected, dir.file("radial.json"), false);
  const RfmModel back = read_model(dir.file("radial.json"));
  ASSERT_TRUE(back.distortion && back.affine_correction);
  EXPECT_NEAR(against(back, check).max, e_radial.max, 1e-6);
  // The standard RPC is a cubic refit; its stated error bounds what it does
  // at the check points inside the image.
  EXPECT_EQ(r.standard.method, FoldMethod::Refit);
  double standard_vs_corrected = 0.0;
  for (const FitPoint& p : check) {
    const GroundPoint g{p.lon, p.lat, p.height};
    const ImagePoint a = ground_to_corrected_image(r.corrected, g);
    const ImagePoint b = ground_to_corrected_image(r.standard.model, g);
    standard_vs_corrected =
        std::max(standard_vs_corrected, std::hypot(a.col - b.col, a.row - b.row));
  }
  std::printf("standard RPC: stated max error %.3f px, at the check points %.3f px\n",
              r.standard.max_error_px, standard_vs_corrected);
  EXPECT_GT(standard_vs_corrected, 0.01);
  EXPECT_LT(standard_vs_corrected, 1.2 * r.standard.max_error_px);
  EXPECT_LT(r.standard.max_error_px, 5.0);
  EXPECT_NE(format_refine_text(r).find("radial correction has no exact RPC form"),
            std::string::npos);
  EXPECT_NE(format_refine_json(r).find("\"radial\""), std::string::npos);
}

TEST(RefineRadial, CameraWithoutDistortionDoesNotChooseRadial) {
  // The ideal camera's GCPs, 2.5 px off in columns: a bias, no lens.
  FitPoints gcps = test::simulate_gcps(ideal_camera(), 30, kHeights, 0.3, 11);
  for (FitPoint& p : gcps) p.col += 2.5;
  const RefineResult r = refine_rpc(ideal_rpc(), gcps, {}, RefineOptions{});
  std::printf("%s", format_refine_text(r).c_str());
  EXPECT_FALSE(is_radial(r.kind)) << to_string(r.kind);
  EXPECT_FALSE(r.distortion.has_value());
  EXPECT_FALSE(r.corrected.distortion.has_value());
  // Offered and scored, just not better by the margin.
  EXPECT_TRUE(score_of(r, CorrectionKind::Radial).scored);
  EXPECT_TRUE(score_of(r, CorrectionKind::RadialK2).scored);
  EXPECT_NEAR(r.correction.col[2], -2.5, 0.3);
}

TEST(RefineRadial, TooFewOrPoorlySpreadGcpsAreNotOffered) {
  // 8 GCPs of the distorted camera: no affine kind explains them, and the
  // refusal says why radial was not tried.
  const std::string refusal = test::message_of([] {
    refine_rpc(ideal_rpc(), test::simulate_gcps(distorted_camera(), 8, kHeights, 0.3, 11), {},
               RefineOptions{});
  });
  EXPECT_NE(refusal.find("points disagree"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("or the image has a lens distortion: the radial correction was not "
                         "offered: needs >= 10 control points, got 8"),
            std::string::npos)
      << refusal;
  // 8 GCPs of a camera without distortion, 2 px off: refined, radial not
  // offered, the report says why.
  FitPoints few = test::simulate_gcps(ideal_camera(), 8, kHeights, 0.3, 11);
  for (FitPoint& p : few) p.row -= 2.0;
  RefineResult r = refine_rpc(ideal_rpc(), few, {}, RefineOptions{});
  std::string text = format_refine_text(r);
  EXPECT_FALSE(is_radial(r.kind));
  EXPECT_FALSE(score_of(r, CorrectionKind::Radial).scored);
  EXPECT_NE(text.find("radial       -  not offered: needs >= 10 control points, got 8"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("radial-k2    -  not offered: needs >= 15 control points"), std::string::npos)
      << text;

  // 40 GCPs, all within 0.45 of the image radius of the centre.
  const FitPoints all = test::simulate_gcps(ideal_camera(), 400, kHeights, 0.3, 17);
  FitPoints central;
  for (const FitPoint& p : all)
    if (central.size() < 40 &&
        std::hypot(p.col - 3000.0, p.row - 2000.0) < 0.45 * std::hypot(3000.0, 2000.0))
      central.push_back(p);
  ASSERT_EQ(central.size(), 40u);
  const RadialSpread spread = radial_spread(ideal_rpc(), central);
  EXPECT_EQ(spread.outer, 0u);
  EXPECT_FALSE(spread.well_spread());
  r = refine_rpc(ideal_rpc(), central, {}, RefineOptions{});
  text = format_refine_text(r);
  EXPECT_FALSE(is_radial(r.kind));
  EXPECT_NE(text.find("not offered: the GCPs do not cover the image radius"), std::string::npos)
      << text;
  EXPECT_NE(text.find("40 control points: 40 within half the image radius, 0 beyond it"),
            std::string::npos)
      << text;
  // Asked for explicitly, it is refused with the reason.
  const std::string refused = test::message_of(
      [&] { refine_rpc(ideal_rpc(), central, {}, fixed(CorrectionKind::Radial)); });
  EXPECT_NE(
      refused.find("the radial correction is not possible: the GCPs do not cover the image radius"),
      std::string::npos)
      << refused;
  EXPECT_NE(refused.find("use the affine correction"), std::string::npos) << refused;
}

TEST(RefineRadial, CorrectedModelIsRefinedOnTopOfItsCorrection) {
  const FitPoints gcps = test::simulate_gcps(distorted_camera(), 30, kHeights, 0.3, 11);
  const FitPoints check = test::simulate_gcps(distorted_camera(), 400, kHeights, 0.0, 13, true);
  const RefineResult first = refine_rpc(ideal_rpc(), gcps, {}, RefineOptions{});
  ASSERT_TRUE(first.corrected.distortion.has_value());
  const Error2 e1 = against(first.corrected, check);
  // The image was later cropped/shifted: the same camera 4 px right and
  // 3 px down.
  FitPoints moved = test::simulate_gcps(distorted_camera(), 20, kHeights, 0.3, 19);
  FitPoints moved_check = check;
  for (FitPoints* set : {&moved, &moved_check})
    for (FitPoint& p : *set) {
      p.col += 4.0;
      p.row += 3.0;
    }
  const RefineResult second = refine_rpc(first.corrected, moved, {}, RefineOptions{});
  std::printf("%s", format_refine_text(second).c_str());
  EXPECT_FALSE(is_radial(second.kind));
  EXPECT_NE(score_of(second, CorrectionKind::Radial).error.find("already has an image correction"),
            std::string::npos);
  ASSERT_TRUE(second.corrected.distortion.has_value());
  EXPECT_EQ(second.corrected.distortion->k1, first.corrected.distortion->k1);
  // "before" is the corrected source as given: ~5 px off, not ~100.
  EXPECT_NEAR(second.control_before.rms_px, 3.5, 0.6);
  const Error2 e2 = against(second.corrected, moved_check);
  std::printf("refined on top: rms %.3f max %.3f px (first refinement rms %.3f max %.3f px)\n",
              e2.rms, e2.max, e1.rms, e1.max);
  EXPECT_LT(e2.rms, e1.rms + 0.15);
  EXPECT_LT(e2.max, e1.max + 0.5);
  // An affine kind asked for composes too; a radial one is refused.
  const RefineResult affine = refine_rpc(first.corrected, moved, {}, fixed(CorrectionKind::Affine));
  EXPECT_LT(against(affine.corrected, moved_check).rms, e1.rms + 0.15);
  EXPECT_NE(test::message_of([&] {
              refine_rpc(first.corrected, moved, {}, fixed(CorrectionKind::Radial));
            }).find("already has an image correction"),
            std::string::npos);
}

}  // namespace
}  // namespace rfm
