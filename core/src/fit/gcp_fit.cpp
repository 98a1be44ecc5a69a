// Terrain-dependent fit (gcp_fit.hpp): cross-validated choice of the
// variant, iterative outlier test, checks of the height geometry.
#include "rfm/fit/gcp_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fit/gross_error_screen.hpp"
#include "fit/outlier_rejection.hpp"
#include "fit/unwrapped_longitude.hpp"
#include "rfm/fit/fit_requirements.hpp"
#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/metres_per_degree.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {
namespace {

// GCPs whose heights span less than this are taken as lying at one height:
// no 3D model can be determined from them.
constexpr double kOneHeightSpanM = 1.0;

std::string variant_text(int order, Denominator d) {
  return "order " + std::to_string(order) + " " + to_string(d);
}

// Residual model - measured (pixels) of one point.
void residual(const RfmModel& m, const FitPoint& p, double& dr, double& dc) {
  const ImagePoint q = ground_to_image(m, GroundPoint{p.lon, p.lat, p.height});
  dr = q.row - p.row;
  dc = q.col - p.col;
}

// Held-out RMS of a candidate: k-fold (fold = index mod k) or leave-one-out.
CandidateScore score(const FitPoints& pts, const FitOptions& fo, int folds) {
  CandidateScore s;
  s.order = fo.order;
  s.denominator = fo.denominator;
  s.regularization = fo.regularization;
  const std::size_t k = static_cast<std::size_t>(folds);
  double sum2 = 0.0;
  std::size_t count = 0;
  try {
    for (std::size_t f = 0; f < k; ++f) {
      FitPoints train, test;
      for (std::size_t i = 0; i < pts.size(); ++i) (i % k == f ? test : train).push_back(pts[i]);
      if (test.empty()) continue;
      const FitResult r = fit_rfm(train, fo);
      for (const FitPoint& p : test) {
        double dr = 0.0, dc = 0.0;
        residual(r.model, p, dr, dc);
        sum2 += dr * dr + dc * dc;
        count += 2;
      }
    }
    s.cv_rms_px = std::sqrt(sum2 / static_cast<double>(count));
    s.fitted = std::isfinite(s.cv_rms_px);
    if (!s.fitted) s.error = "non-finite held-out residuals";
  } catch (const Error& e) {
    s.error = e.what();
  }
  return s;
}

int unknowns(const CandidateScore& c) {
  return fit_requirements(c.order, c.denominator).unknowns;
}

// The heights the GCPs span. At one height nothing determines the H terms:
// refused.
struct HeightSpan {
  double min = 1e300, max = -1e300;
};
HeightSpan require_height_span(const FitPoints& pts) {
  HeightSpan h;
  for (const FitPoint& p : pts) {
    h.min = std::min(h.min, p.height);
    h.max = std::max(h.max, p.height);
  }
  const std::size_t n = pts.size();
  if (n > 0 && h.max - h.min < kOneHeightSpanM)
    throw Error(ErrorKind::InvalidContent, {},
                "GCPs: all " + std::to_string(n) + " GCPs lie at one height (" +
                    format_double(h.min) + " to " + format_double(h.max) +
                    " m): they cannot determine how the image moves with height, so no "
                    "3D RFM can be fitted; add GCPs at other heights (hills, roofs, "
                    "valleys), or use the GCPs to refine an existing RPC (rfm refine)");
  return h;
}

// The variants and regularizations among which cross-validation chooses
// (only the given one when nothing is automatic).
struct Candidates {
  std::vector<int> orders;
  std::vector<Denominator> denominators;
  std::vector<Regularization> regularizations;
  bool automatic = false;
};
Candidates candidates_of(const GcpFitOptions& opt) {
  Candidates c;
  c.orders = opt.auto_order ? std::vector<int>{1, 2, 3} : std::vector<int>{opt.fit.order};
  c.denominators =
      opt.auto_denominator
          ? std::vector<Denominator>{Denominator::Separate, Denominator::Common, Denominator::None}
          : std::vector<Denominator>{opt.fit.denominator};
  c.automatic = opt.auto_order || opt.auto_denominator;
  c.regularizations =
      c.automatic && !opt.fixed_regularization
          ? std::vector<Regularization>{Regularization::none(), Regularization::automatic()}
          : std::vector<Regularization>{opt.fit.regularization};
  return c;
}

// Too few points for every requested variant (Table 1) is an error that
// lists what the points support.
void require_a_supported_candidate(const Candidates& c, std::size_t n) {
  for (int o : c.orders)
    for (Denominator d : c.denominators)
      if (static_cast<long long>(n) >= fit_requirements(o, d).minimum_points) return;
  std::string asked;
  for (int o : c.orders)
    for (Denominator d : c.denominators) {
      const FitRequirements r = fit_requirements(o, d);
      asked += (asked.empty() ? "" : ", ") + variant_text(o, d) +
               " needs >= " + std::to_string(r.minimum_points);
    }
  throw Error(ErrorKind::InvalidContent, {},
              "GCPs: too few control points (" + std::to_string(n) + "): " + asked +
                  " (Table 1); these points support: " + supported_variants(n));
}

// The held-out score of every candidate; a candidate whose training folds
// are too small for its variant is listed with the reason.
std::vector<CandidateScore> cross_validate(const FitPoints& p, const Candidates& c,
                                           const GcpFitOptions& opt) {
  const int folds = opt.folds > 0    ? std::min<int>(opt.folds, static_cast<int>(p.size()))
                    : p.size() <= 20 ? static_cast<int>(p.size())
                                     : 10;
  const std::size_t train =
      p.size() - (p.size() + static_cast<std::size_t>(folds) - 1) / static_cast<std::size_t>(folds);
  std::vector<CandidateScore> scores;
  for (int o : c.orders)
    for (Denominator d : c.denominators)
      for (const Regularization& r : c.regularizations) {
        FitOptions fo = opt.fit;
        fo.order = o;
        fo.denominator = d;
        fo.regularization = r;
        const int need = fit_requirements(o, d).minimum_points;
        if (static_cast<long long>(train) < need) {
          CandidateScore s;
          s.order = o;
          s.denominator = d;
          s.regularization = r;
          s.error = "too few points in a cross-validation fold (" + std::to_string(train) + " < " +
                    std::to_string(need) + ")";
          scores.push_back(s);
          continue;
        }
        scores.push_back(score(p, fo, folds));
      }
  return scores;
}

// The simplest eligible candidate within 2% of the best eligible score:
// fewer unknowns and no regularization win ties, as the paper advises a
// lower order. Returns its index, or scores.size() when none is eligible.
std::size_t pick_candidate(const std::vector<CandidateScore>& scores) {
  auto usable = [](const CandidateScore& s) { return s.fitted && s.ineligible.empty(); };
  std::size_t best = scores.size();
  for (std::size_t i = 0; i < scores.size(); ++i)
    if (usable(scores[i]) &&
        (best == scores.size() || scores[i].cv_rms_px < scores[best].cv_rms_px))
      best = i;
  if (best == scores.size()) return best;
  std::size_t pick = best;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const CandidateScore& s = scores[i];
    if (!usable(s) || s.cv_rms_px > 1.02 * scores[best].cv_rms_px) continue;
    const CandidateScore& p = scores[pick];
    const bool simpler =
        unknowns(s) < unknowns(p) ||
        (unknowns(s) == unknowns(p) && s.regularization.mode == Regularization::Mode::None &&
         p.regularization.mode != Regularization::Mode::None);
    if (simpler) pick = i;
  }
  return pick;
}

