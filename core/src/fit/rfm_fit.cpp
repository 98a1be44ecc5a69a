#include "rfm/fit/rfm_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "fit/rational_fit.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/metres_per_degree.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

double FitDiagnostics::max_condition_number() const {
  double c = 0.0;
  for (const FitSystem& s : systems) c = std::max(c, s.condition_number);
  return c;
}
double FitDiagnostics::max_lambda() const {
  double l = 0.0;
  for (const FitSystem& s : systems) l = std::max(l, s.lambda);
  return l;
}
int FitDiagnostics::max_iterations() const {
  int it = 0;
  for (const FitSystem& s : systems) it = std::max(it, s.iterations);
  return it;
}

namespace {

// A system of m points: the terms and both axes' targets and weights.
detail::RationalFitInput sized_input(Eigen::Index m) {
  detail::RationalFitInput in;
  in.terms.resize(m, kTermCount);
  for (int q = 0; q < 2; ++q) {
    in.target[q].resize(m);
    in.weight[q].resize(m);
  }
  return in;
}

// Normalized variables (lon, lat, height) and targets (line, sample) of the
// forward model, weighed in pixels.
detail::RationalFitInput forward_input(const FitPoints& pts, const Normalization& n) {
  const Eigen::Index m = static_cast<Eigen::Index>(pts.size());
  detail::RationalFitInput in = sized_input(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const FitPoint& p = pts[i];
    const Terms t =
        rpc00b_terms(wrapped_longitude_difference(p.lon, n.lon_off) / n.lon_scale,
                     (p.lat - n.lat_off) / n.lat_scale, (p.height - n.height_off) / n.height_scale);
    for (int j = 0; j < kTermCount; ++j) in.terms(i, j) = t[j];
    const double sigma = p.sigma_px > 0.0 ? p.sigma_px : 1.0;
    in.target[0][i] = (p.row - kRpcToGdalPixelShift - n.line_off) / n.line_scale;
    in.target[1][i] = (p.col - kRpcToGdalPixelShift - n.samp_off) / n.samp_scale;
    in.weight[0][i] = std::fabs(n.line_scale) / sigma;
    in.weight[1][i] = std::fabs(n.samp_scale) / sigma;
  }
  in.unit = {std::fabs(n.line_scale), std::fabs(n.samp_scale)};
  in.axis_name = {"line", "sample"};
  return in;
}

// The inverse model's normalized variables (sample, line, height) and
// targets (longitude, latitude), weighed in metres.
detail::RationalFitInput inverse_input(const FitPoints& pts, const Normalization& n) {
  const Eigen::Index m = static_cast<Eigen::Index>(pts.size());
  detail::RationalFitInput in = sized_input(m);
  const MetresPerDegree mpd = metres_per_degree(n.lat_off);
  const double m_per_lon = std::fabs(n.lon_scale) * mpd.east;
  const double m_per_lat = std::fabs(n.lat_scale) * mpd.north;
  for (Eigen::Index i = 0; i < m; ++i) {
    const FitPoint& p = pts[i];
    const Terms t = rpc00b_terms((p.col - kRpcToGdalPixelShift - n.samp_off) / n.samp_scale,
                                 (p.row - kRpcToGdalPixelShift - n.line_off) / n.line_scale,
                                 (p.height - n.height_off) / n.height_scale);
    for (int j = 0; j < kTermCount; ++j) in.terms(i, j) = t[j];
    const double sigma = p.sigma_px > 0.0 ? p.sigma_px : 1.0;
    in.target[0][i] = wrapped_longitude_difference(p.lon, n.lon_off) / n.lon_scale;
    in.target[1][i] = (p.lat - n.lat_off) / n.lat_scale;
    in.weight[0][i] = m_per_lon / sigma;
    in.weight[1][i] = m_per_lat / sigma;
  }
  in.unit = {m_per_lon, m_per_lat};
  in.axis_name = {"lon", "lat"};
  return in;
}

std::string variant_name(int order, Denominator d) {
  return "order " + std::to_string(order) + " " + to_string(d);
}

// Sets the active terms, checks the count of points and fills the
// diagnostics that do not depend on the solution.
void prepare(detail::RationalFitInput& in, std::size_t points, const FitOptions& opt,
             const char* height_name, FitDiagnostics& diag) {
  if (opt.order < 1 || opt.order > 3)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("FitOptions.order"),
                "expected 1, 2 or 3, found " + std::to_string(opt.order));
  if (opt.regularization.mode == Regularization::Mode::Fixed &&
      !(opt.regularization.lambda >= 0.0 && std::isfinite(opt.regularization.lambda)))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("FitOptions.regularization"),
                "lambda must be a finite number >= 0");
  diag.order = opt.order;
  diag.denominator = opt.denominator;
  diag.regularization = opt.regularization;
  diag.requirements = fit_requirements(opt.order, opt.denominator);
  diag.points = points;

  auto active_for = [&](int order, std::array<int, 3>& distinct) {
    return detail::determinable_terms(in.terms, order, distinct);
  };
  std::array<int, 3> distinct{};
  in.active = active_for(opt.order, distinct);
  diag.height_layers = distinct[2];
  int active = 0;
  for (int j = 0; j < kTermCount; ++j) {
    if (in.active[j]) {
      ++active;
    } else if (kTermDegree[j] <= opt.order) {
      diag.dropped_terms.push_back(term_name(j));
    }
  }
  const FitRequirements need = fit_requirements_for_terms(active, opt.denominator);
  if (static_cast<long long>(points) < need.minimum_points) {
    // The nearest variant these points can fit: the shared denominator
    // first (fewer unknowns, same order), then one order lower, then none.
    std::vector<std::pair<int, Denominator>> candidates;
    if (opt.denominator == Denominator::Separate)
      candidates.emplace_back(opt.order, Denominator::Common);
    for (int order = opt.order - 1; order >= 1; --order) {
      candidates.emplace_back(order, opt.denominator);
      if (opt.denominator == Denominator::Separate)
        candidates.emplace_back(order, Denominator::Common);
    }
    if (opt.denominator != Denominator::None) candidates.emplace_back(opt.order, Denominator::None);
    // Named as option fields and values; front ends say them in their terms.
    ErrorSuggestion suggestion;
    for (const auto& [order, d] : candidates) {
      std::array<int, 3> dd{};
      const std::array<bool, kTermCount> act = active_for(order, dd);
      const int k = static_cast<int>(std::count(act.begin(), act.end(), true));
      if (static_cast<long long>(points) < fit_requirements_for_terms(k, d).minimum_points)
        continue;
      ErrorSuggestion::Settings alt;
      if (order != opt.order) alt.emplace_back("FitOptions.order", std::to_string(order));
      if (d != opt.denominator) alt.emplace_back("FitOptions.denominator", to_string(d));
      suggestion.alternatives.push_back(alt);
      break;
    }
    suggestion.otherwise = suggestion.alternatives.empty() ? "more points" : "add points";
    std::string msg = variant_name(opt.order, opt.denominator) +
                      " needs >= " + std::to_string(need.minimum_points) + " control points (" +
                      std::to_string(need.unknowns) + " unknowns";
    msg += diag.dropped_terms.empty() ? ", Table 1" : ", after dropping undeterminable terms";
    msg += "), got " + std::to_string(points);
    throw Error(ErrorKind::InvalidContent, {}, "control points: " + msg, suggestion);
  }
  if (!diag.dropped_terms.empty()) {
    std::string list;
    for (const std::string& t : diag.dropped_terms) list += (list.empty() ? "" : ", ") + t;
    std::string why;
    if (distinct[2] < 4)
      why = "the points lie on " + std::to_string(distinct[2]) + " " + height_name + " layer" +
            (distinct[2] == 1 ? "" : "s");
    else
      why = "a variable takes too few distinct values";
    diag.warnings.push_back("terms " + list + " cannot be determined (" + why +
                            ") and were dropped (set to 0)");
  }
}

}  // namespace

