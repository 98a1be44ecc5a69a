#include "rfm/fit/refine_job.hpp"

#include "fit/output_checks.hpp"
#include "rfm/formats/image_gcps.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

RefineJobResult run_refine_job(const RefineJobOptions& o) {
  detail::require_distinct_outputs({{o.source_path, "the model to refine"},
                                    {o.gcps.path, "the GCP file"},
                                    {o.attach_image.value_or(""), "the image to attach to"}},
                                   o.outputs, o.report_path);
  for (const std::string& out : o.outputs) detail::require_writable_model_output(out, o.overwrite);
  if (o.report_path) detail::require_writable_report(*o.report_path, o.overwrite);

  const RfmModel source = o.source ? *o.source : read_model(o.source_path);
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
  return r;
}

}  // namespace rfm