FitOptions options_of(const CandidateScore& c, FitOptions base) {
  base.order = c.order;
  base.denominator = c.denominator;
  base.regularization = c.regularization;
  return base;
}

// The model of `fo` on `pts` with the validity domain it will be written
// with (the points' ground box), so that the pole test sees that domain.
RfmModel fit_as_written(const FitPoints& pts, const FitOptions& fo) {
  RfmModel m = fit_rfm(pts, fo).model;
  m.ground_validity = ground_box_of_points(pts, m.norm.lon_off);
  return m;
}

std::string candidate_list(const std::vector<CandidateScore>& scores) {
  std::string why;
  for (const CandidateScore& s : scores)
    why += "\n  " + variant_text(s.order, s.denominator) + ", regularization " +
           to_string(s.regularization) + ": " +
           (!s.fitted               ? s.error
            : !s.ineligible.empty() ? s.ineligible
                                    : "eligible");
  return why;
}

// The chosen candidate: the best by cross-validation whose model, fitted to
// all the points, has no pole in its domain (unless poles are allowed);
// candidates with a pole are marked ineligible. Throws when none is left.
FitOptions choose_candidate(std::vector<CandidateScore>& scores, const FitPoints& pts,
                            const GcpFitOptions& opt, double& cv_rms) {
  for (;;) {
    const std::size_t i = pick_candidate(scores);
    if (i == scores.size()) {
      bool any_fitted = false;
      for (const CandidateScore& s : scores) any_fitted |= s.fitted;
      throw Error(ErrorKind::Numerical, {},
                  "GCPs: no eligible candidate variant with " + std::to_string(pts.size()) +
                      " points" +
                      (any_fitted ? " (every model that could be fitted has a pole in its "
                                    "domain; --allow-poles writes one anyway)"
                                  : "; these points support: " + supported_variants(pts.size())) +
                      "; the candidates:" + candidate_list(scores));
    }
    const FitOptions fo = options_of(scores[i], opt.fit);
    if (!opt.allow_poles) {
      const std::string pole = pole_description(fit_as_written(pts, fo));
      if (!pole.empty()) {
        scores[i].ineligible = "pole: " + pole;
        continue;
      }
    }
    for (CandidateScore& s : scores) s.chosen = false;
    scores[i].chosen = true;
    cv_rms = scores[i].cv_rms_px;
    return fo;
  }
}

