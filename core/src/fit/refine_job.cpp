#include "rfm/fit/refine_job.hpp"

#include <cmath>
#include <map>

#include "fit/output_checks.hpp"
#include "rfm/fit/gcp_plot.hpp"
#include "rfm/formats/image_gcps.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"

namespace rfm {
namespace {

// Every GCP before and after the refinement; the corrections' scores.
GcpPlot refine_plot(const RefineJobResult& r, const RfmModel& source, const std::string& title) {
  GcpPlot plot;
  plot.title = "GCP residuals: " + title;
  plot.frame = source.image_domain();
  PlotPanel before{"source RPC", {}},
      after{"after refinement (" + std::string(to_string(r.refinement.kind)) + ")", {}};
  std::map<std::string, const FitPoint*> measured;
  for (const FitPoint& p : r.gcps.control) measured[p.id] = &p;
  for (const FitPoint& p : r.gcps.check) measured[p.id] = &p;
  for (const RefinedPoint& p : r.refinement.points) {
    const auto m = measured.find(p.id);
    if (m == measured.end()) continue;
    const PlotPoint::Kind k = p.check     ? PlotPoint::Kind::Check
                              : p.outlier ? PlotPoint::Kind::Removed
                                          : PlotPoint::Kind::Control;
    before.points.push_back({p.id, m->second->col, m->second->row, p.before_col, p.before_row, k});
    after.points.push_back({p.id, m->second->col, m->second->row, p.after_col, p.after_row, k});
  }
  plot.panels = {before, after};
  plot.score_title = "leave-one-out RMS (px)";
  for (const CorrectionScore& c : r.refinement.scores) {
    plot.scores.push_back({to_string(c.kind), c.scored ? c.loo_rms_px : NAN});
    if (c.chosen) plot.chosen = to_string(c.kind);
  }
  return plot;
}

}  // namespace

RefineJobResult run_refine_job(const RefineJobOptions& o) {
  detail::require_distinct_outputs({{o.source_path, "the model to refine"},
                                    {o.gcps.path, "the GCP file"},
                                    {o.attach_image.value_or(""), "the image to attach to"}},
                                   o.outputs, o.report_path);
  for (const std::string& out : o.outputs) detail::require_writable_model_output(out, o.overwrite);
  if (o.report_path) detail::require_writable_report(*o.report_path, o.overwrite);
  if (o.plot_path) detail::require_writable_report(*o.plot_path, o.overwrite);

  const RfmModel source = o.source ? *o.source : read_model(o.source_path);
  // A model with an image correction (lens distortion, grid, affine) is
  // refined on top of it: refine_rpc composes the new affine correction
  // with the model's (rpc_refinement.hpp).
  GcpSource gcps = o.gcps;
  if (!gcps.read.image_box) gcps.read.image_box = source.image_domain();
  RefineJobResult r;
  r.gcps = read_gcp_source(gcps);
  try {
    r.refinement = refine_rpc(source, r.gcps.control, r.gcps.check, o.refine);
  } catch (const Error& e) {
    // The refinement's errors are about these GCPs; they name no file.
    if (!e.location().file.empty()) throw;
    throw e.restated(e.location().with_file(gcps.path), e.message());
  }

  if (!o.allow_poles) {
    for (const std::string& out : o.outputs)
      require_no_pole(format_for_destination(out) == ModelFormat::Json
                          ? r.refinement.corrected
                          : r.refinement.standard.model,
                      out);
    if (o.attach_image) require_no_pole(r.refinement.standard.model, *o.attach_image);
  }
  for (const std::string& out : o.outputs) {
    const bool exact = format_for_destination(out) == ModelFormat::Json;
    write_model(exact ? r.refinement.corrected : r.refinement.standard.model, out, o.overwrite);
    r.outputs.push_back({out, exact});
  }
  if (o.attach_image) {
    const AttachResult a =
        attach_model(r.refinement.standard.model, *o.attach_image, o.attach_as, o.overwrite);
    r.attached_path = a.written_path;
    r.attach_warnings = a.warnings;
    if (a.gcp_count > 0 && o.drop_gcps)
      r.gcp_free_path = drop_gcps(*o.attach_image, o.overwrite);
    else if (a.gcp_count > 0)
      r.attach_warnings.push_back(gcp_precedence_warning(*o.attach_image, a.gcp_count));
  }
  r.report_json = format_refine_json(r.refinement);
  if (o.report_path) write_file_atomically(*o.report_path, r.report_json + "\n", o.overwrite);
  if (o.plot_path)
    write_file_atomically(*o.plot_path, gcp_plot_svg(refine_plot(r, source, gcps.path)),
                          o.overwrite);
  return r;
}

}  // namespace rfm