namespace {
// The steps both forms share (eq. 10-13): the normalization of the points,
// the system `make_input` builds in it, its solution, the diagnostics.
template <class MakeInput>
detail::RationalFitOutput solve_rational(const FitPoints& control, const FitOptions& options,
                                         MakeInput make_input, Normalization& norm,
                                         FitDiagnostics& d) {
  norm = normalization_from_points(control, options.rpc00b_normalization);
  detail::RationalFitInput in = make_input(control, norm);
  prepare(in, control.size(), options, "height", d);
  detail::RationalFitOutput out = detail::fit_rational(in, options);
  d.systems = out.systems;
  d.min_denominator = out.min_denominator;
  d.warnings.insert(d.warnings.end(), out.warnings.begin(), out.warnings.end());
  return out;
}
}  // namespace

FitResult fit_rfm(const FitPoints& control, const FitOptions& options) {
  FitResult result;
  RfmModel& m = result.model;
  const detail::RationalFitOutput out =
      solve_rational(control, options, forward_input, m.norm, result.diagnostics);
  m.line_num = out.num[0];
  m.line_den = out.den[0];
  m.samp_num = out.num[1];
  m.samp_den = out.den[1];
  return result;
}

InverseFitResult fit_inverse_rfm(const FitPoints& control, const FitOptions& options) {
  InverseFitResult result;
  const detail::RationalFitOutput out =
      solve_rational(control, options, inverse_input, result.norm, result.diagnostics);
  result.inverse.lon_num = out.num[0];
  result.inverse.lon_den = out.den[0];
  result.inverse.lat_num = out.num[1];
  result.inverse.lat_den = out.den[1];
  return result;
}

}  // namespace rfm