// More disagreeing points than the method can tell from the good ones: a
// refusal that says how many and by how much.
void refuse_if_inseparable(const FitPoints& pts, const std::vector<bool>& outlier,
                           const std::vector<double>& residual, double threshold,
                           const GcpFitOptions& opt) {
  std::vector<double> bad;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (outlier[i]) bad.push_back(residual[i]);
  if (static_cast<double>(bad.size()) <= opt.max_outlier_fraction * static_cast<double>(pts.size()))
    return;
  std::sort(bad.begin(), bad.end());
  throw Error(ErrorKind::InvalidContent, {},
              "GCPs: " + std::to_string(bad.size()) + " of " + std::to_string(pts.size()) +
                  " points disagree with the model the others support by more than " +
                  format_double(std::round(threshold * 100) / 100) + " px (median " +
                  format_double(std::round(bad[bad.size() / 2] * 10) / 10) + " px, largest " +
                  format_double(std::round(bad.back() * 10) / 10) + " px); more than " +
                  format_double(opt.max_outlier_fraction * 100) +
                  "% cannot be told apart from the good points, so no model is written; check "
                  "the GCP file (point ids, pixel convention, ground CRS, lon/lat order) or "
                  "remove the bad points");
}

// The residual test with the chosen variant, started from the screen's
// outliers: every point the chosen model explains within the threshold is
// (re-)admitted, the worst beyond it removed one at a time. No cap: too many
// outliers are refused. Returns the outlier mask and their residuals.
std::vector<bool> residual_test(const FitPoints& pts, const FitOptions& chosen,
                                const GcpFitOptions& opt, const std::vector<bool>& screened,
                                std::vector<double>& residual_px) {
  OutlierTestOptions test;
  test.threshold_px = opt.outlier_threshold_px;
  test.max_outliers = pts.size();
  test.min_kept =
      static_cast<std::size_t>(fit_requirements(chosen.order, chosen.denominator).minimum_points);
  RfmModel last;
  const std::vector<bool> outlier = reject_outliers(
      pts.size(), test,
      [&](const std::vector<bool>& kept) {
        FitPoints subset;
        for (std::size_t i = 0; i < pts.size(); ++i)
          if (kept[i]) subset.push_back(pts[i]);
        last = fit_rfm(subset, chosen).model;
      },
      [&](std::size_t i, double& dr, double& dc) { residual(last, pts[i], dr, dc); }, screened);
  residual_px.assign(pts.size(), 0.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double dr = 0.0, dc = 0.0;
    residual(last, pts[i], dr, dc);
    residual_px[i] = std::hypot(dr, dc);
  }
  return outlier;
}

FitPoints kept_points(const FitPoints& pts, const std::vector<bool>& outlier) {
  FitPoints out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!outlier[i]) out.push_back(pts[i]);
  return out;
}

