// Where the GCPs of a GCP job come from (rfm fit --gcps, rfm refine): the
// file, how it is read (gcps/gcp_io.hpp) and the share withheld as check
// points.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "rfm/gcps/gcp_io.hpp"
#include "rfm/model/fit_point.hpp"

namespace rfm {

struct GcpSource {
  std::string path;
  /// How reports name the file; empty: path.
  std::string name;
  /// GCPs given in memory (e.g. arrays of a script) instead of the file:
  /// `path` then only names them in reports and errors; `read.image_box`
  /// bounds them as it bounds a file's points.
  std::optional<Gcps> points;
  GcpReadOptions read;
  /// This share of the control points becomes check points (a fixed-seed
  /// shuffle: the same file gives the same split); 0: only the file's.
  double check_fraction = 0.0;
};

/// The GCPs of a source, split.
struct GcpSplit {
  std::size_t read = 0;  ///< points in the file
  FitPoints control, check;
};

/// Reads the GCPs (rfm::Error naming the file, line and column for bad
/// files) or takes the given ones, withholds check points, splits them.
GcpSplit read_gcp_source(const GcpSource& source);

}  // namespace rfm
