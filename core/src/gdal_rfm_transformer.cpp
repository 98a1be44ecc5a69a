// The GDAL glue of RfmTransformer: C callbacks, XML, the checked
// approximation and the deserializer registration (gdal_rfm_transformer.hpp).
#include "rfm/gdal_rfm_transformer.hpp"

#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_alg_priv.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <vector>

#include "rfm/error.hpp"
#include "rfm/json_model_format.hpp"
#include "rfm/number_text.hpp"

namespace rfm::gdal {

namespace {

// Every GDAL transformer handle starts with GDALTransformerInfo.
struct RfmArg {
  GDALTransformerInfo info;
  RfmTransformer* transformer;
};

struct ApproxArg {
  GDALTransformerInfo info;
  GDALTransformerFunc base;
  void* base_arg;
  ApproxOptions options;
};

constexpr const char* kRfmClass = "RFMTransformer";
constexpr const char* kApproxClass = "RFMApproxTransformer";

std::atomic<unsigned long long> g_points{0}, g_exact{0};

void report(const std::exception& e) {
  CPLError(CE_Failure, CPLE_AppDefined, "%s", e.what());
}

std::string number(double v) {
  return CPLSPrintf("%.17g", v);
}

void add_value(CPLXMLNode* parent, const char* name, const std::string& value) {
  CPLCreateXMLElementAndValue(parent, name, value.c_str());
}

// ---- RFMTransformer callbacks ----------------------------------------------

void rfm_cleanup(void* arg) {
  auto* a = static_cast<RfmArg*>(arg);
  delete a->transformer;
  delete a;
}

CPLXMLNode* rfm_serialize(void* arg) {
  try {
    return serialize(*static_cast<RfmArg*>(arg)->transformer);
  } catch (const std::exception& e) {
    report(e);
    return nullptr;
  }
}

void* rfm_create_similar(void* arg, double ratio_x, double ratio_y) {
  try {
    return create_transformer(static_cast<RfmArg*>(arg)->transformer->similar(ratio_x, ratio_y));
  } catch (const std::exception& e) {
    report(e);
    return nullptr;
  }
}

void* rfm_deserialize(CPLXMLNode* node) {
  try {
    return create_transformer(deserialize(node));
  } catch (const std::exception& e) {
    report(e);
    return nullptr;
  }
}

// ---- RFMApproxTransformer callbacks ----------------------------------------

void approx_cleanup(void* arg) {
  auto* a = static_cast<ApproxArg*>(arg);
  if (a->base_arg) GDALDestroyTransformer(a->base_arg);
  delete a;
}

CPLXMLNode* approx_serialize(void* arg) {
  auto* a = static_cast<ApproxArg*>(arg);
  CPLXMLNode* base = GDALSerializeTransformer(a->base, a->base_arg);
  if (!base) return nullptr;
  CPLXMLNode* node = CPLCreateXMLNode(nullptr, CXT_Element, kApproxElement);
  add_value(node, "MaxError", number(a->options.max_error));
  add_value(node, "KnotSpacing", std::to_string(a->options.knot_spacing));
  CPLXMLNode* container = CPLCreateXMLNode(node, CXT_Element, "BaseTransformer");
  CPLAddXMLChild(container, base);
  return node;
}

void* approx_create_similar(void* arg, double ratio_x, double ratio_y) {
  auto* a = static_cast<ApproxArg*>(arg);
  // GDALCreateSimilarTransformer is not exported; do what it does.
  auto* info = static_cast<GDALTransformerInfo*>(a->base_arg);
  if (std::memcmp(info->abySignature, GDAL_GTI2_SIGNATURE, 4) != 0 || !info->pfnCreateSimilar) {
    CPLError(CE_Failure, CPLE_NotSupported, "%s: the base transformer cannot create a similar one",
             kApproxClass);
    return nullptr;
  }
  void* base = info->pfnCreateSimilar(a->base_arg, ratio_x, ratio_y);
  if (!base) return nullptr;
  return create_approx_transformer(a->base, base, a->options);
}

double parse_number(const CPLXMLNode* node, const char* element, const char* where) {
  const char* text = CPLGetXMLValue(node, element, nullptr);
  const std::optional<double> v = text ? parse_double(text) : std::nullopt;
  if (!v)
    throw Error(std::string(where) + ", element " + element,
                text ? std::string("expected a finite number, found '") + text + "'"
                     : std::string("missing"));
  return *v;
}

void* approx_deserialize(CPLXMLNode* node) {
  try {
    ApproxOptions o;
    o.max_error = parse_number(node, "MaxError", kApproxElement);
    if (CPLGetXMLValue(node, "KnotSpacing", nullptr))
      o.knot_spacing = static_cast<int>(parse_number(node, "KnotSpacing", kApproxElement));
    if (!(o.max_error >= 0.0) || o.knot_spacing < 1)
      throw Error(std::string(kApproxElement),
                  "MaxError must be >= 0 and KnotSpacing a positive integer");
    const CPLXMLNode* container = CPLGetXMLNode(node, "BaseTransformer");
    const CPLXMLNode* child = container ? container->psChild : nullptr;
    while (child && child->eType != CXT_Element) child = child->psNext;
    if (!child)
      throw Error(std::string(kApproxElement) + ", element BaseTransformer",
                  "missing the base transformer");
    GDALTransformerFunc func = nullptr;
    void* base = nullptr;
    if (GDALDeserializeTransformer(const_cast<CPLXMLNode*>(child), &func, &base) != CE_None ||
        !base)
      return nullptr;  // GDAL reported why
    return create_approx_transformer(func, base, o);
  } catch (const std::exception& e) {
    report(e);
    return nullptr;
  }
}

// Is (x, y, z) a row of evenly spaced points at one y and z?
bool regular_row(int n, const double* x, const double* y, const double* z, double& dx) {
  if (n < 5) return false;
  dx = (x[n - 1] - x[0]) / (n - 1);
  const double tol = 1e-9 * (std::fabs(dx) + std::fabs(x[0]) + 1.0);
  for (int i = 0; i < n; ++i) {
    if (y[i] != y[0] || (z && z[i] != z[0])) return false;
    if (std::fabs(x[i] - (x[0] + i * dx)) > tol) return false;
  }
  return std::isfinite(dx) && std::isfinite(y[0]);
}

}  // namespace

void* create_transformer(std::unique_ptr<RfmTransformer> t) {
  auto* a = new RfmArg{};
  std::memcpy(a->info.abySignature, GDAL_GTI2_SIGNATURE, strlen(GDAL_GTI2_SIGNATURE));
  a->info.pszClassName = kRfmClass;
  a->info.pfnTransform = transform;
  a->info.pfnCleanup = rfm_cleanup;
  a->info.pfnSerialize = rfm_serialize;
  a->info.pfnCreateSimilar = rfm_create_similar;
  a->transformer = t.release();
  return a;
}

const RfmTransformer* transformer_of(void* arg) {
  auto* info = static_cast<GDALTransformerInfo*>(arg);
  if (!info || std::memcmp(info->abySignature, GDAL_GTI2_SIGNATURE, 4) != 0 ||
      info->pszClassName != kRfmClass)
    return nullptr;
  return static_cast<RfmArg*>(arg)->transformer;
}

int transform(void* arg, int dst_to_src, int n, double* x, double* y, double* z, int* success) {
  try {
    static_cast<RfmArg*>(arg)->transformer->transform(
        dst_to_src != 0, static_cast<std::size_t>(n < 0 ? 0 : n), x, y, z, success);
    return TRUE;
  } catch (const std::exception& e) {
    report(e);
    for (int i = 0; i < n; ++i) success[i] = 0;
    return FALSE;
  }
}

CPLXMLNode* serialize(const RfmTransformer& t) {
  const RfmTransformerOptions& o = t.options();
  CPLXMLNode* node = CPLCreateXMLNode(nullptr, CXT_Element, kTransformerElement);
  add_value(node, "Model", format_json_model(t.model()));
  add_value(node, "Height", number(o.heights.constant));
  if (!o.heights.dem_path.empty()) {
    const DemOptions& d = o.heights.dem;
    add_value(node, "DEM", o.heights.dem_path);
    add_value(node, "DEMInterpolation",
              d.interpolation == DemInterpolation::Cubic ? "cubic" : "bilinear");
    add_value(node, "DEMBand", std::to_string(d.band));
    if (d.fallback_height) add_value(node, "DEMFallbackHeight", number(*d.fallback_height));
    if (d.nodata) add_value(node, "DEMNoData", number(*d.nodata));
    if (!d.vertical_crs.empty()) add_value(node, "DEMVerticalCRS", d.vertical_crs);
    if (d.assume_ellipsoidal) add_value(node, "DEMAssumeEllipsoidal", "1");
  }
  add_value(node, "RatioX", number(o.ratio_x));
  add_value(node, "RatioY", number(o.ratio_y));
  add_value(node, "PixelTolerance", number(o.inverse.pixel_tolerance));
  return node;
}

std::unique_ptr<RfmTransformer> deserialize(const CPLXMLNode* node) {
  const std::string where = kTransformerElement;
  const char* json = CPLGetXMLValue(node, "Model", nullptr);
  if (!json) throw Error(where + ", element Model", "missing (the model as rfm-model JSON)");
  RfmModel model = parse_json_model(json, where + ", element Model");
  RfmTransformerOptions o;
  if (CPLGetXMLValue(node, "Height", nullptr))
    o.heights.constant = parse_number(node, "Height", kTransformerElement);
  if (const char* dem = CPLGetXMLValue(node, "DEM", nullptr)) {
    o.heights.dem_path = dem;
    DemOptions& d = o.heights.dem;
    const std::string interp = CPLGetXMLValue(node, "DEMInterpolation", "bilinear");
    if (EQUAL(interp.c_str(), "cubic"))
      d.interpolation = DemInterpolation::Cubic;
    else if (!EQUAL(interp.c_str(), "bilinear"))
      throw Error(where + ", element DEMInterpolation",
                  "expected bilinear or cubic, found '" + interp + "'");
    if (CPLGetXMLValue(node, "DEMBand", nullptr))
      d.band = static_cast<int>(parse_number(node, "DEMBand", kTransformerElement));
    if (CPLGetXMLValue(node, "DEMFallbackHeight", nullptr))
      d.fallback_height = parse_number(node, "DEMFallbackHeight", kTransformerElement);
    if (CPLGetXMLValue(node, "DEMNoData", nullptr))
      d.nodata = parse_number(node, "DEMNoData", kTransformerElement);
    d.vertical_crs = CPLGetXMLValue(node, "DEMVerticalCRS", "");
    d.assume_ellipsoidal = CPLTestBool(CPLGetXMLValue(node, "DEMAssumeEllipsoidal", "NO"));
  }
  if (CPLGetXMLValue(node, "RatioX", nullptr))
    o.ratio_x = parse_number(node, "RatioX", kTransformerElement);
  if (CPLGetXMLValue(node, "RatioY", nullptr))
    o.ratio_y = parse_number(node, "RatioY", kTransformerElement);
  if (CPLGetXMLValue(node, "PixelTolerance", nullptr))
    o.inverse.pixel_tolerance = parse_number(node, "PixelTolerance", kTransformerElement);
  return std::make_unique<RfmTransformer>(std::move(model), std::move(o));
}

void* create_approx_transformer(GDALTransformerFunc base, void* base_arg, ApproxOptions options) {
  auto* a = new ApproxArg{};
  std::memcpy(a->info.abySignature, GDAL_GTI2_SIGNATURE, strlen(GDAL_GTI2_SIGNATURE));
  a->info.pszClassName = kApproxClass;
  a->info.pfnTransform = approx_transform;
  a->info.pfnCleanup = approx_cleanup;
  a->info.pfnSerialize = approx_serialize;
  a->info.pfnCreateSimilar = approx_create_similar;
  a->base = base;
  a->base_arg = base_arg;
  a->options = options;
  if (a->options.knot_spacing < 1) a->options.knot_spacing = 1;
  return a;
}

int approx_transform(void* arg, int dst_to_src, int n, double* x, double* y, double* z,
                     int* success) {
  auto* a = static_cast<ApproxArg*>(arg);
  double dx = 0;
  g_points += static_cast<unsigned long long>(n > 0 ? n : 0);
  if (a->options.max_error <= 0.0 || !regular_row(n, x, y, z, dx)) {
    g_exact += static_cast<unsigned long long>(n > 0 ? n : 0);
    return a->base(a->base_arg, dst_to_src, n, x, y, z, success);
  }
  const double x0 = x[0], y0 = y[0], z0 = z ? z[0] : 0.0;
  const double half = 0.5 * a->options.max_error;
  std::vector<double> ex(n), ey(n);
  std::vector<int> ok(n, 0);
  std::vector<char> known(n, 0);
  std::vector<double> bx, by, bz;
  std::vector<int> bs, bidx;
  // Exact values at the listed indices, in one call of the base transformer.
  auto evaluate = [&](const std::vector<int>& idx) -> bool {
    if (idx.empty()) return true;
    const std::size_t m = idx.size();
    bx.resize(m);
    by.assign(m, y0);
    bz.assign(m, z0);
    bs.assign(m, 0);
    for (std::size_t k = 0; k < m; ++k) bx[k] = x0 + idx[k] * dx;
    g_exact += m;
    if (!a->base(a->base_arg, dst_to_src, static_cast<int>(m), bx.data(), by.data(), bz.data(),
                 bs.data()))
      return false;
    for (std::size_t k = 0; k < m; ++k) {
      const int i = idx[k];
      ex[i] = bx[k];
      ey[i] = by[k];
      ok[i] = bs[k] && std::isfinite(bx[k]) && std::isfinite(by[k]);
      known[i] = 1;
    }
    return true;
  };
  std::vector<int> knots;
  const int step = a->options.knot_spacing;
  for (int i = 0; i < n - 1; i += step) knots.push_back(i);
  knots.push_back(n - 1);
  if (!evaluate(knots)) return FALSE;
  std::vector<std::pair<int, int>> pending, next;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) pending.emplace_back(knots[k], knots[k + 1]);
  while (!pending.empty()) {
    bidx.clear();
    for (const auto& [lo, hi] : pending)
      if (hi - lo >= 2) bidx.push_back((lo + hi) / 2);
    const std::vector<int> mids = bidx;
    if (!evaluate(mids)) return FALSE;
    next.clear();
    for (const auto& [lo, hi] : pending) {
      if (hi - lo < 2) continue;  // both ends exact
      const int mid = (lo + hi) / 2;
      bool split = !ok[lo] || !ok[hi] || !ok[mid];
      if (!split) {
        const double t = static_cast<double>(mid - lo) / (hi - lo);
        const double ix = ex[lo] + t * (ex[hi] - ex[lo]), iy = ey[lo] + t * (ey[hi] - ey[lo]);
        split = std::hypot(ex[mid] - ix, ey[mid] - iy) > half;
      }
      if (split) {
        next.emplace_back(lo, mid);
        next.emplace_back(mid, hi);
      }
    }
    pending.swap(next);
  }
  // Every unknown point lies between two known ones of an accepted interval.
  int prev = 0;
  for (int i = 0; i < n; ++i) {
    if (known[i]) {
      prev = i;
      x[i] = ok[i] ? ex[i] : HUGE_VAL;
      y[i] = ok[i] ? ey[i] : HUGE_VAL;
      success[i] = ok[i];
      continue;
    }
    int nxt = i + 1;
    while (!known[nxt]) ++nxt;
    const double t = static_cast<double>(i - prev) / (nxt - prev);
    x[i] = ex[prev] + t * (ex[nxt] - ex[prev]);
    y[i] = ey[prev] + t * (ey[nxt] - ey[prev]);
    success[i] = 1;
  }
  return TRUE;
}

ApproxCounters approx_counters() {
  return {g_points.load(), g_exact.load()};
}

void register_deserializers() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALRegisterTransformDeserializer(kTransformerElement, transform, rfm_deserialize);
    GDALRegisterTransformDeserializer(kApproxElement, approx_transform, approx_deserialize);
  });
}

}  // namespace rfm::gdal
