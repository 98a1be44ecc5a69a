// `rfm refine`: an existing RPC corrected with GCPs by the affine-corrected
// RFM (Gong & Zhang 2003, section 5.2; RPC bias compensation). The exact
// corrected model goes to .json outputs, the standard RPC (correction folded
// into the coefficients, or refitted) to .RPB / _RPC.TXT and --attach.
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "gcp_options.hpp"
#include "option_table.hpp"
#include "rfm/fit/rpc_refinement.hpp"
#include "rfm/formats/attach_model.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& refine_spec() {
  static const CommandSpec spec{
      "refine",
      {"SOURCE --gcps GCPS [--correction shift|shift-drift|affine]",
       "           -o OUT [-o OUT2 ...] [--attach IMAGE [--as rpb|rpctxt|aux]]",
       "           [--check-fraction F] [--outlier-threshold PX]",
       "           [--report FILE.json] [--json] [-overwrite]"},
      "Refines the RPC of SOURCE (any model rfm reads; '-' for standard input) with GCPs: the\n"
      "correction maps the RPC's image coordinates to the measured ones (affine-corrected RFM,\n"
      "u1*r + v1*c + w1 = p1/p2, u2*r + v2*c + w2 = p3/p4). shift: 2 parameters, >= 1 GCP;\n"
      "shift-drift: shift plus a drift along the lines, 4, >= 2; affine (default): 6, >= 3.\n"
      "Residuals before and after at the control points, held out one at a time, and at\n"
      "check points.",
      {{"Options",
        {repeated(text({"-o", "--output"}, "FILE",
                       ".json: the exact corrected model (\"affine_correction\"); .RPB, _RPC.TXT: "
                       "a standard RPC with the correction folded into the coefficients (exact "
                       "for a shift, or when line and sample share the denominator; otherwise "
                       "refitted, the approximation error is reported). Repeatable.")),
         choice({"--correction"}, "", {"shift", {"shift-drift", {"shift_drift"}}, "affine"},
                "the correction (default affine)"),
         text({"--attach"}, "IMAGE", "also write the standard RPC where GDAL reads it for IMAGE"),
         choice(
             {"--as"}, "",
             {{"rpb", {}}, {"rpctxt", {"rpc-txt", "rpc_txt", "txt"}}, {"aux", {"aux.xml", "pam"}}},
             "the sidecar kind for --attach (default rpb)"),
         text({"--report"}, "FILE.json", "the report as JSON"),
         flag({"--json"}, "print the report as JSON"),
         flag({"-q", "--quiet"}, "no progress (refine has none; the report is its output)"),
         flag({"-overwrite", "--overwrite"}, "replace existing outputs")}},
       gcp_option_group()},
      ""};
  return spec;
}

int run_refine(const ParsedArgs& a) {
  const std::vector<std::string> outputs = a.values("-o");
  const std::optional<std::string> correction = a.value("--correction");
  const std::optional<std::string> attach = a.value("--attach");
  const std::optional<std::string> as = a.value("--as");
  const std::optional<std::string> report_path = a.value("--report");
  const bool json = a.flag("--json");
  const bool overwrite = a.flag("--overwrite");
  const std::vector<std::string>& pos = a.positionals();
  if (pos.size() != 1) throw UsageError("give exactly one SOURCE model");
  if (outputs.empty() && !attach) throw UsageError("give -o OUTPUT and/or --attach IMAGE");
  GcpCommandOptions g = gcp_options_from(a);
  RefineOptions opt;
  opt.outlier_threshold_px = g.outlier_threshold;
  if (correction) opt.kind = correction_from_string(*correction);
  const AttachAs attach_as = as ? attach_as_from_string(*as) : AttachAs::Rpb;
  for (const std::string& out : outputs) {
    format_for_destination(out);
    if (!overwrite && std::filesystem::exists(out))
      throw Error(out, "the output exists; use --overwrite to replace it");
  }

  const RfmModel source = read_model(input_path(pos.front(), StandardInputKind::Model, "SOURCE"));
  if (!g.read.image_box) g.read.image_box = source.image_domain();
  const Gcps gcps = read_command_gcps(g);
  FitPoints control, check;
  split_gcps(gcps, control, check);
  RefineResult r;
  try {
    r = refine_rpc(source, control, check, opt);
  } catch (const Error& e) {
    throw Error(g.path, e.what());
  }
  for (const std::string& out : outputs) {
    const bool exact = format_for_destination(out) == ModelFormat::Json;
    write_model(exact ? r.corrected : r.standard.model, out, overwrite);
  }
  std::string attached;
  if (attach) attached = attach_model(r.standard.model, *attach, attach_as, overwrite).written_path;

  const std::string report_json = format_refine_json(r);
  if (report_path) write_file_atomically(*report_path, report_json + "\n", overwrite);
  if (json) {
    std::fputs((report_json + "\n").c_str(), stdout);
  } else {
    std::printf("%zu GCPs read from %s: %zu control, %zu check\n", gcps.size(),
                display_name(g.path).c_str(), control.size(), check.size());
    std::fputs(format_refine_text(r).c_str(), stdout);
    for (const std::string& out : outputs)
      std::printf("wrote %s (%s)\n", out.c_str(),
                  format_for_destination(out) == ModelFormat::Json ? "exact corrected model"
                                                                   : "standard RPC");
    if (attach) std::printf("attached %s\n", attached.c_str());
  }
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(refine, "refine", "refine an RPC with GCPs (shift, shift-drift, affine)",
                     {&refine_spec, &run_refine});

}  // namespace rfm::cli
