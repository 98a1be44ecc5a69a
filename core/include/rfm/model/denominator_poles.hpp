// Whether an RFM has a pole inside its validity domain: a line or sample
// denominator (eq. 1) that changes sign, or comes within a small margin of
// zero, somewhere on a dense 3D grid over the domain. A model with a pole
// maps ground points near it to arbitrary image positions, so rfm writes
// none (unless the user allows it).
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct DenominatorCheck {
  /// Smallest value of each denominator on the grid divided by its value at
  /// the domain centre (1 for the RPC00B convention): <= 0 is a sign change.
  double line_min_ratio = 1.0, samp_min_ratio = 1.0;
  double min_ratio() const {
    return line_min_ratio < samp_min_ratio ? line_min_ratio : samp_min_ratio;
  }
  bool has_pole(double margin) const { return !(min_ratio() > margin); }
};

/// The margin below which a denominator counts as reaching zero: 5% of its
/// value at the centre.
constexpr double kDenominatorMargin = 0.05;

/// The denominators on an edge^3 grid over the ground domain
/// (ground_domain(), normalized by the model's offsets and scales).
DenominatorCheck check_denominators(const RfmModel& model, int edge = 21);

/// "" when the model has no pole in its domain, else why (which denominator,
/// its smallest value relative to the centre).
std::string pole_description(const RfmModel& model, int edge = 21,
                             double margin = kDenominatorMargin);

/// Throws rfm::Error (numerical, at `output`, remedy "allow_poles") when the
/// model has a pole in its domain: the guard of every model rfm writes.
void require_no_pole(const RfmModel& model, const std::string& output);

}  // namespace rfm
