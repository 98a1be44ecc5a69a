// Terrain-dependent fit (gcp_fit.hpp): cross-validated choice of the
// variant, iterative outlier test, checks of the height geometry.
#include "rfm/fit/gcp_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fit/outlier_rejection.hpp"
#include "rfm/fit/fit_requirements.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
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
      c.automatic ? std::vector<Regularization>{Regularization::none(), Regularization::automatic()}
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
                    : p.size() <= 40 ? static_cast<int>(p.size())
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

// The simplest candidate within 2% of the best score: fewer unknowns and no
// regularization win ties, as the paper advises a lower order. Returns
// `base` with the chosen variant and regularization.
FitOptions choose_candidate(const std::vector<CandidateScore>& scores, std::size_t points,
                            FitOptions base) {
  const CandidateScore* best = nullptr;
  for (const CandidateScore& s : scores)
    if (s.fitted && (!best || s.cv_rms_px < best->cv_rms_px)) best = &s;
  if (!best) {
    std::string why;
    for (const CandidateScore& s : scores)
      why += "\n  " + variant_text(s.order, s.denominator) + ": " + s.error;
    throw Error(ErrorKind::Numerical, {},
                "GCPs: no candidate variant could be cross-validated with " +
                    std::to_string(points) +
                    " points; these points support: " + supported_variants(points) + why);
  }
  const CandidateScore* pick = best;
  for (const CandidateScore& s : scores) {
    if (!s.fitted || s.cv_rms_px > 1.02 * best->cv_rms_px) continue;
    const bool simpler =
        unknowns(s) < unknowns(*pick) ||
        (unknowns(s) == unknowns(*pick) && s.regularization.mode == Regularization::Mode::None &&
         pick->regularization.mode != Regularization::Mode::None);
    if (simpler) pick = &s;
  }
  base.order = pick->order;
  base.denominator = pick->denominator;
  base.regularization = pick->regularization;
  return base;
}

// The iterative residual test (outlier_rejection.hpp) with the chosen
// variant: returns the inliers; the outliers and a note go to `result`.
FitPoints remove_outliers(const FitPoints& pts, const FitOptions& chosen, const GcpFitOptions& opt,
                          GcpFitResult& result) {
  if (opt.outlier_threshold_px <= 0.0) return pts;
  OutlierTestOptions test;
  test.threshold_px = opt.outlier_threshold_px;
  test.max_outliers =
      static_cast<std::size_t>(opt.max_outlier_fraction * static_cast<double>(pts.size()));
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
      [&](std::size_t i, double& dr, double& dc) { residual(last, pts[i], dr, dc); });
  FitPoints inliers;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!outlier[i]) {
      inliers.push_back(pts[i]);
      continue;
    }
    double dr = 0.0, dc = 0.0;
    residual(last, pts[i], dr, dc);
    result.outliers.push_back({pts[i].id, dr, dc});
  }
  if (!result.outliers.empty())
    result.notes.push_back(std::to_string(result.outliers.size()) + " outlier(s) beyond " +
                           format_double(opt.outlier_threshold_px) + " px removed");
  return inliers;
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

GcpFitResult fit_rfm_to_gcps(const FitPoints& control, const FitPoints& check,
                             const GcpFitOptions& opt) {
  GcpFitResult result;
  const HeightSpan heights = require_height_span(control);
  const Candidates candidates = candidates_of(opt);
  require_a_supported_candidate(candidates, control.size());
  FitOptions chosen = opt.fit;
  if (candidates.automatic) {
    result.candidates = cross_validate(control, candidates, opt);
    chosen = choose_candidate(result.candidates, control.size(), opt.fit);
  }
  FitPoints pts = remove_outliers(control, chosen, opt, result);
  if (!result.outliers.empty() && candidates.automatic) {
    result.candidates = cross_validate(pts, candidates, opt);
    chosen = choose_candidate(result.candidates, pts.size(), opt.fit);
  }

  result.report = fit_and_evaluate(pts, check, chosen, &result.model);
  if (!result.report.fitted)
    throw result.report.failure->restated(result.report.failure->location(),
                                          "GCPs: " + result.report.failure->message());
  if (candidates.automatic)
    result.notes.push_back(
        "chosen by cross-validation: " + variant_text(chosen.order, chosen.denominator) +
        ", regularization " + to_string(chosen.regularization));
  add_height_notes(pts, heights, result);
  result.control = std::move(pts);
  return result;
}

std::string format_gcp_fit_text(const GcpFitResult& r) {
  std::ostringstream os;
  if (!r.candidates.empty()) {
    os << "Cross-validation (held-out RMS per axis, px):\n";
    for (const CandidateScore& c : r.candidates) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "  %-18s reg %-6s ",
                    variant_text(c.order, c.denominator).c_str(),
                    to_string(c.regularization).c_str());
      os << buf << (c.fitted ? format_double(std::round(c.cv_rms_px * 1e4) / 1e4) : "-  " + c.error)
         << "\n";
    }
  }
  if (!r.outliers.empty()) {
    os << "Outliers removed (residual model - measured, px):\n";
    for (const GcpOutlier& o : r.outliers) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "  %-20s row %9.3f  col %9.3f  |%.3f|\n", o.id.c_str(),
                    o.row_px, o.col_px, o.norm_px());
      os << buf;
    }
  }
  for (const std::string& n : r.notes) os << "Note: " << n << "\n";
  return os.str();
}

std::string format_gcp_fit_json(const GcpFitResult& r) {
  nlohmann::json j;
  j["candidates"] = nlohmann::json::array();
  for (const CandidateScore& c : r.candidates) {
    nlohmann::json e = {{"order", c.order},
                        {"denominator", to_string(c.denominator)},
                        {"regularization", to_string(c.regularization)},
                        {"fitted", c.fitted}};
    e["cv_rms_px"] = c.fitted ? nlohmann::json(c.cv_rms_px) : nlohmann::json();
    if (!c.fitted) e["error"] = c.error;
    j["candidates"].push_back(e);
  }
  j["outliers"] = nlohmann::json::array();
  for (const GcpOutlier& o : r.outliers)
    j["outliers"].push_back({{"id", o.id}, {"row_px", o.row_px}, {"col_px", o.col_px}});
  j["notes"] = r.notes;
  j["control_points"] = r.control.size();
  return j.dump(2);
}

}  // namespace rfm
