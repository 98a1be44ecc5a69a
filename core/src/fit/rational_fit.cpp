#include "fit/rational_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fit/regularized_least_squares.hpp"

namespace rfm::detail {

namespace {

int count_distinct(const Eigen::VectorXd& v, int cap) {
  std::vector<double> seen;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    bool found = false;
    for (double s : seen)
      if (std::fabs(s - v[i]) <= 1e-9 * (1.0 + std::fabs(s))) found = true;
    if (!found) {
      seen.push_back(v[i]);
      if (static_cast<int>(seen.size()) >= cap) break;
    }
  }
  return static_cast<int>(seen.size());
}

// Below this (1 at the domain centre) a denominator magnifies errors 20x.
constexpr double kNearZero = 0.05;

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

// One least-squares system: the numerators of `axes` (one axis, or both when
// they share the denominator) and, when rational, their denominator.
class System {
 public:
  System(const RationalFitInput& in, std::vector<int> axes, bool rational)
      : in_(in), axes_(std::move(axes)), rational_(rational) {
    for (int j = 0; j < kTermCount; ++j) {
      if (!in.active[j]) continue;
      num_terms_.push_back(j);
      if (j != 0 && rational_) den_terms_.push_back(j);
    }
    n_ = in.terms.rows();
    const Eigen::Index k = static_cast<Eigen::Index>(num_terms_.size());
    cols_ =
        k * static_cast<Eigen::Index>(axes_.size()) + static_cast<Eigen::Index>(den_terms_.size());
    den_ = Eigen::VectorXd::Ones(n_);
    for (std::size_t q = 0; q < axes_.size(); ++q) model_.push_back(Eigen::VectorXd::Zero(n_));
  }

  Eigen::Index unknowns() const { return cols_; }
  Eigen::Index equations() const { return n_ * static_cast<Eigen::Index>(axes_.size()); }

  // The paper's reweighting (eq. 12-13): solve the error equations
  // linearized with the previous denominator B and weights W = 1/B^2, until
  // the predictions stop changing.
  FitSystem solve(const FitOptions& opt, std::vector<std::string>& warnings) {
    FitSystem fs;
    fs.name = in_.axis_name[axes_[0]];
    if (axes_.size() == 2) fs.name += "+" + in_.axis_name[axes_[1]];
    fs.unknowns = static_cast<int>(cols_);
    fs.equations = static_cast<int>(equations());
    fs.converged = false;
    const int max_it = rational_ ? std::max(1, opt.max_iterations) : 1;
    // Noisy points can make the reweighting oscillate: then the iterate with
    // the smallest true residual (and a positive denominator) is kept.
    Eigen::VectorXd best_x;
    FitSystem best_fs;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int it = 0; it < max_it; ++it) {
      const LeastSquaresSolution s = solve_least_squares(design(false), opt.regularization);
      fs.rank = s.rank;
      fs.condition_number = s.condition_number;
      fs.lambda = s.lambda;
      fs.iterations = it + 1;
      const double change = update(s.x);
      const double cost = true_cost();
      if (cost < best_cost && (den_.array() > 0.0).all()) {
        best_cost = cost;
        best_x = x_;
        best_fs = fs;
      }
      // Converged when the predictions stop moving, to round-off of their
      // magnitude.
      if (!rational_ || change < std::max(1e-10, 1e-12 * max_prediction())) {
        fs.converged = true;
        break;
      }
    }
    if (!fs.converged) {
      if (best_x.size()) {
        update(best_x);
        const int iterations = fs.iterations;
        fs = best_fs;
        fs.iterations = iterations;
        fs.converged = false;
      }
      warnings.push_back(fs.name + ": the reweighting did not converge in " +
                         std::to_string(max_it) +
                         " iterations (noisy points, or points that leave a combination of terms "
                         "undetermined); the iterate with the smallest residual was kept");
    }
    if (fs.rank < fs.unknowns)
      warnings.push_back(
          fs.name + ": the design is rank deficient (rank " + std::to_string(fs.rank) + " of " +
          std::to_string(fs.unknowns) + "); " +
          (fs.lambda > 0.0
               ? "the regularization (lambda " + format_number(fs.lambda) +
                     ") fixes the undetermined combinations"
               : std::string("the minimum-norm solution was taken: use a lower "
                             "order, a common denominator or automatic regularization")));
    // Gauss-Newton on the true residuals y - N/D (the reweighting's fixed
    // point is not the least-squares minimum in general). Only without
    // regularization: the regularized objective is defined by the last
    // reweighting step.
    if (rational_ && opt.regularization.mode == Regularization::Mode::None) {
      double cost = true_cost();
      for (int k = 0; k < opt.max_refinements; ++k) {
        const Eigen::VectorXd saved_x = x_;
        const kernels::RationalDesign gn = design(true);
        // The Gauss-Newton design has the rank the reweighting found: at
        // full rank R^-1 Q^T b, without the SVD.
        if (fs.rank == fs.unknowns)
          update(solve_full_rank_least_squares(gn));
        else
          update(solve_least_squares(gn, opt.regularization).x);
        const double new_cost = true_cost();
        if (!(new_cost <= cost) || (den_.array() <= 0.0).any()) {
          update(saved_x);
          break;
        }
        ++fs.refinements;
        const bool done = cost - new_cost <= 1e-12 * cost;
        cost = new_cost;
        if (done) break;
      }
    }
    if (rational_ && (den_.array() <= 0.0).any())
      warnings.push_back(fs.name + ": the denominator is <= 0 at some control points");
    return fs;
  }

