// The GDAL glue of RfmTransformer: C callbacks, XML, the checked
// approximation and the deserializer registration (gdal_rfm_transformer.hpp).
#include "rfm/gdal/gdal_rfm_transformer.hpp"

#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_alg_priv.h>

#include <atomic>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <vector>

#include "formats/json_model_format.hpp"
#include "gdal/transformer_xml_values.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "util/gdal_handles.hpp"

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
  // Terrain mode (when the base is GenImgProj with an RFM source): the same
  // GenImgProj with an identity source (output pixel -> lon/lat) and the RFM.
  void* ground_arg;
  RfmTransformer* rfm;
};

constexpr const char* kRfmClass = "RFMTransformer";
constexpr const char* kApproxClass = "RFMApproxTransformer";

// The header GDAL reads of every transformer handle; transformer_of compares
// the class name by pointer.
GDALTransformerInfo transformer_info(
    const char* class_name, GDALTransformerFunc on_transform,
    decltype(GDALTransformerInfo::pfnCleanup) on_cleanup,
    decltype(GDALTransformerInfo::pfnSerialize) on_serialize,
    decltype(GDALTransformerInfo::pfnCreateSimilar) on_create_similar) {
  GDALTransformerInfo info{};
  std::memcpy(info.abySignature, GDAL_GTI2_SIGNATURE, strlen(GDAL_GTI2_SIGNATURE));
  info.pszClassName = class_name;
  info.pfnTransform = on_transform;
  info.pfnCleanup = on_cleanup;
  info.pfnSerialize = on_serialize;
  info.pfnCreateSimilar = on_create_similar;
  return info;
}

std::atomic<unsigned long long> g_points{0}, g_exact{0};

void report(const std::exception& e) {
  CPLError(CE_Failure, CPLE_AppDefined, "%s", e.what());
}

// Runs the body of a GDAL callback: GDAL is C, so no exception may leave it
// (one would reach std::terminate in gdalinfo or QGIS); any exception
// becomes a CPLError and the callback's failure value.
template <typename Result, typename Body>
Result guarded(Result failure, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    CPLError(CE_Failure, CPLE_OutOfMemory, "rfm transformer: out of memory");
  } catch (const std::exception& e) {
    report(e);
  } catch (...) {
    CPLError(CE_Failure, CPLE_AppDefined, "rfm transformer: unexpected exception");
  }
  return failure;
}

// The accepted ranges of the serialized values. Wide enough for every
// transformer rfm writes, narrow enough that none can exhaust memory or
// overflow a conversion.
constexpr ValueRange kMaxErrorRange{0.0, 1e6};  // output pixels
constexpr int kMaxKnotSpacing = 4096;           // as rfm ortho --knot-spacing
constexpr ValueRange kHeightRange{-1e5, 1e5};   // metres: 100 km either way
constexpr ValueRange kRatioRange{1e-6, 1e6};    // overview factors
constexpr ValueRange kPixelToleranceRange{1e-15, 1e3};
constexpr ValueRange kAnyFinite{-DBL_MAX, DBL_MAX};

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
  return guarded<CPLXMLNode*>(nullptr,
                              [&] { return serialize(*static_cast<RfmArg*>(arg)->transformer); });
}

void* rfm_create_similar(void* arg, double ratio_x, double ratio_y) {
  return guarded<void*>(nullptr, [&] {
    return create_transformer(static_cast<RfmArg*>(arg)->transformer->similar(ratio_x, ratio_y));
  });
}

void* rfm_deserialize(CPLXMLNode* node) {
  return guarded<void*>(nullptr, [&] { return create_transformer(deserialize(node)); });
}

// ---- RFMApproxTransformer callbacks ----------------------------------------

void approx_cleanup(void* arg) {
  auto* a = static_cast<ApproxArg*>(arg);
  if (a->base_arg) GDALDestroyTransformer(a->base_arg);
  if (a->ground_arg) GDALDestroyTransformer(a->ground_arg);
  delete a->rfm;
  delete a;
}

CPLXMLNode* approx_serialize(void* arg) {
  return guarded<CPLXMLNode*>(nullptr, [&]() -> CPLXMLNode* {
    auto* a = static_cast<ApproxArg*>(arg);
    CPLXMLTreeCloser base(GDALSerializeTransformer(a->base, a->base_arg));
    if (!base) return nullptr;
    CPLXMLTreeCloser node(CPLCreateXMLNode(nullptr, CXT_Element, kApproxElement));
    add_value(node.get(), "MaxError", number(a->options.max_error));
    add_value(node.get(), "KnotSpacing", std::to_string(a->options.knot_spacing));
    if (a->options.terrain) add_value(node.get(), "TerrainMode", "1");
    CPLXMLNode* container = CPLCreateXMLNode(node.get(), CXT_Element, "BaseTransformer");
    CPLAddXMLChild(container, base.release());
    return node.release();
  });
}

