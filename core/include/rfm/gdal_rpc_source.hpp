// Any GDAL dataset as an RPC source: the "RPC" metadata domain GDAL builds
// for it (GeoTIFF RPC tag, NITF RPC00B TRE, VRT metadata, PAM .aux.xml, and
// the sidecars GDAL's metadata readers find: .RPB, _RPC.TXT, RPC_*.XML, ...).
// The model is exactly what `gdalwarp -rpc` uses for that dataset.
#pragma once

#include <string>

#include "rfm/rfm_model.hpp"
#include "rfm/rpc_metadata.hpp"

namespace rfm {

/// Registers GDAL's drivers once (thread-safe); every entry point that opens
/// datasets calls it.
void ensure_gdal_registered();

/// The RPC domain of the dataset at PATH, opened read-only. Empty when the
/// dataset has none. Throws rfm::Error naming PATH (and GDAL's message) when
/// GDAL cannot open it.
KeyValues read_gdal_rpc_domain(const std::string& path);

/// The model from the dataset's RPC domain (source_format "GDAL_<driver>", e.g. "GDAL_GTiff").
/// Throws rfm::Error naming PATH when GDAL cannot open it or when the dataset
/// carries no RPC.
RfmModel read_gdal_rpc_model(const std::string& path);

}  // namespace rfm