  void coefficients(std::array<Coefficients, 2>& num, std::array<Coefficients, 2>& den) const {
    const std::size_t k = num_terms_.size();
    for (std::size_t q = 0; q < axes_.size(); ++q) {
      Coefficients& c = num[axes_[q]];
      c.fill(0.0);
      for (std::size_t j = 0; j < k; ++j) c[num_terms_[j]] = x_[q * k + j];
      Coefficients& d = den[axes_[q]];
      d.fill(0.0);
      d[0] = 1.0;
      for (std::size_t j = 0; j < den_terms_.size(); ++j)
        d[den_terms_[j]] = x_[axes_.size() * k + j];
    }
  }

 private:
  // Rows of the error equations, weighted by w / B with B the denominator of
  // the previous solution. Reweighting (eq. 10-13): v = (N - y (D - 1)) / B -
  // y / B, linear in the numerator and denominator coefficients (the
  // denominator's constant term is 1). Gauss-Newton: the Jacobian of N / D at
  // the current model r0 = N0 / B (the same rows with r0 in place of y) and
  // the target y - r0 + r0 / B. Only the per-point factors are computed: the
  // solver builds the rows from them and the terms block by block.
  kernels::RationalDesign design(bool gauss_newton) {
    kernels::RationalDesign d;
    d.points = n_;
    d.axes = static_cast<int>(axes_.size());
    d.terms = in_.terms.data();
    d.num_terms = num_terms_.data();
    d.num_count = static_cast<int>(num_terms_.size());
    d.den_terms = den_terms_.data();
    d.den_count = static_cast<int>(den_terms_.size());
    for (std::size_t q = 0; q < axes_.size(); ++q) {
      const int ax = axes_[q];
      const Eigen::VectorXd& y = in_.target[ax];
      const Eigen::VectorXd& w = in_.weight[ax];
      const Eigen::VectorXd& yd = gauss_newton ? model_[q] : y;
      wd_[q] = w.cwiseQuotient(den_);
      wyd_[q] = -wd_[q].cwiseProduct(yd);
      if (gauss_newton)
        rhs_[q] = w.cwiseProduct(y - model_[q] + model_[q].cwiseQuotient(den_));
      else
        rhs_[q] = wd_[q].cwiseProduct(y);
      d.row_weight[q] = wd_[q].data();
      d.den_weight[q] = wyd_[q].data();
      d.rhs[q] = rhs_[q].data();
    }
    return d;
  }

