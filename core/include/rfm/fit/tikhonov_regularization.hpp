// The choice of Tikhonov regularization for the RFM fit: none, a lambda
// chosen by generalized cross-validation, or a fixed lambda. lambda acts on
// the column-scaled unknowns (unit-norm design columns), so a value means the
// same damping whatever the number of points or the normalization.
#pragma once

#include <string>

namespace rfm {

/// Tikhonov regularization of the column-scaled unknowns.
struct Regularization {
  enum class Mode { None, Auto, Fixed };
  Mode mode = Mode::None;
  double lambda = 0.0;  ///< for Fixed: relative to unit-norm design columns

  static Regularization none() { return {}; }
  static Regularization automatic() { return {Mode::Auto, 0.0}; }
  static Regularization fixed(double lambda) { return {Mode::Fixed, lambda}; }
};

/// Parses "none", "auto" or a number >= 0; throws rfm::Error otherwise.
Regularization regularization_from_string(const std::string& text);
/// "none", "auto" or the value.
std::string to_string(const Regularization& r);

}  // namespace rfm
