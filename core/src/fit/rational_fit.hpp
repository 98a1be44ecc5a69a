// The variant-independent core of the RFM fit: two ratios of polynomials in
// three normalized variables, fitted to two normalized targets (image line
// and sample for the forward model, longitude and latitude for the inverse
// one). Gong & Zhang (2003) eq. 10-13 with the refinements listed in
// rfm_fit.hpp. Internal header.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "rfm/fit/rfm_fit.hpp"

namespace rfm::detail {

struct RationalFitInput {
  Eigen::MatrixXd terms;                  ///< n x 20 RPC00B terms of the normalized variables
  std::array<Eigen::VectorXd, 2> target;  ///< normalized targets of the two axes
  std::array<Eigen::VectorXd, 2> weight;  ///< per point: residual unit / (normalized unit * sigma)
  std::array<double, 2> unit{1.0, 1.0};   ///< normalized unit -> pixels (or metres), for tolerances
  std::array<std::string, 2> axis_name;   ///< "line", "sample" / "lon", "lat"
  std::array<bool, kTermCount> active{};  ///< terms to fit (the others stay 0)
};

struct RationalFitOutput {
  std::array<Coefficients, 2> num{}, den{};
  std::vector<FitSystem> systems;
  std::vector<std::string> warnings;
  double min_denominator = 1.0;
  std::array<double, 2> grid_minimum{1.0, 1.0};  ///< of each denominator on the check grid
};

RationalFitOutput fit_rational(const RationalFitInput& input, const FitOptions& options);

/// Terms a set of normalized variables can determine: a variable that takes
/// only c distinct values cannot carry exponents >= c (one height layer: no
/// H term; two layers: no H^2, H^3 ...). `distinct` receives the counts
/// (capped at 4).
std::array<bool, kTermCount> determinable_terms(const Eigen::MatrixXd& terms, int order,
                                                std::array<int, 3>& distinct);

}  // namespace rfm::detail
