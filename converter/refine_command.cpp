// `rfm refine`: an existing RPC corrected with GCPs by the affine-corrected
// RFM (Gong & Zhang 2003, section 5.2; RPC bias compensation). The exact
// corrected model goes to .json outputs, the standard RPC (correction folded
// into the coefficients, or refitted) to .RPB / _RPC.TXT and --attach. The
// job is the library's (rfm/fit/refine_job.hpp); this file parses and prints.
#include <cstdio>

#include "commands.hpp"
#include "gcp_options.hpp"
#include "option_table.hpp"
#include "rfm/fit/refine_job.hpp"
#include "rfm/util/error.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& refine_spec() {
  static const CommandSpec spec{
      "refine",
      {"SOURCE --gcps GCPS [--correction auto|shift|shift-drift|affine|radial|radial-k2]",
       "           [--allow-poles]",
       "           -o OUT [-o OUT2 ...] [--attach IMAGE [--as rpb|rpctxt|aux]]",
       "           [--check-fraction F] [--outlier-threshold PX]",
       "           [--report FILE.json] [--plot FILE.svg] [--json] [-overwrite]"},
      "Refines the RPC of SOURCE (any model rfm reads; '-' for standard input) with GCPs: the\n"
      "correction maps the RPC's image coordinates to the measured ones (affine-corrected RFM,\n"
      "u1*r + v1*c + w1 = p1/p2, u2*r + v2*c + w2 = p3/p4). shift: 2 parameters, >= 1 GCP;\n"
      "shift-drift: shift plus a drift along the lines, 4, >= 2; affine: 6, >= 3; radial:\n"
      "affine plus a radial lens term k1 about the image centre (7, >= 10 GCPs spread over\n"
      "the image radius: >= 3 within half the radius, >= 3 beyond it in >= 3 quadrants);\n"
      "radial-k2: with k2 too (8, >= 15); auto (default): the simplest within 10% of the\n"
      "best leave-one-out error, radial kinds only where the GCPs allow them. A model that\n"
      "already has an image correction is refined on top of it (affine kinds). Gross errors:\n"
      "high-breakdown screen, then the residual test (more than 40% outliers is refused);\n"
      "GCPs far outside the RPC's domain (swapped lon/lat, wrong CRS) are refused.\n"
      "Residuals before and after at the control points, held out one at a time, and at\n"
      "check points.",
      {{"Options",
        {repeated(text({"-o", "--output"}, "FILE",
                       ".json: the exact corrected model (\"affine_correction\", and "
                       "\"distortion\" for the radial kinds); .RPB, _RPC.TXT: "
                       "a standard RPC with the correction folded into the coefficients (exact "
                       "for a shift, or when line and sample share the denominator; otherwise "
                       "refitted, the approximation error is reported). Repeatable.")),
         choice({"--correction"}, "",
                {"auto",
                 "shift",
                 {"shift-drift", {"shift_drift"}},
                 "affine",
                 "radial",
                 {"radial-k2", {"radial_k2"}}},
                "the correction (default auto: by leave-one-out error)"),
         flag({"--allow-poles"}, "write a model whose denominator reaches zero in its domain"),
         text({"--plot"}, "FILE.svg", "draw the GCP residual vectors before and after"),
         text({"--attach"}, "IMAGE", "also write the standard RPC where GDAL reads it for IMAGE"),
         choice(
             {"--as"}, "",
             {{"rpb", {}}, {"rpctxt", {"rpc-txt", "rpc_txt", "txt"}}, {"aux", {"aux.xml", "pam"}}},
             "the sidecar kind for --attach (default rpb)"),
         flag({"--drop-gcps"},
              "with --attach on an image with GCPs (QGIS prefers them to the RPC): write its "
              "GCP-free version (IMAGE.aux.xml without GCPs, or IMAGE.nogcps.vrt)"),
         text({"--report"}, "FILE.json", "the report as JSON"),
         flag({"--json"}, "print the report as JSON"),
         flag({"-q", "--quiet"}, "no report: only errors and --json"),
         flag({"-overwrite", "--overwrite"}, "replace existing outputs")}},
       gcp_option_group()},
      ""};
  return spec;
}

void print_text(const RefineJobResult& r, const std::string& gcps_path) {
  print_gcp_counts(r.gcps, gcps_path);
  std::fputs(format_refine_text(r.refinement).c_str(), stdout);
  for (const RefineOutput& out : r.outputs)
    std::printf("wrote %s (%s)\n", out.path.c_str(),
                out.exact ? "exact corrected model" : "standard RPC");
  if (r.attached_path) std::printf("attached %s\n", r.attached_path->c_str());
  if (r.gcp_free_path) std::printf("wrote the GCP-free version %s\n", r.gcp_free_path->c_str());
}

int run_refine(const ParsedArgs& a) {
  const std::vector<std::string> outputs = a.values("-o");
  const std::optional<std::string> correction = a.value("--correction");
  const std::optional<std::string> attach = a.value("--attach");
  const std::optional<std::string> as = a.value("--as");
  const std::optional<std::string> report_path = a.value("--report");
  const bool json = a.flag("--json");
  const bool quiet = a.flag("--quiet");
  const bool overwrite = a.flag("--overwrite");
  const std::vector<std::string>& pos = a.positionals();
  if (pos.size() != 1) throw UsageError("give exactly one SOURCE model");
  if (outputs.empty() && !attach) throw UsageError("give -o OUTPUT and/or --attach IMAGE");
  GcpCommandOptions g = gcp_options_from(a);
  RefineJobOptions job;
  job.refine.outlier_threshold_px = g.outlier_threshold;
  if (correction && *correction != "auto") {
    job.refine.auto_kind = false;
    job.refine.kind = correction_from_string(*correction);
  }
  job.allow_poles = a.flag("--allow-poles");
  if (as) job.attach_as = attach_as_from_string(*as);
  job.source_path = input_path(pos.front(), StandardInputKind::Model, "SOURCE");
  job.gcps = gcp_source(g);
  job.outputs = outputs;
  job.attach_image = attach;
  job.drop_gcps = a.flag("--drop-gcps");
  if (job.drop_gcps && !attach) throw UsageError("--drop-gcps goes with --attach");
  job.report_path = report_path;
  job.plot_path = a.value("--plot");
  job.overwrite = overwrite;
  const RefineJobResult r = run_refine_job(job);
  for (const std::string& w : r.attach_warnings) {
    const bool gcps = w.find(" GCPs: QGIS") != std::string::npos;
    std::fprintf(stderr, "Warning: %s%s\n", w.c_str(), gcps ? " (--drop-gcps)" : "");
  }
  if (json)
    std::fputs(with_display_names(r.report_json + "\n").c_str(), stdout);
  else if (!quiet)
    print_text(r, display_name(g.path));
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(refine, "refine",
                     "refine an RPC with GCPs (shift, shift-drift, affine, radial)",
                     {&refine_spec, &run_refine});

}  // namespace rfm::cli
