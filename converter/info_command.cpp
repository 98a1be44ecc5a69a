// rfm info SOURCE [--json]: what a model is and where it is valid.
#include <cstdio>

#include "option_table.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/model_description.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& info_spec() {
  static const CommandSpec spec{
      "info",
      {"SOURCE [--json]"},
      "Describes the RFM/RPC read from SOURCE: variant (order, denominator), normalization,\n"
      "validity domain, footprint (image corners on the ground at the lowest and highest\n"
      "height), ERR_BIAS/ERR_RAND, the format it was read from, and warnings (e.g. a\n"
      "denominator that changes sign inside the domain).\n\n"
      "SOURCE: any GDAL dataset with RPC metadata, .RPB, *_RPC.TXT, DIMAP RPC_*.XML,\n"
      "DigitalGlobe .XML, KOMPSAT/EROS .rpc, ALOS RPC-*.txt, or an rfm .json model; a GDAL\n"
      "virtual file (/vsizip/a.zip/x.RPB, /vsicurl/...), or '-' for standard input (the\n"
      "format is told from the content).",
      {{"Options",
        {flag({"--json"}, "print JSON (docs/cli.md) instead of text"),
         flag({"-q", "--quiet"},
              "accepted for symmetry with the other commands: info prints only what it is "
              "asked for")}}},
      ""};
  return spec;
}

int run_info(const ParsedArgs& args) {
  const std::vector<std::string>& pos = args.positionals();
  if (pos.size() != 1) throw UsageError("expected exactly one SOURCE");
  const std::string source = input_path(pos[0], StandardInputKind::Model, "SOURCE");
  RfmModel model = read_model(source);
  model.source_path = display_name(model.source_path);
  const ModelDescription d = describe_model(model);
  const std::string out = args.flag("--json") ? description_to_json(d) : description_to_text(d);
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace rfm::cli

RFM_REGISTER_COMMAND(info, "info", "describe an RPC/RFM model (variant, domain, footprint)",
                     {&rfm::cli::info_spec, &rfm::cli::run_info});
