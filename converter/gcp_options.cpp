#include "gcp_options.hpp"

#include <cstdio>

#include "error_output.hpp"
#include "rfm/util/error.hpp"
#include "standard_input.hpp"

namespace rfm::cli {

const OptionGroup& gcp_option_group() {
  static const OptionGroup group{
      "GCP options",
      {text({"--gcps"}, "FILE",
            "GCPs: CSV (.csv/.txt, header col,row or pixel,line and lon,lat[,h] or x,y[,z]; "
            "optional id, sigma, check), QGIS georeferencer .points, orthority .geojson, or any "
            "GDAL dataset with GCPs (docs/gcps.md); '-' reads a CSV (or GeoJSON) from standard "
            "input"),
       text({"--gcp-srs"}, "CRS",
            "CRS of the GCP ground coordinates (x,y,z CSV; overrides the file's); heights must "
            "end up ellipsoidal"),
       text({"--dem"}, "DEM",
            "heights for GCPs without one (ellipsoidal; a DEM with a vertical CRS is converted by "
            "PROJ)"),
       text({"--geoid"}, "CRS", "vertical CRS of a DEM that does not declare one (EPSG:5773)"),
       choice({"--pixel-convention"}, "", {"corner", {"center", {"centre"}}},
              "override the file's pixel convention"),
       text({"--image"}, "IMAGE", "the image: GCPs outside it are an error"),
       flag({"--allow-outside"}, "accept GCPs outside the image"),
       number({"--check-fraction"}, "F", "withhold this share of the GCPs as check points"),
       number({"--outlier-threshold"}, "PX",
              "remove GCPs whose residual exceeds PX, worst first (default 3; 0 disables)")}};
  return group;
}

GcpCommandOptions gcp_options_from(const ParsedArgs& a) {
  GcpCommandOptions o;
  const std::optional<std::string> gcps = a.value("--gcps");
  if (!gcps) throw UsageError("--gcps FILE is required");
  if (auto s = a.value("--gcp-srs")) o.read.srs = *s;
  if (auto d = a.value("--dem")) o.read.dem_path = *d;
  if (auto g = a.value("--geoid")) o.read.dem.vertical_crs = *g;
  if (auto p = a.value("--pixel-convention"))
    o.read.pixel_convention = pixel_convention_from_string(*p);
  o.image = a.value("--image");
  o.read.allow_outside = a.flag("--allow-outside");
  if (auto f = a.number("--check-fraction")) {
    if (!(*f >= 0.0 && *f < 1.0)) throw UsageError("--check-fraction expects a number in [0, 1)");
    o.check_fraction = *f;
  }
  if (auto t = a.number("--outlier-threshold")) {
    if (*t < 0.0) throw UsageError("--outlier-threshold expects pixels >= 0 (0 disables)");
    o.outlier_threshold = *t;
  }
  if (o.image) o.read.image_box = image_box_of_image(*o.image);
  o.path = input_path(*gcps, StandardInputKind::GcpTable, "--gcps");
  return o;
}

GcpSource gcp_source(const GcpCommandOptions& o) {
  GcpSource s;
  s.path = o.path;
  s.name = display_name(o.path);
  s.read = o.read;
  s.check_fraction = o.check_fraction;
  return s;
}

void print_gcp_counts(const GcpSplit& gcps, const std::string& gcps_name) {
  std::printf("%zu GCPs read from %s: %zu control, %zu check\n", gcps.read, gcps_name.c_str(),
              gcps.control.size(), gcps.check.size());
}

}  // namespace rfm::cli
