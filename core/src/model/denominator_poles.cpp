#include "rfm/model/denominator_poles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rfm/model/polynomial_terms.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

DenominatorCheck check_denominators(const RfmModel& m, int edge) {
  edge = std::max(edge, 2);
  const GroundBox b = m.ground_domain();
  const Normalization& n = m.norm;
  const Terms centre =
      rpc00b_terms((0.5 * (b.min_lon + b.max_lon) - n.lon_off) / n.lon_scale,
                   (0.5 * (b.min_lat + b.max_lat) - n.lat_off) / n.lat_scale,
                   (0.5 * (b.min_height + b.max_height) - n.height_off) / n.height_scale);
  const double lc = dot_terms(m.line_den, centre), sc = dot_terms(m.samp_den, centre);
  DenominatorCheck out;
  if (!(lc != 0.0) || !std::isfinite(lc)) out.line_min_ratio = 0.0;
  if (!(sc != 0.0) || !std::isfinite(sc)) out.samp_min_ratio = 0.0;
  if (out.min_ratio() <= 0.0) return out;
  for (int a = 0; a < edge; ++a)
    for (int c = 0; c < edge; ++c)
      for (int k = 0; k < edge; ++k) {
        const double lon = b.min_lon + (b.max_lon - b.min_lon) * a / (edge - 1);
        const double lat = b.min_lat + (b.max_lat - b.min_lat) * c / (edge - 1);
        const double h = b.min_height + (b.max_height - b.min_height) * k / (edge - 1);
        const Terms t =
            rpc00b_terms((lon - n.lon_off) / n.lon_scale, (lat - n.lat_off) / n.lat_scale,
                         (h - n.height_off) / n.height_scale);
        const double lr = dot_terms(m.line_den, t) / lc, sr = dot_terms(m.samp_den, t) / sc;
        out.line_min_ratio = std::min(out.line_min_ratio, std::isfinite(lr) ? lr : 0.0);
        out.samp_min_ratio = std::min(out.samp_min_ratio, std::isfinite(sr) ? sr : 0.0);
      }
  return out;
}

std::string pole_description(const RfmModel& model, int edge, double margin) {
  const DenominatorCheck c = check_denominators(model, edge);
  std::string out;
  auto one = [&](const char* who, double ratio) {
    if (ratio > margin) return;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "the %s denominator %s inside the validity domain (smallest value %.3g of its "
                  "value at the centre on a %d^3 grid)",
                  who, ratio <= 0.0 ? "changes sign" : "comes near zero", ratio, edge);
    out += (out.empty() ? "" : "; ") + std::string(buf);
  };
  one("line", c.line_min_ratio);
  one("sample", c.samp_min_ratio);
  return out;
}

void require_no_pole(const RfmModel& model, const std::string& output) {
  const std::string pole = pole_description(model);
  if (pole.empty()) return;
  throw Error(ErrorKind::Numerical, ErrorLocation(output).with_remedy("allow_poles"),
              "refusing to write a model with a pole: " + pole +
                  "; ground points near it map to arbitrary image positions");
}

}  // namespace rfm
