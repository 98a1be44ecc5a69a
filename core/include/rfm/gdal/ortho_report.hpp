// The JSON summary of an orthorectification, the object `rfm ortho --json`
// prints and the Python module returns: the output grid and the work done.
#pragma once

#include <string>

#include "rfm/gdal/orthorectify.hpp"

namespace rfm {

/// {"output", "width", "height", "geotransform", "points", "exact_points"}
/// and, for a warped VRT, "vrt_transformer", else "warp_kernel" (and
/// "warp_kernel_reason" when GDAL's warper ran), on one line (no newline at
/// the end).
std::string ortho_result_json(const OrthoResult& result, const std::string& output_path);

}  // namespace rfm
