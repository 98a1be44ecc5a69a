// RfmTransformer as a GDAL transformer (GDALTransformerFunc with a
// GDALTransformerInfo "GTI2" header: transform, cleanup, serialize,
// create-similar), its XML form, and RFMApproxTransformer, an approximation
// with a checked error for warps. `rfm ortho` and the plugin gdal_RFM.so both
// use this glue; the plugin only registers the deserializers.
//
// XML (the element GDAL's GenImgProjTransformer nests as
// <SrcRFMTransformer><RFMTransformer>...; docs/plugin.md):
//   <RFMTransformer>
//     <Model>the model as rfm-model JSON</Model>
//     <Height>constant height, metres</Height>
//     <DEM>path</DEM> <DEMInterpolation>bilinear|cubic</DEMInterpolation>
//     <DEMBand/> <DEMFallbackHeight/> <DEMNoData/> <DEMVerticalCRS/>
//     <DEMAssumeEllipsoidal/> <RatioX/> <RatioY/> <PixelTolerance/>
//   </RFMTransformer>
//   <RFMApproxTransformer>
//     <MaxError>px</MaxError> <KnotSpacing>n</KnotSpacing> <TerrainMode>0|1</TerrainMode>
//     <BaseTransformer>any serialized GDAL transformer</BaseTransformer>
//   </RFMApproxTransformer>
#pragma once

#include <cpl_minixml.h>
#include <gdal_alg.h>

#include <memory>

#include "rfm/transform/rfm_transformer.hpp"

namespace rfm::gdal {

constexpr const char* kTransformerElement = "RFMTransformer";
constexpr const char* kApproxElement = "RFMApproxTransformer";

/// A GDAL transformer handle owning `t`; free with GDALDestroyTransformer.
void* create_transformer(std::unique_ptr<RfmTransformer> t);
/// The GDALTransformerFunc of create_transformer() handles.
int transform(void* arg, int dst_to_src, int n, double* x, double* y, double* z, int* success);
/// The RfmTransformer behind a handle of create_transformer(); nullptr when
/// `arg` is not one.
const RfmTransformer* transformer_of(void* arg);

/// The <RFMTransformer> element (caller owns it: CPLDestroyXMLNode).
CPLXMLNode* serialize(const RfmTransformer& t);
/// Builds the transformer back; throws rfm::Error naming the element. Every
/// value is checked for type and range (a VRT may come from anywhere; see
/// docs/plugin.md for the ranges).
std::unique_ptr<RfmTransformer> deserialize(const CPLXMLNode* node);

struct ApproxOptions {
  /// Largest distance (output pixels of `base`) between the approximation
  /// and the exact mapping that is accepted; the midpoint of every interval
  /// is checked against half of it.
  double max_error = 0.01;
  /// Exact points are computed at least every this many points of a row.
  int knot_spacing = 16;
  /// When the base is GenImgProj with an RFMTransformer source: interpolate
  /// the RFM's value and height derivative and take every pixel's height
  /// from the DEM (terrain mode), so that DEM cell edges need no extra
  /// exact points. Checked the same way; about 4x closer to the exact
  /// mapping, but slower as long as a DEM sample costs more than an RFM
  /// evaluation. XML: <TerrainMode>1</TerrainMode>.
  bool terrain = false;
};

/// Approximates `base` along rows of evenly spaced points (what GDAL's warp
/// kernel passes): exact values every knot_spacing points, linear in between,
/// each interval checked at its midpoint and split until it passes; any other
/// point set is transformed exactly. Takes ownership of `base_arg`.
void* create_approx_transformer(GDALTransformerFunc base, void* base_arg, ApproxOptions options);
/// The options of an <RFMApproxTransformer> element, every value checked
/// (MaxError 0..1e6, KnotSpacing 1..4096, TerrainMode a boolean); throws
/// rfm::Error naming the element.
ApproxOptions deserialize_approx_options(const CPLXMLNode* node);
int approx_transform(void* arg, int dst_to_src, int n, double* x, double* y, double* z,
                     int* success);

/// Counters of the approximation (all approx transformers of the process),
/// for the benchmark: points asked for and exact evaluations done.
struct ApproxCounters {
  unsigned long long points = 0, exact = 0;
};
ApproxCounters approx_counters();

/// Registers the RFMTransformer and RFMApproxTransformer deserializers with
/// GDAL (GDALRegisterTransformDeserializer), once per process.
void register_deserializers();

}  // namespace rfm::gdal
