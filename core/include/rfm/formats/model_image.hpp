// The image a model was read with: a model read from a GDAL raster (an image
// carrying its RPC: GeoTIFF tag, NITF RPC00B, VRT, ... ; source_format
// "GDAL_<driver>") describes that raster, whose size is the image's. What
// `rfm info` takes the footprint of (model_description.hpp).
#pragma once

#include <optional>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// (0, width, 0, height) of the raster at model.source_path when the model
/// was read from a GDAL raster; std::nullopt for a model file without its
/// image (.RPB, _RPC.TXT, DIMAP XML, JSON, ...) or when GDAL no longer
/// opens the raster.
std::optional<ImageBox> image_box_of_model_source(const RfmModel& model);

}  // namespace rfm
