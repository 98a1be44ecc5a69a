// rfm convert SOURCE DEST [-overwrite]
// rfm convert SOURCE --attach IMAGE [--as rpb|rpctxt|aux] [-overwrite]
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "option_table.hpp"
#include "rfm/formats/attach_model.hpp"
#include "rfm/formats/image_gcps.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/model/model_description.hpp"
#include "rfm/util/distinct_files.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& convert_spec() {
  static const CommandSpec spec{
      "convert",
      {"SOURCE DEST [-overwrite] [--json] [-q]",
       "SOURCE --attach IMAGE [--as rpb|rpctxt|aux] [-overwrite] [--json] [-q]"},
      "Reads the RPC/RFM in SOURCE (any GDAL dataset with RPC metadata, .RPB, *_RPC.TXT,\n"
      "DIMAP RPC_*.XML, DigitalGlobe .XML, KOMPSAT/EROS .rpc, ALOS RPC-*.txt, rfm .json; a\n"
      "GDAL virtual file such as /vsizip/a.zip/x.RPB or /vsigzip/x.RPB.gz; '-' for standard\n"
      "input) and writes it to DEST in the format its name implies: NAME.RPB, NAME_RPC.TXT,\n"
      "NAME.json. Numbers are written so that they read back bit-identical; unit suffixes are\n"
      "dropped; Pleiades/SPOT 1-based offsets are converted to RPC00B's convention.\n\n"
      "With --attach, writes the model where GDAL 3.6.2 finds it for IMAGE, so that\n"
      "'gdalwarp -rpc' and 'gdaltransform -rpc' use it directly (see docs/attach.md).",
      {{"Options",
        {text({"--attach"}, "IMAGE", "write the model where GDAL finds it for IMAGE"),
         choice(
             {"--as"}, "",
             {{"rpb", {}}, {"rpctxt", {"rpc-txt", "rpc_txt", "txt"}}, {"aux", {"aux.xml", "pam"}}},
             "with --attach: IMAGE-basename.RPB (rpb, the default), IMAGE-basename_RPC.TXT "
             "(rpctxt) or the RPC domain of IMAGE.aux.xml (aux, merged into an existing one)"),
         flag({"--drop-gcps"},
              "with --attach on an image with GCPs (QGIS prefers them to the RPC): write its "
              "GCP-free version (IMAGE.aux.xml without GCPs, or IMAGE.nogcps.vrt)"),
         flag({"-overwrite", "--overwrite"},
              "replace an existing DEST or sidecar (never done otherwise)"),
         flag({"--allow-poles"}, "write a model whose denominator reaches zero in its domain"),
         flag({"--json"},
              "print what was written as JSON: source, its format and variant, the written "
              "files and their formats (docs/cli.md)"),
         flag({"-q", "--quiet"}, "print nothing but errors and warnings (and --json)")}}},
      ""};
  return spec;
}

/// The written sidecar's format, named as `convert` names the files it writes.
const char* attached_format(AttachAs kind) {
  switch (kind) {
    case AttachAs::Rpb:
      return to_string(ModelFormat::Rpb);
    case AttachAs::RpcTxt:
      return to_string(ModelFormat::RpcTxt);
    case AttachAs::Aux:
      return "PAM_AUX_XML";
  }
  return "";
}

nlohmann::ordered_json variant_json(const RfmModel& model) {
  const ModelDescription d = describe_model(model);
  return {{"order", d.order}, {"denominator", to_string(d.denominator)}};
}

int run_convert(const ParsedArgs& args) {
  const bool overwrite = args.flag("--overwrite");
  const bool json = args.flag("--json"), quiet = args.flag("--quiet");
  const std::optional<std::string> attach = args.value("--attach");
  const std::optional<std::string> as = args.value("--as");
  const std::vector<std::string>& pos = args.positionals();
  if (attach && pos.size() != 1) throw UsageError("with --attach, give only SOURCE");
  if (!attach && as) throw UsageError("--as goes with --attach");
  const bool drop = args.flag("--drop-gcps");
  if (!attach && drop) throw UsageError("--drop-gcps goes with --attach");
  if (!attach && pos.size() != 2) throw UsageError("expected SOURCE and DEST");

  const std::string source = input_path(pos[0], StandardInputKind::Model, "SOURCE");
  RfmModel model = read_model(source);
  model.source_path = display_name(model.source_path);
  nlohmann::ordered_json report = {{"source", display_name(source)},
                                   {"source_format", model.source_format},
                                   {"variant", variant_json(model)}};
  if (attach) {
    const AttachAs kind = as ? attach_as_from_string(*as) : AttachAs::Rpb;
    if (!args.flag("--allow-poles")) require_no_pole(model, *attach);
    AttachResult r = attach_model(model, *attach, kind, overwrite);
    std::optional<std::string> gcp_free;
    if (r.gcp_count > 0 && drop)
      gcp_free = drop_gcps(*attach, overwrite);
    else if (r.gcp_count > 0)
      r.warnings.push_back(gcp_precedence_warning(*attach, r.gcp_count) + " (--drop-gcps)");
    for (const std::string& w : r.warnings) std::fprintf(stderr, "Warning: %s\n", w.c_str());
    report["outputs"] = {{{"path", r.written_path},
                          {"format", attached_format(kind)},
                          {"attached_to", *attach},
                          {"gdal_driver", r.driver}}};
    if (gcp_free)
      report["outputs"].push_back({{"path", *gcp_free}, {"format", "GCP-free version"}});
    report["warnings"] = r.warnings;
    if (json)
      std::printf("%s\n", report.dump(2).c_str());
    else if (!quiet)
      std::printf("Wrote %s (GDAL's %s driver reads it for %s)\n", r.written_path.c_str(),
                  r.driver.c_str(), attach->c_str());
    if (gcp_free && !json && !quiet)
      std::printf("Wrote the GCP-free version %s\n", gcp_free->c_str());
    return 0;
  }
  rfm::require_distinct_files({{source, "the source"}}, {{pos[1], "the destination"}});
  if (!args.flag("--allow-poles")) require_no_pole(model, pos[1]);
  write_model(model, pos[1], overwrite);
  report["outputs"] = {{{"path", pos[1]}, {"format", to_string(format_for_destination(pos[1]))}}};
  if (json)
    std::printf("%s\n", report.dump(2).c_str());
  else if (!quiet)
    std::printf("Wrote %s\n", pos[1].c_str());
  return 0;
}

}  // namespace
}  // namespace rfm::cli

RFM_REGISTER_COMMAND(convert, "convert", "convert an RPC/RFM between formats, or attach it",
                     {&rfm::cli::convert_spec, &rfm::cli::run_convert});
