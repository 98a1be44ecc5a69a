#include "rfm/fit/fit_report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/metres_per_degree.hpp"

namespace rfm {

namespace {

// Accumulates RMS and max |v|.
struct Accumulator {
  double sum2 = 0.0, max = 0.0;
  std::size_t n = 0;
  void add(double v) {
    sum2 += v * v;
    max = std::max(max, std::fabs(v));
    ++n;
  }
  ErrorStats stats() const { return {n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0, max}; }
};

std::string number(double v) {
  char buf[32];
  if (!std::isfinite(v))
    std::snprintf(buf, sizeof buf, "%s", std::isnan(v) ? "-" : "inf");
  else if (v == 0.0)
    std::snprintf(buf, sizeof buf, "0");
  else if (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e5)
    std::snprintf(buf, sizeof buf, "%.2e", v);
  else
    std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string pad(const std::string& s, std::size_t width, bool left = false) {
  if (s.size() >= width) return s + " ";
  return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}

std::string variant_label(const VariantReport& v) {
  return "order " + std::to_string(v.order) + " " + to_string(v.denominator);
}

nlohmann::json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

nlohmann::json json_stats(const ErrorStats& s, double factor = 1.0) {
  return {{"rms", json_number(s.rms * factor)}, {"max", json_number(s.max * factor)}};
}

nlohmann::json json_accuracy(const AccuracyStats& a, const std::optional<double>& pixel_mm) {
  nlohmann::json j;
  j["points"] = a.points;
  j["image_px"] = {{"row", json_stats(a.row_px)}, {"col", json_stats(a.col_px)}};
  if (pixel_mm)
    j["image_mm"] = {{"row", json_stats(a.row_px, *pixel_mm)},
                     {"col", json_stats(a.col_px, *pixel_mm)}};
  j["object_m"] = {{"x", json_stats(a.x_m)}, {"y", json_stats(a.y_m)}};
  j["object_failures"] = a.object_failures;
  j["horizontal_rms_per_axis_m"] = json_number(a.horizontal_rms_per_axis_m());
  return j;
}

}  // namespace

double AccuracyStats::horizontal_rms_per_axis_m() const {
  return std::sqrt(0.5 * (x_m.rms * x_m.rms + y_m.rms * y_m.rms));
}

AccuracyStats evaluate_accuracy(const RfmModel& model, const FitPoints& points) {
  AccuracyStats out;
  out.points = points.size();
  if (points.empty()) return out;
  Accumulator row, col, x, y;
  const ImageToGround inverse(model);
  for (const FitPoint& p : points) {
    const ImagePoint q = ground_to_image(model, {p.lon, p.lat, p.height});
    row.add(q.row - p.row);
    col.add(q.col - p.col);
    const InverseResult g = inverse.solve({p.col, p.row}, p.height);
    if (!g.ok()) {
      ++out.object_failures;
      continue;
    }
    double east = 0.0, north = 0.0;
    const MetresPerDegree mpd = metres_per_degree(p.lat, p.height);
    east = mpd.east;
    north = mpd.north;
    x.add(wrapped_longitude_difference(g.ground.lon, p.lon) * east);
    y.add((g.ground.lat - p.lat) * north);
  }
  out.row_px = row.stats();
  out.col_px = col.stats();
  out.x_m = x.stats();
  out.y_m = y.stats();
  return out;
}

std::vector<std::pair<int, Denominator>> all_fit_variants() {
  std::vector<std::pair<int, Denominator>> v;
  for (int order = 3; order >= 1; --order)
    for (Denominator d : {Denominator::Separate, Denominator::Common, Denominator::None})
      v.emplace_back(order, d);
  return v;
}

namespace {
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
}  // namespace

VariantReport fit_and_evaluate(const FitPoints& control, const FitPoints& check,
                               const FitOptions& options, RfmModel* model) {
  VariantReport r;
  r.order = options.order;
  r.denominator = options.denominator;
  r.diagnostics.order = options.order;
  r.diagnostics.denominator = options.denominator;
  r.diagnostics.regularization = options.regularization;
  r.diagnostics.requirements = fit_requirements(options.order, options.denominator);
  r.diagnostics.points = control.size();
  try {
    FitResult fit = fit_rfm(control, options);
    r.fitted = true;
    r.diagnostics = fit.diagnostics;
    r.control = evaluate_accuracy(fit.model, control);
    if (!check.empty()) {
      r.check = evaluate_accuracy(fit.model, check);
      // Check points far worse than control points: the model wanders
      // between the control points (e.g. between too few height layers).
      const double control_max = std::max(r.control.row_px.max, r.control.col_px.max);
      const double check_max = std::max(r.check->row_px.max, r.check->col_px.max);
      if (check_max > std::max(0.1, 10.0 * control_max))
        r.diagnostics.warnings.push_back(
            "check points are up to " + short_number(check_max) +
            " px off while control points fit to " + short_number(control_max) +
            " px: the model is unstable between the control points (add height layers or "
            "control points, or use a lower order)");
    }
    if (model) *model = fit.model;
  } catch (const Error& e) {
    r.error = e.what();
    r.failure = e;
  }
  return r;
}

std::string format_fit_report_text(const FitReport& report) {
  std::ostringstream os;
  os << "RFM fit accuracy" << (report.title.empty() ? "" : ": " + report.title) << "\n";
  const std::size_t kLabel = 20, kCol = 11;
  bool any_check = false;
  for (const VariantReport& v : report.variants) any_check |= v.check.has_value();

  auto header = [&](const std::string& title, const char* a, const char* b) {
    os << "\n" << title << "\n" << pad("variant", kLabel, true);
    for (const char* part : {"control", "check"}) {
      if (std::string(part) == "check" && !any_check) continue;
      for (const char* stat : {"RMS", "max"})
        for (const char* axis : {a, b})
          os << pad(std::string(part == std::string("control") ? "c." : "k.") + stat + " " + axis,
                    kCol);
    }
    os << "\n";
  };
  auto rows = [&](auto cells) {
    for (const VariantReport& v : report.variants) {
      os << pad(variant_label(v), kLabel, true);
      if (!v.fitted) {
        os << "not fitted: " << v.error << "\n";
        continue;
      }
      cells(v.control);
      if (v.check) cells(*v.check);
      os << "\n";
    }
  };
  auto image_cells = [&](double factor) {
    return [&, factor](const AccuracyStats& a) {
      os << pad(number(a.row_px.rms * factor), kCol) << pad(number(a.col_px.rms * factor), kCol)
         << pad(number(a.row_px.max * factor), kCol) << pad(number(a.col_px.max * factor), kCol);
    };
  };

  os << "points: control " << (report.variants.empty() ? 0 : report.variants[0].diagnostics.points);
  for (const VariantReport& v : report.variants)
    if (v.check) {
      os << ", check " << v.check->points;
      break;
    }
  os << "  (c. = control, k. = check; residual = fitted model - reference)\n";

  header("Image space (pixels)", "row", "col");
  rows(image_cells(1.0));
  if (report.pixel_size_mm) {
    header("Image space (mm, pixel " + number(*report.pixel_size_mm) + " mm)", "row", "col");
    rows(image_cells(*report.pixel_size_mm));
  }
  header("Object space (metres, ground from image at the known height)", "X", "Y");
  rows([&](const AccuracyStats& a) {
    os << pad(number(a.x_m.rms), kCol) << pad(number(a.y_m.rms), kCol)
       << pad(number(a.x_m.max), kCol) << pad(number(a.y_m.max), kCol);
  });

  os << "\nSolution\n"
     << pad("variant", kLabel, true) << pad("unknowns", kCol) << pad("min.pts", kCol)
     << pad("lambda", kCol) << pad("cond", kCol) << pad("iter", 6) << pad("GN", 4)
     << pad("min.den", kCol) << "  dropped terms\n";
  for (const VariantReport& v : report.variants) {
    const FitDiagnostics& d = v.diagnostics;
    os << pad(variant_label(v), kLabel, true) << pad(std::to_string(d.requirements.unknowns), kCol)
       << pad(std::to_string(d.requirements.minimum_points), kCol);
    if (!v.fitted) {
      os << "\n";
      continue;
    }
    int gn = 0;
    for (const FitSystem& s : d.systems) gn = std::max(gn, s.refinements);
    os << pad(number(d.max_lambda()), kCol) << pad(number(d.max_condition_number()), kCol)
       << pad(std::to_string(d.max_iterations()), 6) << pad(std::to_string(gn), 4)
       << pad(d.denominator == Denominator::None ? "-" : number(d.min_denominator), kCol) << "  ";
    for (std::size_t i = 0; i < d.dropped_terms.size(); ++i)
      os << (i ? "," : "") << d.dropped_terms[i];
    if (d.dropped_terms.empty()) os << "-";
    os << "\n";
  }
  bool header_done = false;
  for (const VariantReport& v : report.variants) {
    std::vector<std::string> notes = v.diagnostics.warnings;
    if (v.fitted && v.control.object_failures)
      notes.push_back(std::to_string(v.control.object_failures) +
                      " control points did not converge from image to ground");
    if (v.check && v.check->object_failures)
      notes.push_back(std::to_string(v.check->object_failures) +
                      " check points did not converge from image to ground");
    for (const std::string& w : notes) {
      if (!header_done) os << "\nWarnings\n";
      header_done = true;
      os << variant_label(v) << ": " << w << "\n";
    }
  }
  return os.str();
}

std::string format_fit_report_json(const FitReport& report) {
  nlohmann::json root;
  root["title"] = report.title;
  root["pixel_size_mm"] = report.pixel_size_mm ? nlohmann::json(*report.pixel_size_mm) : nullptr;
  nlohmann::json variants = nlohmann::json::array();
  for (const VariantReport& v : report.variants) {
    const FitDiagnostics& d = v.diagnostics;
    nlohmann::json j;
    j["order"] = v.order;
    j["denominator"] = to_string(v.denominator);
    j["unknowns"] = d.requirements.unknowns;
    j["minimum_points"] = d.requirements.minimum_points;
    j["regularization"] = to_string(d.regularization);
    j["fitted"] = v.fitted;
    if (!v.fitted) {
      j["error"] = v.error;
      variants.push_back(j);
      continue;
    }
    j["lambda"] = json_number(d.max_lambda());
    j["condition_number"] = json_number(d.max_condition_number());
    j["iterations"] = d.max_iterations();
    j["height_layers"] = d.height_layers;
    j["min_denominator"] = json_number(d.min_denominator);
    j["dropped_terms"] = d.dropped_terms;
    j["warnings"] = d.warnings;
    nlohmann::json systems = nlohmann::json::array();
    for (const FitSystem& s : d.systems)
      systems.push_back({{"name", s.name},
                         {"unknowns", s.unknowns},
                         {"equations", s.equations},
                         {"rank", s.rank},
                         {"condition_number", json_number(s.condition_number)},
                         {"lambda", json_number(s.lambda)},
                         {"iterations", s.iterations},
                         {"gauss_newton_steps", s.refinements},
                         {"converged", s.converged}});
    j["systems"] = systems;
    j["control"] = json_accuracy(v.control, report.pixel_size_mm);
    j["check"] = v.check ? json_accuracy(*v.check, report.pixel_size_mm) : nlohmann::json(nullptr);
    variants.push_back(j);
  }
  root["variants"] = variants;
  return root.dump(2) + "\n";
}

}  // namespace rfm
