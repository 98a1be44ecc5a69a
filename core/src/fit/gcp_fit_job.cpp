#include "rfm/fit/gcp_fit_job.hpp"

#include <cmath>
#include <set>

#include "fit/output_checks.hpp"
#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/fit/gcp_plot.hpp"
#include "rfm/fit/rpc_refinement.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"

namespace rfm {
namespace {

// Every GCP with its residual under the written model: control, check and
// the removed ones; the candidates' scores.
GcpPlot fit_plot(const GcpFitJobResult& r, const std::string& title) {
  GcpPlot plot;
  plot.title = "GCP residuals: " + title;
  plot.frame =
      r.fit.model.image_validity ? *r.fit.model.image_validity : r.fit.model.image_domain();
  PlotPanel panel;
  panel.title = "fitted model (order " + std::to_string(r.fit.report.order) + " " +
                to_string(r.fit.report.denominator) + ")";
  std::set<std::string> removed;
  for (const GcpOutlier& o : r.fit.outliers) removed.insert(o.id);
  auto add = [&](const FitPoint& p, PlotPoint::Kind k) {
    const ImagePoint q = ground_to_image(r.fit.model, GroundPoint{p.lon, p.lat, p.height});
    panel.points.push_back({p.id, p.col, p.row, q.col - p.col, q.row - p.row, k});
  };
  for (const FitPoint& p : r.gcps.control)
    add(p, removed.count(p.id) ? PlotPoint::Kind::Removed : PlotPoint::Kind::Control);
  for (const FitPoint& p : r.gcps.check) add(p, PlotPoint::Kind::Check);
  plot.panels.push_back(panel);
  for (const CandidateScore& c : r.fit.candidates) {
    const std::string label = "order " + std::to_string(c.order) + " " + to_string(c.denominator) +
                              " reg " + to_string(c.regularization);
    plot.scores.push_back({label, c.fitted && c.ineligible.empty() ? c.cv_rms_px : NAN});
    if (c.chosen) plot.chosen = label;
  }
  return plot;
}

}  // namespace

GcpFitJobResult run_gcp_fit_job(const GcpFitJobOptions& o) {
  detail::require_distinct_outputs({{o.gcps.path, "the GCP file"}}, o.outputs, o.report_path);
  for (const std::string& out : o.outputs) detail::require_writable_model_output(out, o.overwrite);
  if (o.report_path) detail::require_writable_report(*o.report_path, o.overwrite);
  if (o.plot_path) detail::require_writable_report(*o.plot_path, o.overwrite);

  GcpFitJobResult r;
  r.gcps = read_gcp_source(o.gcps);
  try {
    r.fit = fit_rfm_to_gcps(r.gcps.control, r.gcps.check, o.fit);
  } catch (const Error& e) {
    // The fit's errors are about these GCPs; they name no file.
    if (!e.location().file.empty()) throw;
    throw e.restated(e.location().with_file(o.gcps.path), e.message());
  }

  // Valid over the GCPs used; the image the GCPs were measured in when
  // known, else their image box.
  FittedModelFinish finish;
  finish.fitted_points = &r.fit.control;
  finish.image_validity = o.gcps.read.image_box;
  finish.err_rand = err_rand_from_check(r.fit.report.check);
  // Without check points, ERR_RAND is the expected error: the
  // cross-validation RMS in metres at the model's ground sample distance.
  if (finish.err_rand < 0.0 && r.fit.expected_rms_px >= 0.0)
    finish.err_rand = r.fit.expected_rms_px * ground_sample_distance_m(r.fit.model);
  finish_fitted_model(r.fit.model, finish);
  if (!o.fit.allow_poles)
    for (const std::string& out : o.outputs) require_no_pole(r.fit.model, out);
  for (const std::string& out : o.outputs) {
    write_model(r.fit.model, out, o.overwrite);
    r.written.push_back(out);
  }

  r.report.title = o.gcps.name.empty() ? o.gcps.path : o.gcps.name;
  r.report.variants.push_back(r.fit.report);
  r.report_json = "{\n\"fit\": " + format_fit_report_json(r.report) +
                  ",\n\"gcps\": " + format_gcp_fit_json(r.fit) + "\n}\n";
  if (o.report_path) {
    write_file_atomically(*o.report_path, r.report_json, o.overwrite);
    r.written.push_back(*o.report_path);
  }
  if (o.plot_path) {
    write_file_atomically(*o.plot_path, gcp_plot_svg(fit_plot(r, r.report.title)), o.overwrite);
    r.written.push_back(*o.plot_path);
  }
  return r;
}

}  // namespace rfm
