// What a variant of the RFM needs: its unknowns and the minimum number of
// control points (Gong & Zhang 2003, Table 1), and the names of the terms.
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Unknowns and minimum number of control points of a variant (Table 1 of
/// the paper, extended to order 1 and to "none"): order 3 separate 78/39,
/// common 59/30, none 40/20; order 2 separate 38/19, common 29/15, none 20/10;
/// order 1 separate 14/7, common 11/6, none 8/4.
struct FitRequirements {
  int unknowns = 0;
  int minimum_points = 0;
};
FitRequirements fit_requirements(int order, Denominator denominator);

/// The same for polynomials of `terms` terms each (fewer than the order's
/// when some terms are dropped).
FitRequirements fit_requirements_for_terms(int terms, Denominator denominator);

/// Name of an RPC00B term: "1", "L", "P", "H", "LP", ..., "L^2", ..., "H^3".
std::string term_name(int term);

}  // namespace rfm
