#include "support/gdal_oracle.hpp"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal.h>
#include <gdal_alg.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rfm::test {

namespace {
struct GdalInit {
  GdalInit() { GDALAllRegister(); }
};
const GdalInit gdal_init;
}  // namespace

GdalRpcOracle::GdalRpcOracle(const KeyValues& rpc_domain, std::vector<std::string> options) {
  char** md = nullptr;
  for (const auto& [k, v] : rpc_domain) md = CSLSetNameValue(md, k.c_str(), v.c_str());
  GDALRPCInfoV2 info;
  const int ok = GDALExtractRPCInfoV2(md, &info);
  CSLDestroy(md);
  if (!ok) throw std::runtime_error("GDALExtractRPCInfoV2 refused the RPC domain");
  char** opts = nullptr;
  for (const std::string& o : options) opts = CSLAddString(opts, o.c_str());
  transformer_ = GDALCreateRPCTransformerV2(&info, FALSE, 0.0, opts);
  CSLDestroy(opts);
  if (!transformer_) throw std::runtime_error("GDALCreateRPCTransformerV2 failed");
}

GdalRpcOracle::~GdalRpcOracle() {
  if (transformer_) GDALDestroyRPCTransformer(transformer_);
}

bool GdalRpcOracle::ground_to_image(const GroundPoint& g, ImagePoint& out) const {
  double x = g.lon, y = g.lat, z = g.height;
  int ok = 0;
  GDALRPCTransform(transformer_, TRUE, 1, &x, &y, &z, &ok);
  out = {x, y};
  return ok != 0;
}

bool GdalRpcOracle::image_to_ground(const ImagePoint& p, double height, GroundPoint& out) const {
  double x = p.col, y = p.row, z = height;
  int ok = 0;
  GDALRPCTransform(transformer_, FALSE, 1, &x, &y, &z, &ok);
  out = {x, y, height};
  return ok != 0;
}

KeyValues gdal_rpc_domain(const std::string& dataset_path) {
  GDALDatasetH ds = GDALOpen(dataset_path.c_str(), GA_ReadOnly);
  if (!ds) throw std::runtime_error("GDAL cannot open " + dataset_path);
  KeyValues kv;
  char** md = GDALGetMetadata(ds, "RPC");
  for (char** it = md; it && *it; ++it) {
    char* key = nullptr;
    const char* value = CPLParseNameValue(*it, &key);
    if (key && value) kv.emplace_back(key, value);
    CPLFree(key);
  }
  GDALClose(ds);
  return kv;
}

void write_blank_geotiff(const std::string& path, int width, int height) {
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  GDALDatasetH ds = GDALCreate(drv, path.c_str(), width, height, 1, GDT_Byte, nullptr);
  if (!ds) throw std::runtime_error("cannot create " + path);
  GDALClose(ds);
}

std::optional<double> max_axis_difference(const GdalRpcOracle& gdal, const FitPoints& points) {
  double worst = 0.0;
  for (const FitPoint& p : points) {
    ImagePoint q;
    if (!gdal.ground_to_image({p.lon, p.lat, p.height}, q)) return std::nullopt;
    worst = std::max({worst, std::fabs(q.col - p.col), std::fabs(q.row - p.row)});
  }
  return worst;
}

}  // namespace rfm::test
