// GDAL's own RPC transformer for a warp: GenImgProj with an RPC source
// (METHOD=RPC, RPC_HEIGHT or RPC_DEM), as gdalwarp -rpc builds it. A warped
// VRT holding it opens in any GDAL program and in QGIS without the plugin
// gdal_RFM.so. It is used only when it maps exactly as RfmTransformer does
// (gdal_rpc_limitation()). Internal header.
#pragma once

#include <gdal_alg.h>

#include <array>
#include <string>
#include <vector>

#include "rfm/model/rfm_model.hpp"
#include "rfm/transform/rfm_transformer.hpp"

namespace rfm::gdal {

/// Why GDAL's RPC transformer cannot hold `model` with `heights` (a short
/// reason, "the affine correction", ...); empty when it can: a plain RPC00B
/// model (is_plain_rpc00b) with a constant height, or a DEM read from its
/// first band, bilinear, with the DEM's own nodata and vertical CRS.
std::string gdal_rpc_limitation(const RfmModel& model, const HeightSource& heights);

/// GDAL's GenImgProj (dst pixel <-> src pixel) with GDAL's RPC transformer
/// as source, the reprojection from lon/lat to `target_wkt` and the output
/// `geotransform`; wrapped in GDAL's ApproxTransformer when max_error > 0.
/// `rpc_options` are added to the RPC transformer options (RPC_DEM and
/// RPC_HEIGHT come from `heights`). Free with GDALDestroyTransformer.
void* create_gdal_rpc_ortho_transformer(const RfmModel& model, const HeightSource& heights,
                                        const std::vector<std::string>& rpc_options,
                                        const std::string& target_wkt,
                                        const std::array<double, 6>& geotransform, double max_error,
                                        GDALTransformerFunc* function);

}  // namespace rfm::gdal