void* similar_approx(void* arg, double ratio_x, double ratio_y) {
  auto* a = static_cast<ApproxArg*>(arg);
  // GDALCreateSimilarTransformer is not exported; do what it does.
  auto* info = static_cast<GDALTransformerInfo*>(a->base_arg);
  if (std::memcmp(info->abySignature, GDAL_GTI2_SIGNATURE, 4) != 0 || !info->pfnCreateSimilar) {
    CPLError(CE_Failure, CPLE_NotSupported, "%s: the base transformer cannot create a similar one",
             kApproxClass);
    return nullptr;
  }
  detail::TransformerPtr base(info->pfnCreateSimilar(a->base_arg, ratio_x, ratio_y));
  if (!base) return nullptr;
  // A warped VRT's overview calls GDALSetTransformerDstGeoTransform on what
  // this returns, and that function only looks inside GDAL's own
  // ApproxTransformer (or a bare GenImgProj): so an overview gets GDAL's
  // approximation of the similar base, at the same error threshold.
  // approx_transform() forwards to it (the overview keeps this function).
  // Ratio 1 is a clone (GDALCloneTransformer for a multi-threaded warp): the
  // same approximation, so that every thread computes the same values.
  if (ratio_x == 1.0 && ratio_y == 1.0)
    return create_approx_transformer(a->base, base.release(), a->options);
  if (a->options.max_error <= 0.0) return base.release();
  void* approx = GDALCreateApproxTransformer(a->base, base.get(), a->options.max_error);
  if (!approx) return nullptr;
  GDALApproxTransformerOwnsSubtransformer(approx, TRUE);
  base.release();
  return approx;
}

void* approx_create_similar(void* arg, double ratio_x, double ratio_y) {
  return guarded<void*>(nullptr, [&] { return similar_approx(arg, ratio_x, ratio_y); });
}

void* approx_deserialize(CPLXMLNode* node) {
  return guarded<void*>(nullptr, [&]() -> void* {
    const ApproxOptions o = deserialize_approx_options(node);
    const CPLXMLNode* container = CPLGetXMLNode(node, "BaseTransformer");
    const CPLXMLNode* child = container ? container->psChild : nullptr;
    while (child && child->eType != CXT_Element) child = child->psNext;
    if (!child)
      throw Error(ErrorKind::InvalidContent, child_element(kApproxElement, "BaseTransformer"),
                  "missing the base transformer");
    GDALTransformerFunc func = nullptr;
    void* raw = nullptr;
    if (GDALDeserializeTransformer(const_cast<CPLXMLNode*>(child), &func, &raw) != CE_None || !raw)
      return nullptr;  // GDAL reported why
    detail::TransformerPtr base(raw);
    void* approx = create_approx_transformer(func, base.get(), o);
    base.release();
    return approx;
  });
}

// Is (x, y, z) a run of consecutive pixel centres of one row (x = x0 + i,
// one y, one z)? That is what GDAL's warp kernel asks for, row by row.
bool unit_row(int n, const double* x, const double* y, const double* z) {
  if (n < 1 || !std::isfinite(x[0]) || !std::isfinite(y[0]) || std::fabs(x[0]) > 1e9) return false;
  // Bit patterns, OR-ed without an early exit: the compiler vectorizes it
  // (stricter than ==, e.g. for -0.0, which only sends a row to the exact
  // path).
  auto bits = [](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
  };
  const double x0 = x[0];
  const std::uint64_t y0 = bits(y[0]), z0 = z ? bits(z[0]) : 0;
  std::uint64_t other = 0;
  for (int i = 0; i < n; ++i) other |= (bits(y[i]) ^ y0) | (bits(x[i]) ^ bits(x0 + i));
  if (z)
    for (int i = 0; i < n; ++i) other |= bits(z[i]) ^ z0;
  return other == 0;
}

