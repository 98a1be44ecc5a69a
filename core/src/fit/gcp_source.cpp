#include "rfm/fit/gcp_source.hpp"

namespace rfm {

GcpSplit read_gcp_source(const GcpSource& source) {
  Gcps gcps = read_gcps(source.path, source.read);
  if (source.check_fraction > 0.0) withhold_check_points(gcps, source.check_fraction);
  GcpSplit split;
  split.read = gcps.size();
  split_gcps(gcps, split.control, split.check);
  return split;
}

}  // namespace rfm