// Principal spreads (standard deviations along and across the main axis)
// of 2D positions.
struct Spread {
  double along = 0.0, across = 0.0;
};
template <class XY>
Spread spread_of(std::size_t n, XY&& xy) {
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double x = 0.0, y = 0.0;
    xy(i, x, y);
    mx += x;
    my += y;
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double x = 0.0, y = 0.0;
    xy(i, x, y);
    sxx += (x - mx) * (x - mx);
    syy += (y - my) * (y - my);
    sxy += (x - mx) * (y - my);
  }
  sxx /= static_cast<double>(n);
  syy /= static_cast<double>(n);
  sxy /= static_cast<double>(n);
  const double mean = 0.5 * (sxx + syy);
  const double d = std::sqrt(std::max(0.0, 0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy));
  return {std::sqrt(mean + d), std::sqrt(std::max(0.0, mean - d))};
}

// Points (nearly) on one line determine nothing across it: refused, in the
// image and on the ground, with the spreads.
constexpr double kLineRatio = 0.05;
void require_spread(const FitPoints& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return;
  const Spread img = spread_of(n, [&](std::size_t i, double& x, double& y) {
    x = pts[i].col;
    y = pts[i].row;
  });
  auto px = [](double v) { return format_double(std::round(v * 10) / 10); };
  if (img.across <= kLineRatio * img.along) {
    bool one_row = true, one_col = true;
    for (const FitPoint& p : pts) {
      one_row &= std::fabs(p.row - pts[0].row) < 0.5;
      one_col &= std::fabs(p.col - pts[0].col) < 0.5;
    }
    const std::string where = one_row   ? "all lie on one image line (row " + px(pts[0].row) + ")"
                              : one_col ? "all lie on one image column (col " + px(pts[0].col) + ")"
                                        : "lie nearly on one line in the image (spread " +
                                              px(img.across) + " px across it, " + px(img.along) +
                                              " px along it)";
    throw Error(ErrorKind::InvalidContent, {},
                "GCPs: the " + std::to_string(n) + " GCPs " + where +
                    ": they cannot determine the model away from that line; measure GCPs "
                    "spread over the whole image");
  }
  double lat0 = 0.0;
  for (const FitPoint& p : pts) lat0 += p.lat / static_cast<double>(n);
  const MetresPerDegree mpd = metres_per_degree(lat0);
  const Spread gnd = spread_of(n, [&](std::size_t i, double& x, double& y) {
    x = detail::unwrapped_longitude(pts[i].lon, pts[0].lon) * mpd.east;
    y = pts[i].lat * mpd.north;
  });
  if (gnd.across <= kLineRatio * gnd.along)
    throw Error(ErrorKind::InvalidContent, {},
                "GCPs: the " + std::to_string(n) +
                    " GCPs lie nearly on one line on the ground (spread " + px(gnd.across) +
                    " m across it, " + px(gnd.along) +
                    " m along it): they cannot determine the model away from that line; "
                    "measure GCPs spread over the whole scene (or check the ground "
                    "coordinates: a constant longitude or latitude column?)");
}

// What the heights of the GCPs imply for the model's use: height terms
// dropped (two or three heights), or little relief displacement between
// the lowest and the highest GCP.
void add_height_notes(const FitPoints& pts, const HeightSpan& h, GcpFitResult& result) {
  for (const std::string& t : result.report.diagnostics.dropped_terms)
    if (t.find('H') != std::string::npos) {
      result.notes.push_back("the GCPs lie on " +
                             std::to_string(result.report.diagnostics.height_layers) +
                             " heights: the height terms they cannot determine were dropped; "
                             "the model holds inside the GCPs' height range (" +
                             format_double(h.min) + " to " + format_double(h.max) + " m)");
      break;
    }
  // When the relief displacement is small, the height terms rest on little
  // evidence and the model must not be used outside the GCPs' heights (its
  // validity domain). The rate comes from the plain order-1 polynomial, the
  // most stable estimate (the chosen model's own height terms may be noise).
  double parallax = 0.0;
  FitOptions linear;
  linear.order = 1;
  linear.denominator = Denominator::None;
  linear.regularization = Regularization::none();
  const RfmModel plane = fit_rfm(pts, linear).model;
  for (const FitPoint& p : pts) {
    ImageJacobian j;
    ground_to_image(plane, GroundPoint{p.lon, p.lat, p.height}, j);
    parallax = std::max(parallax, std::hypot(j.dcol_dh, j.drow_dh) * (h.max - h.min));
  }
  if (parallax < 5.0)
    result.notes.push_back(
        "the GCP heights span " + format_double(std::round((h.max - h.min) * 10) / 10) +
        " m, only " + format_double(std::round(parallax * 100) / 100) +
        " px of relief displacement: the height terms are weakly determined; "
        "use the model only between " +
        format_double(h.min) + " and " + format_double(h.max) + " m (its validity domain)");
}

}  // namespace