  // Takes new unknowns; returns the largest change of a prediction (in
  // pixels or metres).
  double update(const Eigen::VectorXd& x) {
    x_ = x;
    const Eigen::Index k = static_cast<Eigen::Index>(num_terms_.size());
    const Eigen::Index na = static_cast<Eigen::Index>(axes_.size());
    // Block by block of points, so that the terms are read from memory once
    // (the sums run in the same order as column by column).
    constexpr Eigen::Index kBlock = 1024;
    double change = 0.0;
    Eigen::VectorXd num(kBlock), m(kBlock);
    for (Eigen::Index i0 = 0; i0 < n_; i0 += kBlock) {
      const Eigen::Index b = std::min(kBlock, n_ - i0);
      auto den = den_.segment(i0, b);
      den.setOnes();
      for (std::size_t j = 0; j < den_terms_.size(); ++j)
        den +=
            x_[na * k + static_cast<Eigen::Index>(j)] * in_.terms.col(den_terms_[j]).segment(i0, b);
      for (Eigen::Index q = 0; q < na; ++q) {
        auto nb = num.head(b);
        auto mb = m.head(b);
        nb.setZero();
        for (Eigen::Index j = 0; j < k; ++j)
          nb += x_[q * k + j] * in_.terms.col(num_terms_[j]).segment(i0, b);
        mb = nb.cwiseQuotient(den);
        auto model = model_[q].segment(i0, b);
        const double c = (mb - model).cwiseAbs().maxCoeff() * in_.unit[axes_[q]];
        change = std::max(change, std::isfinite(c) ? c : 1e300);
        model = mb;
      }
    }
    return change;
  }

  double max_prediction() const {
    double m = 0.0;
    for (std::size_t q = 0; q < axes_.size(); ++q)
      m = std::max(m, model_[q].cwiseAbs().maxCoeff() * in_.unit[axes_[q]]);
    return m;
  }

  double true_cost() const {
    double c = 0.0;
    for (std::size_t q = 0; q < axes_.size(); ++q)
      c += (in_.weight[axes_[q]].cwiseProduct(in_.target[axes_[q]] - model_[q])).squaredNorm();
    return c;
  }

  const RationalFitInput& in_;
  std::vector<int> axes_;
  bool rational_;
  std::vector<int> num_terms_, den_terms_;
  Eigen::Index n_ = 0, cols_ = 0;
  Eigen::VectorXd x_, den_;
  // Per axis and point: w / B, -w y / B and the right-hand side of the rows.
  std::array<Eigen::VectorXd, 2> wd_, wyd_, rhs_;
  std::vector<Eigen::VectorXd> model_;
};

// The smallest denominator on a grid over the normalized cube (the
// constant term is 1 at the centre, so <= 0 is a sign change).
double min_on_grid(const Coefficients& den, int edge) {
  edge = std::max(edge, 2);
  std::vector<double> x(static_cast<std::size_t>(edge)), pw(4 * x.size());
  for (int a = 0; a < edge; ++a) {
    x[a] = -1.0 + 2.0 * a / (edge - 1);
    pw[4 * a] = 1.0;
    for (int e = 1; e < 4; ++e) pw[4 * a + e] = pw[4 * a + e - 1] * x[a];
  }
  double lowest = 1.0;
  // Along each (l, p) line the denominator is a cubic in h: its four
  // coefficients once, then Horner at every height.
  for (int a = 0; a < edge; ++a)
    for (int b = 0; b < edge; ++b) {
      double c[4] = {0.0, 0.0, 0.0, 0.0};
      for (int j = 0; j < kTermCount; ++j) {
        const TermExponents e = kTermExponents[j];
        c[e.h] += den[j] * pw[4 * a + e.l] * pw[4 * b + e.p];
      }
      for (int k = 0; k < edge; ++k) {
        const double h = x[k];
        lowest = std::min(lowest, ((c[3] * h + c[2]) * h + c[1]) * h + c[0]);
      }
    }
  return lowest;
}

}  // namespace

std::array<bool, kTermCount> determinable_terms(const Eigen::MatrixXd& terms, int order,
                                                std::array<int, 3>& distinct) {
  for (int v = 0; v < 3; ++v) distinct[v] = count_distinct(terms.col(1 + v), 4);
  std::array<bool, kTermCount> active{};
  for (int j = 0; j < kTermCount; ++j) {
    const TermExponents e = kTermExponents[j];
    active[j] =
        kTermDegree[j] <= order && e.l < distinct[0] && e.p < distinct[1] && e.h < distinct[2];
  }
  return active;
}

