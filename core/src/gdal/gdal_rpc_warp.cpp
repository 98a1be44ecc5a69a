// GDAL's GenImgProj(RPC) for plain RPC00B models (gdal_rpc_warp.hpp).
#include "gdal/gdal_rpc_warp.hpp"

#include <cpl_error.h>
#include <cpl_minixml.h>
#include <cpl_string.h>
#include <ogr_spatialref.h>

#include <algorithm>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/gdal/wgs84_wkt.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "util/gdal_handles.hpp"

namespace rfm::gdal {

namespace {

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? m : "no message from GDAL";
}

// GDAL's RPC transformer options for the heights, then the caller's.
CPLStringList rpc_transformer_options(const HeightSource& heights,
                                      const std::vector<std::string>& extra) {
  CPLStringList o;
  if (heights.dem_path.empty()) {
    o.SetNameValue("RPC_HEIGHT", format_double(heights.constant).c_str());
  } else {
    o.SetNameValue("RPC_DEM", heights.dem_path.c_str());
    o.SetNameValue("RPC_DEMINTERPOLATION", "bilinear");
    if (heights.dem.fallback_height)
      o.SetNameValue("RPC_DEM_MISSING_VALUE", format_double(*heights.dem.fallback_height).c_str());
    if (heights.dem.assume_ellipsoidal) o.SetNameValue("RPC_DEM_APPLY_VDATUM_SHIFT", "FALSE");
  }
  for (const std::string& kv : extra) {
    char* key = nullptr;
    const char* value = CPLParseNameValue(kv.c_str(), &key);
    const detail::CplCharPtr owned(key);
    if (key && value) o.SetNameValue(key, value);
  }
  return o;
}

}  // namespace

std::string gdal_rpc_limitation(const RfmModel& model, const HeightSource& heights) {
  if (model.affine_correction) return "the model has an affine correction";
  if (!model.ground_crs.empty()) return "the model's ground CRS is not WGS 84";
  if (!is_plain_rpc00b(model)) return "the model is not a plain RPC00B model";
  if (heights.dem_path.empty()) return "";
  const DemOptions& d = heights.dem;
  if (d.interpolation != DemInterpolation::Bilinear) return "cubic DEM interpolation";
  if (d.band != 1) return "a DEM band other than the first";
  if (d.nodata) return "a DEM nodata value other than the band's";
  if (!d.vertical_crs.empty()) return "a vertical CRS given for the DEM";
  return "";
}

void* create_gdal_rpc_ortho_transformer(const RfmModel& model, const HeightSource& heights,
                                        const std::vector<std::string>& rpc_options,
                                        const std::string& target_wkt,
                                        const std::array<double, 6>& geotransform, double max_error,
                                        GDALTransformerFunc* function) {
  CPLStringList md;
  for (const auto& [key, value] : rpc_metadata_from_model(model))
    md.SetNameValue(key.c_str(), value.c_str());
  GDALRPCInfoV2 info;
  if (!GDALExtractRPCInfoV2(md.List(), &info))
    throw Error(ErrorKind::Unsupported, model.source_path,
                "GDAL does not read the model as RPC: " + last_gdal_error());
  CPLStringList options = rpc_transformer_options(heights, rpc_options);
  CPLXMLNode* rpc_xml = nullptr;
  {
    const detail::TransformerPtr rpc(GDALCreateRPCTransformerV2(&info, FALSE, 0.1, options.List()));
    if (!rpc)
      throw Error(ErrorKind::Unsupported,
                  heights.dem_path.empty() ? ErrorLocation(model.source_path)
                                           : ErrorLocation(heights.dem_path),
                  "GDAL cannot create its RPC transformer: " + last_gdal_error());
    rpc_xml = GDALSerializeTransformer(GDALRPCTransform, rpc.get());
  }
  if (!rpc_xml)
    throw Error(ErrorKind::Unsupported, {}, "GDAL cannot serialize its RPC transformer");
  // GenImgProj from lon/lat with an identity source geotransform, whose
  // source is then replaced by the RPC transformer: GDAL's own serialized
  // form of GenImgProj(METHOD=RPC), which the warped VRT stores.
  const std::string src_wkt = wgs84_wkt();
  double identity[6] = {0, 1, 0, 0, 0, 1};
  double gt[6];
  std::copy(geotransform.begin(), geotransform.end(), gt);
  CPLXMLTreeCloser tree(nullptr);
  {
    const detail::GenImgProjTransformerPtr genimg(
        GDALCreateGenImgProjTransformer3(src_wkt.c_str(), identity, target_wkt.c_str(), gt));
    if (genimg) tree.reset(GDALSerializeTransformer(GDALGenImgProjTransform, genimg.get()));
  }
  if (!tree) {
    CPLDestroyXMLNode(rpc_xml);
    throw Error(ErrorKind::Unsupported, {},
                "GDAL: cannot create the GenImgProj transformer: " + last_gdal_error());
  }
  for (const char* name : {"SrcGeoTransform", "SrcInvGeoTransform"})
    if (CPLXMLNode* n = CPLGetXMLNode(tree.get(), name)) {
      CPLRemoveXMLChild(tree.get(), n);
      const CPLXMLTreeCloser removed(n);
    }
  CPLXMLNode* src = CPLCreateXMLNode(nullptr, CXT_Element, "SrcRPCTransformer");
  CPLAddXMLChild(src, rpc_xml);
  src->psNext = tree->psChild;
  tree->psChild = src;
  GDALTransformerFunc func = nullptr;
  void* arg = nullptr;
  const CPLErr err = GDALDeserializeTransformer(tree.get(), &func, &arg);
  if (err != CE_None || !arg)
    throw Error(ErrorKind::Unsupported, {},
                "GDAL: cannot build GenImgProj with its RPC source: " + last_gdal_error());
  if (max_error > 0.0) {
    void* approx = GDALCreateApproxTransformer(func, arg, max_error);
    GDALApproxTransformerOwnsSubtransformer(approx, TRUE);
    arg = approx;
    func = GDALApproxTransform;
  }
  *function = func;
  return arg;
}

}  // namespace rfm::gdal
