#include "rfm/fit/gcp_fit_job.hpp"

#include "fit/output_checks.hpp"
#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

GcpFitJobResult run_gcp_fit_job(const GcpFitJobOptions& o) {
  detail::require_distinct_outputs({{o.gcps.path, "the GCP file"}}, o.outputs, o.report_path);
  for (const std::string& out : o.outputs) detail::require_writable_model_output(out, o.overwrite);
  if (o.report_path) detail::require_writable_report(*o.report_path, o.overwrite);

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
  finish_fitted_model(r.fit.model, finish);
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
  return r;
}

}  // namespace rfm