// Terrain mode set-up: from the base's XML, the RFM source and a copy of the
// GenImgProj with an identity source geotransform. Leaves the mode off when
// the base is anything else.
void attach_terrain(ApproxArg* a) {
  const CPLXMLTreeCloser tree(GDALSerializeTransformer(a->base, a->base_arg));
  if (!tree) return;
  CPLXMLNode* src = nullptr;
  if (EQUAL(tree->pszValue, "GenImgProjTransformer"))
    for (CPLXMLNode* c = tree->psChild; c; c = c->psNext)
      if (c->eType == CXT_Element && STARTS_WITH_CI(c->pszValue, "Src") && c->psChild &&
          EQUAL(c->psChild->pszValue, kTransformerElement))
        src = c;
  if (src) {
    try {
      std::unique_ptr<RfmTransformer> rfm = deserialize(src->psChild);
      CPLRemoveXMLChild(tree.get(), src);
      const CPLXMLTreeCloser removed(src);
      CPLCreateXMLElementAndValue(tree.get(), "SrcGeoTransform", "0,1,0,0,0,1");
      CPLCreateXMLElementAndValue(tree.get(), "SrcInvGeoTransform", "0,1,0,0,0,1");
      GDALTransformerFunc f = nullptr;
      void* ground = nullptr;
      if (GDALDeserializeTransformer(tree.get(), &f, &ground) == CE_None && ground) {
        a->ground_arg = ground;
        a->rfm = rfm.release();
      }
    } catch (const std::exception&) {
      // terrain mode stays off; the generic approximation is still right
    }
  }
}

// ---- The checked approximation along a unit row ----------------------------

// The columns of a unit row the approximation works on. Knots and midpoints
// sit at absolute columns (multiples of knot_spacing, then halves), whatever
// part of the row is asked for, so that every chunking of a warp (blocks,
// threads, VRT tiles) gives the same values.
struct RowKnots {
  RowKnots(const double* x, int n, long long knot_spacing) : k(knot_spacing) {
    const double first = std::floor(x[0]);
    frac = x[0] - first;
    j0 = static_cast<long long>(first);
    j1 = j0 + n - 1;
    auto floor_div = [](long long v, long long d) { return v >= 0 ? v / d : -((-v + d - 1) / d); };
    ka = floor_div(j0, k) * k;
    kb = std::max(ka + k, -floor_div(-j1, k) * k);
    m = static_cast<std::size_t>(kb - ka + 1);
  }
  /// The input x of column `c` (an offset from ka).
  double x_at(long long c) const { return frac + static_cast<double>(ka + c); }

  double frac;       ///< x[0] minus its column
  long long j0, j1;  ///< the columns asked for
  long long k;       ///< knot spacing
  long long ka, kb;  ///< the knots around them
  std::size_t m;     ///< columns ka..kb
};

// The square of half the error threshold: a midpoint's tolerance.
double half_error_squared(const ApproxOptions& o) {
  const double half = 0.5 * o.max_error;
  return half * half;
}

// The scratch arrays of the calling thread: a warp calls the approximation
// for every row, so they are allocated once per thread. Bound once per row
// (a thread_local in a shared library costs a call per access). Not inlined:
// once the compiler sees which thread_local a reference names, it calls
// __tls_get_addr again at every use, in the per-pixel loops too.
template <typename Scratch>
__attribute__((noinline)) Scratch& thread_scratch() {
  thread_local Scratch s;
  return s;
}

// What the bisection of one row needs besides the per-column values.
struct BisectionScratch {
  std::vector<double> bx, by, bz;
  std::vector<int> bs;
  std::vector<long long> cols;
  std::vector<std::pair<long long, long long>> pending, next, accepted;
};

// One call of `func` at the listed columns (offsets from ka) of the row at
// (y0, z0); the results are in sc.bx, sc.by, sc.bs.
bool evaluate_columns(GDALTransformerFunc func, void* arg, int dst_to_src, const RowKnots& row,
                      const std::vector<long long>& at, double y0, double z0,
                      BisectionScratch& sc) {
  const std::size_t c = at.size();
  if (sc.bx.size() < c)
    for (auto* v : {&sc.bx, &sc.by, &sc.bz}) v->resize(c);
  if (sc.bs.size() < c) sc.bs.resize(c);
  for (std::size_t q = 0; q < c; ++q) {
    sc.bx[q] = row.x_at(at[q]);
    sc.by[q] = y0;
    sc.bz[q] = z0;
    sc.bs[q] = 0;
  }
  g_exact += c;
  return func(arg, dst_to_src, static_cast<int>(c), sc.bx.data(), sc.by.data(), sc.bz.data(),
              sc.bs.data()) != 0;
}

