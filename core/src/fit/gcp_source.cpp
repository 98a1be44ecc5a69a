#include "rfm/fit/gcp_source.hpp"

#include <cmath>

#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {
namespace {

// The checks a file reader makes on every point, for points given in memory.
void check_given_points(const Gcps& gcps, const GcpReadOptions& read) {
  for (const Gcp& g : gcps) {
    const FitPoint& p = g.point;
    if (!std::isfinite(p.col) || !std::isfinite(p.row) || !std::isfinite(p.lon) ||
        !std::isfinite(p.lat) || !std::isfinite(p.height))
      throw Error(ErrorKind::InvalidContent, g.location, "expected finite numbers");
    const std::optional<ImageBox>& box = read.image_box;
    if (box && !read.allow_outside &&
        (p.col < box->min_col || p.col > box->max_col || p.row < box->min_row ||
         p.row > box->max_row))
      throw Error(ErrorKind::InvalidContent, g.location,
                  "image point (" + format_double(p.col) + ", " + format_double(p.row) +
                      ") is outside the image (" + format_double(box->min_col) + ".." +
                      format_double(box->max_col) + " x " + format_double(box->min_row) + ".." +
                      format_double(box->max_row) + ")");
  }
}

}  // namespace

GcpSplit read_gcp_source(const GcpSource& source) {
  Gcps gcps;
  if (source.points) {
    gcps = *source.points;
    for (Gcp& g : gcps) g.location = g.location.with_file(source.path);
    check_given_points(gcps, source.read);
  } else {
    gcps = read_gcps(source.path, source.read);
  }
  if (source.check_fraction > 0.0) withhold_check_points(gcps, source.check_fraction);
  GcpSplit split;
  split.read = gcps.size();
  split_gcps(gcps, split.control, split.check);
  return split;
}

}  // namespace rfm
