// rfm convert SOURCE DEST [--overwrite]
// rfm convert SOURCE --attach IMAGE [--as rpb|rpctxt|aux] [--overwrite]
#include <cstdio>

#include "arguments.hpp"
#include "error_output.hpp"
#include "rfm/formats/attach_model.hpp"
#include "rfm/formats/model_io.hpp"

namespace {

void print_help() {
  std::printf(
      "Usage: rfm convert SOURCE DEST [--overwrite]\n"
      "       rfm convert SOURCE --attach IMAGE [--as rpb|rpctxt|aux] [--overwrite]\n\n"
      "Reads the RPC/RFM in SOURCE (any GDAL dataset with RPC metadata, .RPB, *_RPC.TXT,\n"
      "DIMAP RPC_*.XML, DigitalGlobe .XML, KOMPSAT/EROS .rpc, ALOS RPC-*.txt, rfm .json) and\n"
      "writes it to DEST in the format its name implies: NAME.RPB, NAME_RPC.TXT, NAME.json.\n"
      "Numbers are written so that they read back bit-identical; unit suffixes are dropped;\n"
      "Pleiades/SPOT 1-based offsets are converted to RPC00B's convention.\n\n"
      "With --attach, writes the model where GDAL 3.6.2 finds it for IMAGE, so that\n"
      "'gdalwarp -rpc' and 'gdaltransform -rpc' use it directly (see docs/attach.md):\n"
      "  --as rpb     IMAGE-basename.RPB (default)\n"
      "  --as rpctxt  IMAGE-basename_RPC.TXT\n"
      "  --as aux     the RPC domain of IMAGE.aux.xml (merged into an existing one)\n\n"
      "  --overwrite  replace an existing DEST or sidecar (never done otherwise)\n");
}

int run_convert(const std::vector<std::string>& argv) {
  rfm::cli::Arguments args(argv);
  if (args.flag({"--help", "-h"})) {
    print_help();
    return 0;
  }
  const bool overwrite = args.flag({"--overwrite", "-overwrite"});
  const std::optional<std::string> attach = args.value({"--attach"});
  const std::optional<std::string> as = args.value({"--as"});
  const std::vector<std::string> pos = args.positionals();
  if (attach) {
    if (pos.size() != 1) throw rfm::cli::UsageError("with --attach, give only SOURCE");
    rfm::AttachAs kind = rfm::AttachAs::Rpb;
    if (as) {
      try {
        kind = rfm::attach_as_from_string(*as);
      } catch (const rfm::Error& e) {
        throw rfm::cli::usage_error("--as", e);
      }
    }
    const rfm::RfmModel model = rfm::read_model(pos[0]);
    const rfm::AttachResult r = rfm::attach_model(model, *attach, kind, overwrite);
    for (const std::string& w : r.warnings) std::fprintf(stderr, "Warning: %s\n", w.c_str());
    std::printf("Wrote %s (GDAL's %s driver reads it for %s)\n", r.written_path.c_str(),
                r.driver.c_str(), attach->c_str());
    return 0;
  }
  if (as) throw rfm::cli::UsageError("--as goes with --attach");
  if (pos.size() != 2) throw rfm::cli::UsageError("expected SOURCE and DEST");
  const rfm::RfmModel model = rfm::read_model(pos[0]);
  rfm::write_model(model, pos[1], overwrite);
  std::printf("Wrote %s\n", pos[1].c_str());
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(convert, "convert", "convert an RPC/RFM between formats, or attach it",
                     &run_convert);