// The bisection schedule: exact values at the knots, then at the midpoint
// of every interval, splitting it in two until the midpoint passes
// `approx.within_tolerance(lo, mid, hi)` (both ends and the midpoint must be
// `ok`). `approx.evaluate(columns)` computes exact values and `ok`; false
// when it fails. Leaves the intervals that passed in sc.accepted.
template <typename Approximation>
bool bisect_row(const RowKnots& row, const std::vector<int>& ok, BisectionScratch& sc,
                Approximation& approx) {
  auto& cols = sc.cols;
  auto &pending = sc.pending, &next = sc.next;
  cols.clear();
  for (long long c = 0; c <= row.kb - row.ka; c += row.k) cols.push_back(c);
  if (!approx.evaluate(cols)) return false;
  pending.clear();
  sc.accepted.clear();
  for (std::size_t q = 0; q + 1 < cols.size(); ++q) pending.emplace_back(cols[q], cols[q + 1]);
  while (!pending.empty()) {
    cols.clear();
    for (const auto& [lo, hi] : pending)
      if (hi - lo >= 2) cols.push_back((lo + hi) / 2);
    if (!approx.evaluate(cols)) return false;
    next.clear();
    for (const auto& [lo, hi] : pending) {
      if (hi - lo < 2) continue;  // both ends exact
      const long long mid = (lo + hi) / 2;
      const auto l = static_cast<std::size_t>(lo), h = static_cast<std::size_t>(hi),
                 md = static_cast<std::size_t>(mid);
      const bool split = !ok[l] || !ok[h] || !ok[md] || !approx.within_tolerance(l, md, h);
      if (split) {
        next.emplace_back(lo, mid);
        next.emplace_back(mid, hi);
      } else {
        sc.accepted.emplace_back(lo, hi);
      }
    }
    pending.swap(next);
  }
  return true;
}

// ---- Terrain mode ------------------------------------------------------------

// Terrain mode, output -> image along a unit row (see approx_transform): the
// DEM cell edges put kinks into the mapping, so instead of interpolating the
// image position, interpolate the RFM's value F at the interpolated height
// and its height derivative F_h between knots, and take each pixel's height
// from the DEM:  F(i) ~ lerp(F) + lerp(F_h) * (h(i) - lerp(h)).
// lon/lat are interpolated too (the output grid -> lon/lat map is smooth).
// Every interval is checked at its midpoint against the exact mapping.
class TerrainRow {
 public:
  // bisect_row() calls evaluate() and within_tolerance().
  template <typename Approximation>
  friend bool bisect_row(const RowKnots&, const std::vector<int>&, BisectionScratch&,
                         Approximation&);

  TerrainRow(const ApproxArg& a, const RowKnots& row, double y0)
      : a_(a),
        t_(*a.rfm),
        row_(row),
        y0_(y0),
        half2_(half_error_squared(a.options)),
        dem_(t_.dem()),
        constant_(t_.options().heights.constant),
        sc_(thread_scratch<Scratch>()) {
    // Grown only: calls of other lengths (GDAL's source window, the last
    // chunk of a row) would otherwise zero-fill them again and again. Read
    // only where evaluated.
    if (sc_.ok.size() < row.m) {
      for (auto* v :
           {&sc_.lon, &sc_.lat, &sc_.dpx, &sc_.dpy, &sc_.hh, &sc_.fx, &sc_.fy, &sc_.fhx, &sc_.fhy})
        v->resize(row.m);
      sc_.ok.resize(row.m);
    }
    sc_.evaluated.clear();
  }

  int run(int n, double* x, double* y, int* success) {
    if (!bisect_row(row_, sc_.ok, sc_.bisection, *this)) return FALSE;
    write(n, x, y, success);
    return TRUE;
  }

 private:
  // Per column (offset from ka): exact lon/lat/h and F, F_h where known.
  struct Scratch {
    std::vector<double> lon, lat, dpx, dpy, hh, fx, fy, fhx, fhy;
    std::vector<double> qx, qy, qh;                // write(): interpolated DEM positions, heights
    std::vector<double> glon, glat, gh, gpx, gpy;  // evaluate(): the RFM batch
    std::vector<int> gs;
    std::vector<int> ok;
    std::vector<long long> evaluated;  // columns with exact values
    BisectionScratch bisection;
  };

  // Heights at DEM pixel positions; the positions are exact at evaluated
  // columns and interpolated in between (lon/lat -> DEM pixel is smooth).
  bool height(double px, double py, double& h) const {
    if (!dem_) {
      h = constant_;
      return true;
    }
    const DemSample d = dem_->sample_pixel(px, py);
    h = d.height;
    return d.ok();
  }

