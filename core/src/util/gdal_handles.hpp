// Owners for the GDAL and OGR handles the library opens, so that every path
// out of a function (errors included) closes them. GDAL 3.6 ships owners for
// datasets (GDALDatasetUniquePtr), XML trees (CPLXMLTreeCloser), string lists
// (CPLStringList) and error-handler scopes (CPLErrorHandlerPusher); this
// header adds the ones it lacks (its CPLCharUniquePtr is only declared when
// GDAL itself is compiled) and the glue between C handles and those owners.
// Internal header.
#pragma once

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdalwarper.h>

#include <memory>

namespace rfm::detail {

/// A deleter that hands a non-null handle to GDAL's `destroy` function.
template <auto destroy>
struct DestroyWith {
  template <class Handle>
  void operator()(Handle* handle) const {
    if (handle) destroy(handle);
  }
};

/// A string GDAL allocated and the caller must CPLFree (WKT exports, ...).
using CplCharPtr = std::unique_ptr<char, DestroyWith<VSIFree>>;
/// A transformer argument of GDALCreate*Transformer.
using TransformerPtr = std::unique_ptr<void, DestroyWith<GDALDestroyTransformer>>;
/// The GenImgProj handle itself.
using GenImgProjTransformerPtr =
    std::unique_ptr<void, DestroyWith<GDALDestroyGenImgProjTransformer>>;
using WarpOptionsPtr = std::unique_ptr<GDALWarpOptions, DestroyWith<GDALDestroyWarpOptions>>;
using WarpOperationPtr = std::unique_ptr<void, DestroyWith<GDALDestroyWarpOperation>>;
/// A file opened through GDAL's virtual file system (VSIFOpenL).
using VsiFilePtr = std::unique_ptr<VSILFILE, DestroyWith<VSIFCloseL>>;

/// Takes ownership of a dataset handle from GDAL's C API (GDALOpen...).
inline GDALDatasetUniquePtr own_dataset(GDALDatasetH handle) {
  return GDALDatasetUniquePtr(GDALDataset::FromHandle(handle));
}
/// The C handle of an owned dataset.
inline GDALDatasetH handle_of(const GDALDatasetUniquePtr& dataset) {
  return GDALDataset::ToHandle(dataset.get());
}

}  // namespace rfm::detail
