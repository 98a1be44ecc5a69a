// Command-line options shared by `rfm fit --gcps` and `rfm refine`: where the
// GCPs come from and how they are read (docs/gcps.md).
#pragma once

#include <optional>
#include <string>

#include "option_table.hpp"
#include "rfm/fit/gcp_source.hpp"
#include "rfm/gcps/gcp_io.hpp"

namespace rfm::cli {

struct GcpCommandOptions {
  std::string path;  ///< --gcps (for '-', the in-memory copy of standard input)
  GcpReadOptions read;
  double check_fraction = 0.0;       ///< --check-fraction
  double outlier_threshold = 3.0;    ///< --outlier-threshold (0: off)
  std::optional<std::string> image;  ///< --image: its size bounds the GCPs
};

/// --gcps, --gcp-srs, --dem, --geoid, --pixel-convention, --image,
/// --allow-outside, --check-fraction and --outlier-threshold.
const OptionGroup& gcp_option_group();

/// The GCP options of `args` (UsageError when --gcps is missing or a value
/// is out of range); `--gcps -` reads the GCPs from standard input.
GcpCommandOptions gcp_options_from(const ParsedArgs& args);

/// Where the library's GCP jobs read the GCPs from (rfm/fit/gcp_source.hpp).
GcpSource gcp_source(const GcpCommandOptions& o);

/// The first line of the text reports of fit --gcps and refine: "N GCPs
/// read from FILE: C control, K check".
void print_gcp_counts(const GcpSplit& gcps, const std::string& gcps_name);

}  // namespace rfm::cli