  // Exact lon/lat (one ground-transformer call), height, then F and F_h in
  // one batch of the RFM at h and h + 1.
  bool evaluate(const std::vector<long long>& c) {
    if (c.empty()) return true;
    BisectionScratch& b = sc_.bisection;
    if (!evaluate_columns(GDALGenImgProjTransform, a_.ground_arg, TRUE, row_, c, y0_, 0.0, b))
      return false;
    const std::size_t k = c.size();
    for (auto* v : {&sc_.glon, &sc_.glat, &sc_.gh, &sc_.gpx, &sc_.gpy})
      if (v->size() < 2 * k) v->resize(2 * k);
    if (sc_.gs.size() < 2 * k) sc_.gs.resize(2 * k);
    for (std::size_t i = 0; i < k; ++i) {
      const auto o = static_cast<std::size_t>(c[i]);
      sc_.lon[o] = b.bx[i];
      sc_.lat[o] = b.by[i];
      double h = 0, dx = 0, dy = 0;
      const bool at = !dem_ || dem_->to_pixel(b.bx[i], b.by[i], dx, dy);
      sc_.dpx[o] = dx;
      sc_.dpy[o] = dy;
      const bool good = b.bs[i] && at && height(dx, dy, h);
      sc_.ok[o] = good;
      sc_.hh[o] = h;
      sc_.glon[i] = sc_.glon[k + i] = b.bx[i];
      sc_.glat[i] = sc_.glat[k + i] = b.by[i];
      sc_.gh[i] = good ? h : HUGE_VAL;  // a failed point stays failed
      sc_.gh[k + i] = sc_.gh[i] + 1.0;
    }
    t_.ground_to_image_at(2 * k, sc_.glon.data(), sc_.glat.data(), sc_.gh.data(), sc_.gpx.data(),
                          sc_.gpy.data(), sc_.gs.data());
    for (std::size_t i = 0; i < k; ++i) {
      const auto o = static_cast<std::size_t>(c[i]);
      const double px = sc_.gpx[i], py = sc_.gpy[i];
      sc_.ok[o] = sc_.ok[o] && sc_.gs[i] && sc_.gs[k + i];
      sc_.fx[o] = px;
      sc_.fy[o] = py;
      sc_.fhx[o] = sc_.gpx[k + i] - px;
      sc_.fhy[o] = sc_.gpy[k + i] - py;
    }
    sc_.evaluated.insert(sc_.evaluated.end(), c.begin(), c.end());
    return true;
  }

  // The approximation at column o inside the interval (lo, hi).
  bool approximate(std::size_t lo, std::size_t hi, std::size_t o, double& px, double& py) const {
    const double s = static_cast<double>(o - lo) / static_cast<double>(hi - lo);
    const auto lerp = [&](const std::vector<double>& v) { return v[lo] + s * (v[hi] - v[lo]); };
    double h = 0;
    if (!height(lerp(sc_.dpx), lerp(sc_.dpy), h)) return false;
    const double dh = h - lerp(sc_.hh);
    px = lerp(sc_.fx) + lerp(sc_.fhx) * dh;
    py = lerp(sc_.fy) + lerp(sc_.fhy) * dh;
    return true;
  }

  bool within_tolerance(std::size_t l, std::size_t md, std::size_t h) const {
    double px = 0, py = 0;
    if (!approximate(l, h, md, px, py)) return false;
    const double dx = sc_.fx[md] - px, dy = sc_.fy[md] - py;
    return !(dx * dx + dy * dy > half2_);
  }

