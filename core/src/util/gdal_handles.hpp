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
#include <gdal.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdalwarper.h>

#include <memory>

namespace rfm::detail {

struct CplFreeDeleter {
  void operator()(void* p) const { CPLFree(p); }
};
/// A string GDAL allocated and the caller must CPLFree (WKT exports, ...).
using CplCharPtr = std::unique_ptr<char, CplFreeDeleter>;

/// Takes ownership of a dataset handle from GDAL's C API (GDALOpen...).
inline GDALDatasetUniquePtr own_dataset(GDALDatasetH handle) {
  return GDALDatasetUniquePtr(GDALDataset::FromHandle(handle));
}
/// The C handle of an owned dataset.
inline GDALDatasetH handle_of(const GDALDatasetUniquePtr& dataset) {
  return GDALDataset::ToHandle(dataset.get());
}

/// A transformer argument of GDALCreate*Transformer (GDALDestroyTransformer).
struct TransformerDeleter {
  void operator()(void* transformer) const {
    if (transformer) GDALDestroyTransformer(transformer);
  }
};
using TransformerPtr = std::unique_ptr<void, TransformerDeleter>;

/// GDALDestroyGenImgProjTransformer, for the GenImgProj handle itself.
struct GenImgProjTransformerDeleter {
  void operator()(void* transformer) const {
    if (transformer) GDALDestroyGenImgProjTransformer(transformer);
  }
};
using GenImgProjTransformerPtr = std::unique_ptr<void, GenImgProjTransformerDeleter>;

struct WarpOptionsDeleter {
  void operator()(GDALWarpOptions* options) const {
    if (options) GDALDestroyWarpOptions(options);
  }
};
using WarpOptionsPtr = std::unique_ptr<GDALWarpOptions, WarpOptionsDeleter>;

struct WarpOperationDeleter {
  void operator()(void* operation) const {
    if (operation) GDALDestroyWarpOperation(static_cast<GDALWarpOperationH>(operation));
  }
};
using WarpOperationPtr = std::unique_ptr<void, WarpOperationDeleter>;

}  // namespace rfm::detail
