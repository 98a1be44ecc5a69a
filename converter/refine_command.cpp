// `rfm refine`: an existing RPC corrected with GCPs by the affine-corrected
// RFM (Gong & Zhang 2003, section 5.2; RPC bias compensation). The exact
// corrected model goes to .json outputs, the standard RPC (correction folded
// into the coefficients, or refitted) to .RPB / _RPC.TXT and --attach. The
// job is the library's (rfm/fit/refine_job.hpp); this file parses and prints.
#include <cstdio>

#include "arguments.hpp"
#include "commands.hpp"
#include "error_output.hpp"
#include "gcp_options.hpp"
#include "rfm/fit/refine_job.hpp"
#include "rfm/util/error.hpp"

namespace rfm::cli {
namespace {

const char* const kUsage =
    "Usage: rfm refine SOURCE --gcps GCPS [--correction shift|shift-drift|affine]\n"
    "                  -o OUT [-o OUT2 ...] [--attach IMAGE [--as rpb|rpctxt|aux]]\n"
    "                  [--check-fraction F] [--outlier-threshold PX]\n"
    "                  [--report FILE.json] [--json] [--overwrite]\n"
    "\n"
    "Refines the RPC of SOURCE (any model rfm reads) with GCPs: the correction maps\n"
    "the RPC's image coordinates to the measured ones (affine-corrected RFM,\n"
    "u1*r + v1*c + w1 = p1/p2, u2*r + v2*c + w2 = p3/p4). shift: 2 parameters,\n"
    ">= 1 GCP; shift-drift: shift plus a drift along the lines, 4, >= 2; affine\n"
    "(default): 6, >= 3. Residuals before and after at the control points, held out\n"
    "one at a time, and at check points.\n"
    "\n"
    "  -o, --output FILE    .json: the exact corrected model (\"affine_correction\");\n"
    "                       .RPB, _RPC.TXT: a standard RPC with the correction folded\n"
    "                       into the coefficients (exact for a shift, or when line and\n"
    "                       sample share the denominator; otherwise refitted, the\n"
    "                       approximation error is reported). Repeatable.\n"
    "  --attach IMAGE       also write the standard RPC where GDAL reads it for IMAGE\n"
    "  --as rpb|rpctxt|aux  the sidecar kind for --attach (default rpb)\n"
    "  --report FILE.json   the report as JSON\n"
    "  --json               print the report as JSON\n"
    "  --overwrite          replace existing outputs\n"
    "GCP options:\n";

void print_text(const RefineJobResult& r, const std::string& gcps_path) {
  std::printf("%zu GCPs read from %s: %zu control, %zu check\n", r.gcps.read, gcps_path.c_str(),
              r.gcps.control.size(), r.gcps.check.size());
  std::fputs(format_refine_text(r.refinement).c_str(), stdout);
  for (const RefineOutput& out : r.outputs)
    std::printf("wrote %s (%s)\n", out.path.c_str(),
                out.exact ? "exact corrected model" : "standard RPC");
  if (r.attached_path) std::printf("attached %s\n", r.attached_path->c_str());
}

int run_refine(const std::vector<std::string>& raw) {
  Arguments a(raw);
  if (a.flag({"--help", "-h"})) {
    std::fputs(kUsage, stdout);
    std::fputs(kGcpOptionsUsage, stdout);
    return 0;
  }
  const std::vector<std::string> outputs = a.values({"-o", "--output"});
  const std::optional<std::string> correction = a.value({"--correction"});
  const std::optional<std::string> attach = a.value({"--attach"});
  const std::optional<std::string> as = a.value({"--as"});
  const std::optional<std::string> report_path = a.value({"--report"});
  const bool json = a.flag({"--json"});
  a.flag({"--quiet", "-q"});
  const bool overwrite = a.flag({"--overwrite"});
  GcpCommandOptions g = take_gcp_options(a);
  const std::vector<std::string> pos = a.positionals();
  if (pos.size() != 1) throw UsageError("give exactly one SOURCE model");
  if (outputs.empty() && !attach) throw UsageError("give -o OUTPUT and/or --attach IMAGE");
  RefineJobOptions job;
  job.refine.outlier_threshold_px = g.outlier_threshold;
  try {
    if (correction) job.refine.kind = correction_from_string(*correction);
    if (as) job.attach_as = attach_as_from_string(*as);
  } catch (const Error& e) {
    throw usage_error(flag_for_option(e.location().key), e);
  }
  job.source_path = pos.front();
  job.gcps = gcp_source(g);
  job.outputs = outputs;
  job.attach_image = attach;
  job.report_path = report_path;
  job.overwrite = overwrite;
  const RefineJobResult r = run_refine_job(job);
  if (json)
    std::fputs((r.report_json + "\n").c_str(), stdout);
  else
    print_text(r, g.path);
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(refine, "refine", "refine an RPC with GCPs (shift, shift-drift, affine)",
                     &run_refine);

}  // namespace rfm::cli
