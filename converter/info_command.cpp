// rfm info SOURCE [--json | --geojson]: what a model is, where it is valid,
// and where its image lies on the ground.
#include <cstdio>
#include <optional>

#include "option_table.hpp"
#include "rfm/formats/model_image.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/footprint_geojson.hpp"
#include "rfm/model/model_description.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& info_spec() {
  static const CommandSpec spec{
      "info",
      {"SOURCE [--json | --geojson]"},
      "Describes the RFM/RPC read from SOURCE: variant (order, denominator), normalization,\n"
      "validity domain, footprint (the image corners on the ground at the lowest and highest\n"
      "height), ERR_BIAS/ERR_RAND, the format it was read from, and warnings (e.g. a\n"
      "denominator that changes sign inside the domain, a validity box that encloses no\n"
      "area). When SOURCE is an image (a GDAL dataset with an RPC), the footprint is that of\n"
      "the image, its size read from the dataset; otherwise that of the model's image\n"
      "validity box or, without one, of its normalization box.\n\n"
      "SOURCE: any GDAL dataset with RPC metadata, .RPB, *_RPC.TXT, DIMAP RPC_*.XML,\n"
      "DigitalGlobe .XML, KOMPSAT/EROS .rpc, ALOS RPC-*.txt, or an rfm .json model; a GDAL\n"
      "virtual file (/vsizip/a.zip/x.RPB, /vsicurl/...), or '-' for standard input (the\n"
      "format is told from the content).",
      {{"Options",
        {flag({"--json"}, "print JSON (docs/cli.md) instead of text"),
         flag({"--geojson"},
              "print the footprint as a GeoJSON FeatureCollection (RFC 7946: a Polygon per "
              "height, a MultiPolygon where it crosses the antimeridian); warnings go to "
              "standard error"),
         flag({"-q", "--quiet"},
              "accepted for symmetry with the other commands: info prints only what it is "
              "asked for")}}},
      ""};
  return spec;
}

int run_info(const ParsedArgs& args) {
  const std::vector<std::string>& pos = args.positionals();
  if (pos.size() != 1) throw UsageError("expected exactly one SOURCE");
  if (args.flag("--json") && args.flag("--geojson"))
    throw UsageError("--json and --geojson do not go together: choose one output");
  const std::string source = input_path(pos[0], StandardInputKind::Model, "SOURCE");
  RfmModel model = read_model(source);
  const std::optional<ImageBox> image = image_box_of_model_source(model);
  model.source_path = display_name(model.source_path);
  const ModelDescription d = describe_model(model, image);
  if (args.flag("--geojson")) {
    const std::string out = footprints_to_geojson(d.footprints, d.source_path, d.ground_crs);
    for (const std::string& w : d.warnings)
      std::fprintf(stderr, "rfm info: warning: %s\n", w.c_str());
    std::fputs(out.c_str(), stdout);
    return 0;
  }
  const std::string out = args.flag("--json") ? description_to_json(d) : description_to_text(d);
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace rfm::cli

RFM_REGISTER_COMMAND(info, "info", "describe an RPC/RFM model (variant, domain, footprint)",
                     {&rfm::cli::info_spec, &rfm::cli::run_info});