  // The inside of every accepted interval, then the exact columns. Inside an
  // accepted interval only its midpoint is exact (bisect_row() never
  // evaluates inside an interval it accepts but there), so the loops run over
  // whole intervals without a per-column test and the exact columns are
  // written over them at the end.
  void write(int n, double* x, double* y, int* success) const {
    const long long ka = row_.ka, j0 = row_.j0 - ka, j1 = row_.j1 - ka;  // offsets from ka
    const long long shift = ka - row_.j0;
    const auto count = static_cast<std::size_t>(n);
    for (auto* v : {&sc_.qx, &sc_.qy, &sc_.qh})
      if (v->size() < count) v->resize(count);
    // Output index = column + shift; every output column is inside an
    // accepted interval or exact (bisect_row() covers [ka, kb]).
    double* const qx = sc_.qx.data() + shift;
    double* const qy = sc_.qy.data() + shift;
    double* const qh = sc_.qh.data();
    for (int i = 0; i < n; ++i) success[i] = 0;
    // DEM positions interpolated (exact columns get HUGE_VAL; they are written
    // over), their heights in one batch, then F + F_h * dh (approximate()).
    for (const long long c : sc_.evaluated)
      if (c >= j0 && c <= j1) qx[c] = qy[c] = HUGE_VAL;
    for (const auto& [lo, hi] : sc_.bisection.accepted) {
      const long long from = std::max(lo + 1, j0), to = std::min(hi - 1, j1);
      const auto l = static_cast<std::size_t>(lo), u = static_cast<std::size_t>(hi);
      const double inv = 1.0 / static_cast<double>(hi - lo);
      const double x0 = sc_.dpx[l], dx = sc_.dpx[u] - x0, y0 = sc_.dpy[l], dy = sc_.dpy[u] - y0;
      for (long long c = from; c <= to; ++c) {
        const double s = static_cast<double>(c - lo) * inv;
        qx[c] = x0 + s * dx;
        qy[c] = y0 + s * dy;
      }
    }
    if (dem_)
      dem_->sample_pixels(count, sc_.qx.data(), sc_.qy.data(), qh, nullptr);
    else
      std::fill(qh, qh + count, constant_);
    double* const xo = x + shift;
    double* const yo = y + shift;
    int* const so = success + shift;
    const double* const ho = qh + shift;
    for (const auto& [lo, hi] : sc_.bisection.accepted) {
      const long long from = std::max(lo + 1, j0), to = std::min(hi - 1, j1);
      const auto l = static_cast<std::size_t>(lo), u = static_cast<std::size_t>(hi);
      const double inv = 1.0 / static_cast<double>(hi - lo);
      // Each value as v[l] + s * (v[u] - v[l]), s = (c - lo) / (hi - lo).
      const double hh0 = sc_.hh[l], dhh = sc_.hh[u] - hh0;
      const double fx0 = sc_.fx[l], dfx = sc_.fx[u] - fx0, fy0 = sc_.fy[l], dfy = sc_.fy[u] - fy0;
      const double gx0 = sc_.fhx[l], dgx = sc_.fhx[u] - gx0, gy0 = sc_.fhy[l],
                   dgy = sc_.fhy[u] - gy0;
      for (long long c = from; c <= to; ++c) {
        const double s = static_cast<double>(c - lo) * inv;
        const double h = ho[c];
        const bool good = !std::isnan(h);
        const double dh = h - (hh0 + s * dhh);
        xo[c] = good ? (fx0 + s * dfx) + (gx0 + s * dgx) * dh : HUGE_VAL;
        yo[c] = good ? (fy0 + s * dfy) + (gy0 + s * dgy) * dh : HUGE_VAL;
        so[c] = good;
      }
    }
    for (const long long c : sc_.evaluated) {
      if (c < j0 || c > j1) continue;
      const auto o = static_cast<std::size_t>(c);
      xo[c] = sc_.ok[o] ? sc_.fx[o] : HUGE_VAL;
      yo[c] = sc_.ok[o] ? sc_.fy[o] : HUGE_VAL;
      so[c] = sc_.ok[o];
    }
  }

  const ApproxArg& a_;
  const RfmTransformer& t_;
  const RowKnots& row_;
  const double y0_;
  const double half2_;
  const Dem* dem_;
  const double constant_;
  Scratch& sc_;
};

// ---- The generic approximation --------------------------------------------------

// Exact values of the base at the knots and midpoints, linear in between.
class LinearRow {
 public:
  // bisect_row() calls evaluate() and within_tolerance().
  template <typename Approximation>
  friend bool bisect_row(const RowKnots&, const std::vector<int>&, BisectionScratch&,
                         Approximation&);

  LinearRow(const ApproxArg& a, int dst_to_src, const RowKnots& row, double y0, double z0)
      : a_(a),
        dst_to_src_(dst_to_src),
        row_(row),
        y0_(y0),
        z0_(z0),
        half2_(half_error_squared(a.options)),
        sc_(thread_scratch<Scratch>()) {
    if (sc_.ok.size() < row.m) {  // grown only (TerrainRow); read only where evaluated
      sc_.ex.resize(row.m);
      sc_.ey.resize(row.m);
      sc_.ok.resize(row.m);
    }
    sc_.evaluated.clear();
  }

