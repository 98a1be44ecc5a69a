#include "rfm/fit/fit_requirements.hpp"

namespace rfm {

FitRequirements fit_requirements(int order, Denominator denominator) {
  return fit_requirements_for_terms(term_count_for_order(order), denominator);
}

FitRequirements fit_requirements_for_terms(int terms, Denominator denominator) {
  const int k = terms;
  switch (denominator) {
    case Denominator::Separate:
      return {2 * (2 * k - 1), 2 * k - 1};
    case Denominator::Common:
      return {3 * k - 1, (3 * k - 1 + 1) / 2};
    case Denominator::None:
      return {2 * k, k};
  }
  return {};
}

std::string term_name(int term) {
  static const char* const kNames[kTermCount] = {
      "1",   "L",   "P",    "H",    "LP",   "LH",  "PH",   "L^2",  "P^2",  "H^2",
      "PLH", "L^3", "LP^2", "LH^2", "L^2P", "P^3", "PH^2", "L^2H", "P^2H", "H^3"};
  return term >= 0 && term < kTermCount ? kNames[term] : "?";
}

}  // namespace rfm