namespace {

RationalFitOutput fit_with(const RationalFitInput& in, const FitOptions& opt) {
  RationalFitOutput out;
  const bool rational = opt.denominator != Denominator::None;
  std::vector<std::vector<int>> groups;
  if (opt.denominator == Denominator::Common)
    groups = {{0, 1}};
  else
    groups = {{0}, {1}};
  for (const std::vector<int>& g : groups) {
    System sys(in, g, rational);
    out.systems.push_back(sys.solve(opt, out.warnings));
    sys.coefficients(out.num, out.den);
  }
  if (rational) {
    const int nden = opt.denominator == Denominator::Common ? 1 : 2;
    for (int q = 0; q < nden; ++q) {
      out.grid_minimum[q] = min_on_grid(out.den[q], opt.denominator_check_grid);
      out.min_denominator = std::min(out.min_denominator, out.grid_minimum[q]);
    }
  }
  return out;
}

void warn_about_denominators(const RationalFitInput& in, const FitOptions& opt,
                             RationalFitOutput& out) {
  if (opt.denominator == Denominator::None) return;
  const int nden = opt.denominator == Denominator::Common ? 1 : 2;
  for (int q = 0; q < nden; ++q) {
    const double lowest = out.grid_minimum[q];
    const std::string who =
        opt.denominator == Denominator::Common ? "the common" : "the " + in.axis_name[q];
    if (lowest <= 0.0)
      out.warnings.push_back(who + " denominator changes sign inside the domain (minimum " +
                             format_number(lowest) +
                             " on the check grid, 1 at the centre): the model has a pole "
                             "there; use a common denominator, a lower order or "
                             "automatic regularization");
    else if (lowest < kNearZero)
      out.warnings.push_back(who + " denominator comes near zero inside the domain (minimum " +
                             format_number(lowest) + ", 1 at the centre)");
  }
}

}  // namespace

RationalFitOutput fit_rational(const RationalFitInput& in, const FitOptions& opt) {
  RationalFitOutput out = fit_with(in, opt);
  // Points that a lower-degree rational function fits exactly (a frame
  // camera is nearly projective) leave a common factor of numerator and
  // denominator undetermined: its zeros put cancelling poles inside the
  // domain. With --regularization auto, lambda is then raised (decades above
  // the GCV choice) until the denominators keep away from zero and the
  // reweighting settles: an iterate kept from a reweighting that did not
  // settle follows the points closely but is a matter of round-off between
  // them (the same points gave a check RMS of 0.3 px or 2.8 px by the SIMD
  // level of the kernels).
  if (opt.regularization.mode == Regularization::Mode::Auto && out.min_denominator <= 0.0) {
    double start = 0.0;
    for (const FitSystem& s : out.systems) start = std::max(start, s.lambda);
    const double gcv_lambda = start;
    start = std::max(start * 10.0, 1e-14);
    const auto settled = [](const RationalFitOutput& o) {
      return std::all_of(o.systems.begin(), o.systems.end(),
                         [](const FitSystem& s) { return s.converged; });
    };
    // Safe denominators first, then a settled reweighting, then the larger
    // denominator minimum.
    const auto better = [&](const RationalFitOutput& a, const RationalFitOutput& b) {
      const bool sa = a.min_denominator >= kNearZero, sb = b.min_denominator >= kNearZero;
      if (sa != sb) return sa;
      if (settled(a) != settled(b)) return settled(a);
      return a.min_denominator > b.min_denominator;
    };
    RationalFitOutput best = out;
    bool found = false;
    for (double lambda = start; lambda <= 0.1 && !found; lambda *= 10.0) {
      FitOptions o = opt;
      o.regularization = Regularization::fixed(lambda);
      RationalFitOutput trial = fit_with(in, o);
      found = trial.min_denominator >= kNearZero && settled(trial);
      if (better(trial, best)) best = std::move(trial);
    }
    out = best;
    double used = 0.0;
    for (const FitSystem& s : out.systems) used = std::max(used, s.lambda);
    out.warnings.push_back("lambda raised from " + format_number(gcv_lambda) + " (GCV) to " +
                           format_number(used) +
                           " to keep the denominators away from zero inside the domain (the "
                           "points leave a common factor of numerator and denominator "
                           "undetermined)");
  }
  warn_about_denominators(in, opt, out);
  return out;
}

}  // namespace rfm::detail