double GcpOutlier::norm_px() const {
  return std::hypot(row_px, col_px);
}

std::string supported_variants(std::size_t points) {
  std::string out;
  for (const auto& [o, d] : all_fit_variants())
    if (static_cast<long long>(points) >= fit_requirements(o, d).minimum_points)
      out += (out.empty() ? "" : ", ") + variant_text(o, d);
  return out.empty() ? "none (order 1 none needs 4)" : out;
}

double control_rms_px(const GcpFitResult& r) {
  const AccuracyStats& c = r.report.control;
  return std::sqrt((c.row_px.rms * c.row_px.rms + c.col_px.rms * c.col_px.rms) / 2.0);
}

GcpFitResult fit_rfm_to_gcps(const FitPoints& control, const FitPoints& check,
                             const GcpFitOptions& opt) {
  GcpFitResult result;
  const HeightSpan heights = require_height_span(control);
  require_spread(control);
  const Candidates candidates = candidates_of(opt);
  require_a_supported_candidate(candidates, control.size());

  // 1. Gross errors by the high-breakdown screen, before any variant sees them.
  std::vector<bool> screened(control.size(), false);
  if (opt.outlier_threshold_px > 0.0) {
    const detail::GrossErrorScreen screen =
        detail::screen_gross_errors(control, opt.outlier_threshold_px);
    screened = screen.outlier;
    result.screen_noise_px = screen.noise_px;
    result.screen_threshold_px = screen.threshold_px;
  }

  // 2. The variant by cross-validation on the points the screen kept.
  auto choose = [&](const FitPoints& pts) {
    if (candidates.automatic) {
      result.candidates = cross_validate(pts, candidates, opt);
      return choose_candidate(result.candidates, pts, opt, result.expected_rms_px);
    }
    const std::vector<CandidateScore> one = cross_validate(pts, candidates, opt);
    result.expected_rms_px = one.empty() || !one[0].fitted ? -1.0 : one[0].cv_rms_px;
    return opt.fit;
  };
  FitOptions chosen = choose(kept_points(control, screened));

  // 3. The residual test with the chosen model; when it changes the set, the
  // choice is made again on the new set.
  std::vector<bool> outlier = screened;
  std::vector<double> residual_px(control.size(), 0.0);
  if (opt.outlier_threshold_px > 0.0) {
    outlier = residual_test(control, chosen, opt, screened, residual_px);
    if (outlier != screened) {
      chosen = choose(kept_points(control, outlier));
      outlier = residual_test(control, chosen, opt, outlier, residual_px);
    }
    refuse_if_inseparable(control, outlier, residual_px, opt.outlier_threshold_px, opt);
  }
  FitPoints pts = kept_points(control, outlier);

  result.report = fit_and_evaluate(pts, check, chosen, &result.model);
  if (!result.report.fitted)
    throw result.report.failure->restated(result.report.failure->location(),
                                          "GCPs: " + result.report.failure->message());
  if (!opt.allow_poles) {
    const std::string pole = pole_description(fit_as_written(pts, chosen));
    if (!pole.empty())
      throw Error(ErrorKind::Numerical, ErrorLocation().with_remedy("GcpFitOptions.allow_poles"),
                  "GCPs: the " + variant_text(chosen.order, chosen.denominator) +
                      " model has a pole: " + pole +
                      "; use --order auto --denominator auto, a lower order or a common "
                      "denominator");
  }
  for (std::size_t i = 0; i < control.size(); ++i) {
    if (!outlier[i]) continue;
    double dr = 0.0, dc = 0.0;
    residual(result.model, control[i], dr, dc);
    result.outliers.push_back({control[i].id, dr, dc, screened[i] ? "screen" : "residual"});
  }
  if (!result.outliers.empty())
    result.notes.push_back(
        std::to_string(result.outliers.size()) + " outlier(s) beyond " +
        format_double(opt.outlier_threshold_px) +
        " px of the chosen model removed (high-breakdown screen: noise " +
        format_double(std::round(result.screen_noise_px * 1000) / 1000) + " px, threshold " +
        format_double(std::round(result.screen_threshold_px * 1000) / 1000) + " px)");
  if (candidates.automatic)
    result.notes.push_back(
        "chosen by cross-validation: " + variant_text(chosen.order, chosen.denominator) +
        ", regularization " + to_string(chosen.regularization));
  if (result.expected_rms_px >= 0.0) {
    const double c = control_rms_px(result);
    if (result.expected_rms_px > 3.0 * c && result.expected_rms_px > 0.05)
      result.warnings.push_back(
          "the expected error away from the GCPs (cross-validation RMS " +
          format_double(std::round(result.expected_rms_px * 1000) / 1000) +
          " px) is more than 3x the control RMS (" + format_double(std::round(c * 1000) / 1000) +
          " px): the model follows the GCPs more closely than it holds between them");
  }
  add_height_notes(pts, heights, result);
  result.control = std::move(pts);
  return result;
}