  int run(double* x, double* y, int* success) {
    if (!bisect_row(row_, sc_.ok, sc_.bisection, *this)) return FALSE;
    write(x, y, success);
    return TRUE;
  }

 private:
  // Per column (offset from ka): the exact values where known.
  struct Scratch {
    std::vector<double> ex, ey;
    std::vector<int> ok;
    std::vector<long long> evaluated;  // columns with exact values
    BisectionScratch bisection;
  };

  // Exact values at the listed columns (offsets from ka), one base call.
  bool evaluate(const std::vector<long long>& at) {
    if (at.empty()) return true;
    BisectionScratch& b = sc_.bisection;
    if (!evaluate_columns(a_.base, a_.base_arg, dst_to_src_, row_, at, y0_, z0_, b)) return false;
    for (std::size_t q = 0; q < at.size(); ++q) {
      const std::size_t i = static_cast<std::size_t>(at[q]);
      sc_.ex[i] = b.bx[q];
      sc_.ey[i] = b.by[q];
      sc_.ok[i] = b.bs[q] && std::isfinite(b.bx[q]) && std::isfinite(b.by[q]);
    }
    sc_.evaluated.insert(sc_.evaluated.end(), at.begin(), at.end());
    return true;
  }

  bool within_tolerance(std::size_t l, std::size_t md, std::size_t h) const {
    const auto &ex = sc_.ex, &ey = sc_.ey;
    const double t = static_cast<double>(md - l) / static_cast<double>(h - l);
    const double ix = ex[l] + t * (ex[h] - ex[l]), iy = ey[l] + t * (ey[h] - ey[l]);
    const double dx = ex[md] - ix, dy = ey[md] - iy;
    return !(dx * dx + dy * dy > half2_);
  }

  // The inside of every accepted interval (a column's value depends only on
  // its interval, so every chunking of a row agrees), then the exact columns.
  void write(double* x, double* y, int* success) const {
    const auto &ex = sc_.ex, &ey = sc_.ey;
    const long long ka = row_.ka, j0 = row_.j0 - ka, j1 = row_.j1 - ka;  // offsets from ka
    const long long shift = ka - row_.j0;
    // Linear between neighbouring exact columns: an accepted interval's ends
    // and its midpoint.
    auto fill = [&](long long lo, long long hi) {
      const long long from = std::max(lo + 1, j0), to = std::min(hi - 1, j1);
      if (from > to) return;
      const auto l = static_cast<std::size_t>(lo), h = static_cast<std::size_t>(hi);
      const double inv = 1.0 / static_cast<double>(hi - lo);
      const double ax = ex[l], dx = ex[h] - ex[l], ay = ey[l], dy = ey[h] - ey[l];
      double* const xo = x + shift;
      double* const yo = y + shift;
      int* const so = success + shift;
      for (long long c = from; c <= to; ++c) {
        const double t = static_cast<double>(c - lo) * inv;
        xo[c] = ax + t * dx;
        yo[c] = ay + t * dy;
        so[c] = 1;
      }
    };
    for (const auto& [lo, hi] : sc_.bisection.accepted) {
      const long long mid = (lo + hi) / 2;
      fill(lo, mid);
      fill(mid, hi);
    }
    for (const long long c : sc_.evaluated) {
      if (c < j0 || c > j1) continue;
      const auto i = static_cast<std::size_t>(c);
      const auto out = static_cast<std::size_t>(c + shift);
      x[out] = sc_.ok[i] ? ex[i] : HUGE_VAL;
      y[out] = sc_.ok[i] ? ey[i] : HUGE_VAL;
      success[out] = sc_.ok[i];
    }
  }

  const ApproxArg& a_;
  const int dst_to_src_;
  const RowKnots& row_;
  const double y0_, z0_;
  const double half2_;
  Scratch& sc_;
};

}  // namespace

