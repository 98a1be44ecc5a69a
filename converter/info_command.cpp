// rfm info SOURCE [--json]: what a model is and where it is valid.
#include <cstdio>

#include "arguments.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/model_description.hpp"

namespace {

int run_info(const std::vector<std::string>& argv) {
  rfm::cli::Arguments args(argv);
  if (args.flag({"--help", "-h"})) {
    std::printf(
        "Usage: rfm info SOURCE [--json]\n\n"
        "Describes the RFM/RPC read from SOURCE: variant (order, denominator), normalization,\n"
        "validity domain, footprint (image corners on the ground at the lowest and highest\n"
        "height), ERR_BIAS/ERR_RAND, the format it was read from, and warnings (e.g. a\n"
        "denominator that changes sign inside the domain).\n\n"
        "SOURCE: any GDAL dataset with RPC metadata, .RPB, *_RPC.TXT, DIMAP RPC_*.XML,\n"
        "DigitalGlobe .XML, KOMPSAT/EROS .rpc, ALOS RPC-*.txt, or an rfm .json model.\n\n"
        "  --json   print JSON (docs/cli.md) instead of text\n");
    return 0;
  }
  const bool json = args.flag({"--json"});
  const std::vector<std::string> pos = args.positionals();
  if (pos.size() != 1) throw rfm::cli::UsageError("expected exactly one SOURCE");
  const rfm::RfmModel model = rfm::read_model(pos[0]);
  const rfm::ModelDescription d = rfm::describe_model(model);
  const std::string out = json ? rfm::description_to_json(d) : rfm::description_to_text(d);
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(info, "info", "describe an RPC/RFM model (variant, domain, footprint)",
                     &run_info);