std::string format_gcp_fit_text(const GcpFitResult& r) {
  std::ostringstream os;
  if (!r.candidates.empty()) {
    os << "Cross-validation (held-out RMS per axis, px; * = chosen):\n";
    for (const CandidateScore& c : r.candidates) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s %-18s reg %-6s ", c.chosen ? "*" : " ",
                    variant_text(c.order, c.denominator).c_str(),
                    to_string(c.regularization).c_str());
      os << buf;
      if (!c.fitted)
        os << "-  " << c.error;
      else
        os << format_double(std::round(c.cv_rms_px * 1e4) / 1e4)
           << (c.ineligible.empty() ? "" : "  not eligible: " + c.ineligible);
      os << "\n";
    }
  }
  if (!r.outliers.empty()) {
    os << "Outliers removed (residual chosen model - measured, px):\n";
    for (const GcpOutlier& o : r.outliers) {
      char buf[240];
      std::snprintf(buf, sizeof buf, "  %-20s row %9.3f  col %9.3f  |%.3f|  (%s)\n", o.id.c_str(),
                    o.row_px, o.col_px, o.norm_px(),
                    o.test == "screen" ? "high-breakdown screen" : "residual test");
      os << buf;
    }
  }
  if (r.expected_rms_px >= 0.0) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "Expected error away from the GCPs (cross-validation RMS per axis): %.3f px "
                  "(control RMS %.3f px)\n",
                  r.expected_rms_px, control_rms_px(r));
    os << buf;
  }
  for (const std::string& n : r.notes) os << "Note: " << n << "\n";
  for (const std::string& w : r.warnings) os << "Warning: " << w << "\n";
  return os.str();
}

std::string format_gcp_fit_json(const GcpFitResult& r) {
  nlohmann::json j;
  j["candidates"] = nlohmann::json::array();
  for (const CandidateScore& c : r.candidates) {
    nlohmann::json e = {{"order", c.order},
                        {"denominator", to_string(c.denominator)},
                        {"regularization", to_string(c.regularization)},
                        {"fitted", c.fitted},
                        {"eligible", c.fitted && c.ineligible.empty()},
                        {"chosen", c.chosen}};
    e["cv_rms_px"] = c.fitted ? nlohmann::json(c.cv_rms_px) : nlohmann::json();
    if (!c.fitted) e["error"] = c.error;
    if (!c.ineligible.empty()) e["ineligible"] = c.ineligible;
    j["candidates"].push_back(e);
  }
  j["outliers"] = nlohmann::json::array();
  for (const GcpOutlier& o : r.outliers)
    j["outliers"].push_back({{"id", o.id},
                             {"row_px", o.row_px},
                             {"col_px", o.col_px},
                             {"norm_px", o.norm_px()},
                             {"test", o.test}});
  j["expected_rms_px"] =
      r.expected_rms_px >= 0.0 ? nlohmann::json(r.expected_rms_px) : nlohmann::json();
  j["control_rms_px"] = control_rms_px(r);
  j["screen"] = {{"noise_px", r.screen_noise_px}, {"threshold_px", r.screen_threshold_px}};
  j["notes"] = r.notes;
  j["warnings"] = r.warnings;
  j["control_points"] = r.control.size();
  return j.dump(2);
}

}  // namespace rfm