void* create_transformer(std::unique_ptr<RfmTransformer> t) {
  auto* a = new RfmArg{};
  a->info = transformer_info(kRfmClass, transform, rfm_cleanup, rfm_serialize, rfm_create_similar);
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
  const int ok = guarded<int>(FALSE, [&] {
    static_cast<RfmArg*>(arg)->transformer->transform(
        dst_to_src != 0, static_cast<std::size_t>(n < 0 ? 0 : n), x, y, z, success);
    return TRUE;
  });
  if (!ok)
    for (int i = 0; i < n; ++i) success[i] = 0;
  return ok;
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
  const char* json = xml_text(node, "Model");
  if (!json)
    throw Error(ErrorKind::InvalidContent, child_element(kTransformerElement, "Model"),
                "missing (the model as rfm-model JSON)");
  RfmModel model = parse_json_model(
      json, ErrorLocation().with_item(std::string(kTransformerElement) + ".Model"));
  RfmTransformerOptions o;
  const char* const where = kTransformerElement;
  o.heights.constant = xml_number(node, "Height", where, kHeightRange).value_or(0.0);
  if (const char* dem = xml_text(node, "DEM")) {
    if (!*dem)
      throw Error(ErrorKind::InvalidContent, child_element(where, "DEM"),
                  "empty (expected the path of the DEM)");
    o.heights.dem_path = dem;
    DemOptions& d = o.heights.dem;
    if (xml_choice(node, "DEMInterpolation", where, {"bilinear", "cubic"}).value_or(0) == 1)
      d.interpolation = DemInterpolation::Cubic;
    d.band = xml_integer(node, "DEMBand", where, 1, INT_MAX).value_or(1);
    d.fallback_height = xml_number(node, "DEMFallbackHeight", where, kHeightRange);
    d.nodata = xml_number(node, "DEMNoData", where, kAnyFinite);
    d.vertical_crs = CPLGetXMLValue(node, "DEMVerticalCRS", "");
    d.assume_ellipsoidal = xml_bool(node, "DEMAssumeEllipsoidal", where).value_or(false);
  }
  o.ratio_x = xml_number(node, "RatioX", where, kRatioRange).value_or(1.0);
  o.ratio_y = xml_number(node, "RatioY", where, kRatioRange).value_or(1.0);
  o.inverse.pixel_tolerance =
      xml_number(node, "PixelTolerance", where, kPixelToleranceRange).value_or(1e-9);
  return std::make_unique<RfmTransformer>(std::move(model), std::move(o));
}

ApproxOptions deserialize_approx_options(const CPLXMLNode* node) {
  const char* const where = kApproxElement;
  ApproxOptions o;
  const std::optional<double> max_error = xml_number(node, "MaxError", where, kMaxErrorRange);
  if (!max_error)
    throw Error(ErrorKind::InvalidContent, child_element(where, "MaxError"),
                "missing (the approximation's error threshold in pixels)");
  o.max_error = *max_error;
  o.knot_spacing = xml_integer(node, "KnotSpacing", where, 1, kMaxKnotSpacing).value_or(16);
  o.terrain = xml_bool(node, "TerrainMode", where).value_or(false);
  return o;
}

void* create_approx_transformer(GDALTransformerFunc base, void* base_arg, ApproxOptions options) {
  auto* a = new ApproxArg{};
  a->info = transformer_info(kApproxClass, approx_transform, approx_cleanup, approx_serialize,
                             approx_create_similar);
  a->base = base;
  a->base_arg = base_arg;
  a->options = options;
  if (a->options.knot_spacing < 1) a->options.knot_spacing = 1;
  if (a->options.terrain) attach_terrain(a);
  return a;
}

namespace {
int approximate(void* arg, int dst_to_src, int n, double* x, double* y, double* z, int* success) {
  auto* info = static_cast<GDALTransformerInfo*>(arg);
  if (info->pszClassName != kApproxClass)  // an overview's transformer (approx_create_similar)
    return info->pfnTransform(arg, dst_to_src, n, x, y, z, success);
  auto* a = static_cast<ApproxArg*>(arg);
  g_points += static_cast<unsigned long long>(n > 0 ? n : 0);
  if (a->options.max_error <= 0.0 || !unit_row(n, x, y, z)) {
    g_exact += static_cast<unsigned long long>(n > 0 ? n : 0);
    return a->base(a->base_arg, dst_to_src, n, x, y, z, success);
  }
  const RowKnots row(x, n, a->options.knot_spacing);
  if (a->rfm && dst_to_src && (!z || z[0] == 0.0))
    return TerrainRow(*a, row, y[0]).run(n, x, y, success);
  return LinearRow(*a, dst_to_src, row, y[0], z ? z[0] : 0.0).run(x, y, success);
}
}  // namespace

int approx_transform(void* arg, int dst_to_src, int n, double* x, double* y, double* z,
                     int* success) {
  const int ok =
      guarded<int>(FALSE, [&] { return approximate(arg, dst_to_src, n, x, y, z, success); });
  if (!ok)
    for (int i = 0; i < n; ++i) success[i] = 0;
  return ok;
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
