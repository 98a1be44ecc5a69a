// Any GDAL dataset as an RPC source: the "RPC" metadata domain GDAL builds
// for it (GeoTIFF RPC tag, NITF RPC00B TRE, VRT metadata, PAM .aux.xml, and
// the sidecars GDAL's metadata readers find: .RPB, _RPC.TXT, RPC_*.XML, ...).
// The model is exactly what `gdalwarp -rpc` uses for that dataset.
#pragma once

#include <gdal.h>

#include <optional>
#include <string>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Registers GDAL's drivers once (thread-safe); every entry point that opens
/// datasets calls it.
void ensure_gdal_registered();

/// The RPC domain of an open dataset (empty when it has none); GDAL's
/// messages while building it are captured, not printed.
KeyValues rpc_domain_of(GDALDatasetH dataset);

/// The RPC domain of the dataset at PATH, opened read-only. Empty when the
/// dataset has none. Throws rfm::Error naming PATH (and GDAL's message) when
/// GDAL cannot open it: ErrorKind::InvalidContent for a local file no driver
/// reads, ErrorKind::Io otherwise.
KeyValues read_gdal_rpc_domain(const std::string& path);

/// The model from the dataset's RPC domain (source_format "GDAL_<driver>", e.g. "GDAL_GTiff").
/// Throws rfm::Error naming PATH when GDAL cannot open it (as
/// read_gdal_rpc_domain), when the dataset carries no RPC
/// (ErrorKind::NotAModel), or when the RPC domain breaks its rules
/// (ErrorKind::InvalidContent).
RfmModel read_gdal_rpc_model(const std::string& path);

/// read_gdal_rpc_model, but std::nullopt when no GDAL driver opens PATH, so
/// that the caller can say which formats it expected instead.
std::optional<RfmModel> read_gdal_rpc_model_if_gdal_opens(const std::string& path);

/// The RPC domain of a GDAL PAM file (IMAGE.aux.xml, <PAMDataset> root),
/// read without the image: what attach_model(..., AttachAs::Aux) writes.
/// source_format "PAM_AUX_XML". Throws rfm::Error naming PATH when the file
/// is not a PAM document or holds no RPC domain (ErrorKind::NotAModel).
RfmModel read_pam_rpc_model(const std::string& path);

}  // namespace rfm
