#include "gdal/nearest_warp.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_minixml.h>
#include <cpl_string.h>
#include <gdal.h>
#include <gdal_version.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(RFM_NO_MULTIVERSION)
#include <immintrin.h>
#endif

namespace rfm::gdal {
namespace {

// ---- GDAL's own chunk list --------------------------------------------------
// GDALWarpOperation keeps CollectChunkList, the list and its count private;
// an explicit instantiation may name private members (C++17 [temp.explicit]),
// which hands out pointers to them. The chunk layout is GDAL 3.6's
// GDALWarpChunk (destination window, source window, source extra sizes);
// nearest_warp_limitation accepts 3.6 only, and the list is checked for sense
// before it is used.

struct WarpChunk36 {
  int dx, dy, dsx, dsy;
  int sx, sy, ssx, ssy;
  double extra_sx, extra_sy;
};

template <typename Tag, typename Tag::type Member>
struct Expose {
  friend typename Tag::type member_of(Tag) { return Member; }
};

struct CollectTag {
  using type = void (GDALWarpOperation::*)(int, int, int, int);
  friend type member_of(CollectTag);
};
struct WipeTag {
  using type = void (GDALWarpOperation::*)();
  friend type member_of(WipeTag);
};
struct CountTag {
  using type = int GDALWarpOperation::*;
  friend type member_of(CountTag);
};
struct ListTag {
  using type = GDALWarpChunk* GDALWarpOperation::*;
  friend type member_of(ListTag);
};

template struct Expose<CollectTag, &GDALWarpOperation::CollectChunkList>;
template struct Expose<WipeTag, &GDALWarpOperation::WipeChunkList>;
template struct Expose<CountTag, &GDALWarpOperation::nChunkListCount>;
template struct Expose<ListTag, &GDALWarpOperation::pasChunkList>;

// The chunks GDALChunkAndWarpImage would warp, in its order; false when the
// list makes no sense (another layout).
bool collect_chunks(GDALWarpOperation& op, int width, int height, std::vector<WarpChunk36>& out) {
  (op.*member_of(CollectTag{}))(0, 0, width, height);
  const int n = op.*member_of(CountTag{});
  const auto* list = reinterpret_cast<const WarpChunk36*>(op.*member_of(ListTag{}));
  out.assign(list, list + (list ? n : 0));
  (op.*member_of(WipeTag{}))();
  const GDALWarpOptions* o = op.GetOptions();
  const int sw = GDALGetRasterXSize(o->hSrcDS), sh = GDALGetRasterYSize(o->hSrcDS);
  for (const WarpChunk36& c : out)
    if (c.dx < 0 || c.dy < 0 || c.dsx < 1 || c.dsy < 1 || c.dx + c.dsx > width ||
        c.dy + c.dsy > height || c.sx < 0 || c.sy < 0 || c.ssx < 0 || c.ssy < 0 ||
        c.sx + c.ssx > sw || c.sy + c.ssy > sh || !std::isfinite(c.extra_sx) ||
        !std::isfinite(c.extra_sy))
      return false;
  return true;
}

// ---- The kernel ---------------------------------------------------------------

// The pixel types whose values GDAL's nearest kernels copy unchanged (the
// general case goes through double: exact for these, not for 64-bit integers).
bool copies_exactly(GDALDataType t) {
  switch (t) {
    case GDT_Byte:
    case GDT_UInt16:
    case GDT_Int16:
    case GDT_UInt32:
    case GDT_Int32:
    case GDT_Float32:
    case GDT_Float64:
      return true;
    default:
      return false;
  }
}

// The rfm-only warp option: RFM_WARP_KERNEL=GDAL|AUTO (rfm removes it before
// GDAL sees the options; accepted here in case it was left).
bool is_rfm_option(const char* key_value) {
  return STARTS_WITH_CI(key_value, "RFM_WARP_KERNEL=");
}

// One chunk in memory: the source window, its band masks, the destination.
struct ChunkBuffers {
  const WarpChunk36* chunk = nullptr;
  int bands = 0;
  int word = 0;                             // bytes per working-type value
  std::vector<GByte> src, dst;              // band after band
  std::vector<std::vector<GUInt32>> valid;  // per band; empty: all valid
};

// GWKCheckAndComputeSrcOffsets: the source offset of destination pixel i of
// row `row` (the row's coordinates in x, y, ok), or -1 when the pixel keeps
// its initial value. A coordinate within one pixel outside the window is
// transformed again alone (the exact mapping where an approximation strays)
// and then must be inside.
struct RowContext {
  GDALTransformerFunc func;
  void* arg;
  const WarpChunk36* c;
};

inline std::ptrdiff_t source_offset(const RowContext& rc, int i, int row, double* x, double* y,
                                    int* ok) {
  const WarpChunk36& c = *rc.c;
  const double x_lo = c.sx, y_lo = c.sy, x_hi = c.sx + c.ssx, y_hi = c.sy + c.ssy;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (attempt == 1) {
      x[i] = i + 0.5 + c.dx;
      y[i] = row + 0.5 + c.dy;
      double z = 0.0;
      rc.func(rc.arg, TRUE, 1, x + i, y + i, &z, ok + i);
    }
    if (!ok[i]) return -1;
    const double px = x[i], py = y[i];
    if (std::isnan(px) || std::isnan(py)) return -1;
    // The order of GDAL's checks: the first that fails decides between a
    // second try and giving up.
    if (px < x_lo) {
      if (attempt == 0 && px > x_lo - 1) continue;
      return -1;
    }
    if (py < y_lo) {
      if (attempt == 0 && py > y_lo - 1) continue;
      return -1;
    }
    if (px + 1e-10 > x_hi) {
      if (attempt == 0 && px < x_hi + 1) continue;
      return -1;
    }
    if (py + 1e-10 > y_hi) {
      if (attempt == 0 && py < y_hi + 1) continue;
      return -1;
    }
    int sx = static_cast<int>(px + 1e-10) - c.sx;
    int sy = static_cast<int>(py + 1e-10) - c.sy;
    if (sx == c.ssx) --sx;
    if (sy == c.ssy) --sy;
    return sx + static_cast<std::ptrdiff_t>(sy) * c.ssx;
  }
  return -1;
}

// The offsets of pixels 0..n-1 whose coordinates pass every check of GDAL's
// rule at the first try (-2 for the others): truncation is floor there
// (x >= 0), and x + 1e-10 at the window's far edge belongs to its last pixel.
inline void inside_offsets_scalar(const double* x, const double* y, const int* ok, int i0, int n,
                                  const WarpChunk36& c, std::ptrdiff_t* out) {
  const double x_lo = c.sx, y_lo = c.sy, x_hi = c.sx + c.ssx, y_hi = c.sy + c.ssy;
  for (int i = i0; i < n; ++i) {
    const double px = x[i] + 1e-10, py = y[i] + 1e-10;
    const bool in = (ok[i] != 0) & (x[i] >= x_lo) & (y[i] >= y_lo) & (px <= x_hi) & (py <= y_hi);
    const int sx = std::min(static_cast<int>(in ? px : x_lo) - c.sx, c.ssx - 1);
    const int sy = std::min(static_cast<int>(in ? py : y_lo) - c.sy, c.ssy - 1);
    out[i] = in ? sx + static_cast<std::ptrdiff_t>(sy) * c.ssx : -2;
  }
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(RFM_NO_MULTIVERSION)
// The same, four pixels at a time: ordered comparisons (false for NaN) as
// the scalar ones, cvttpd2dq truncating as static_cast<int>.
__attribute__((target("avx2"))) void inside_offsets_avx2(const double* x, const double* y,
                                                         const int* ok, int n, const WarpChunk36& c,
                                                         std::ptrdiff_t* out) {
  const __m256d x_lo = _mm256_set1_pd(c.sx), y_lo = _mm256_set1_pd(c.sy);
  const __m256d x_hi = _mm256_set1_pd(static_cast<double>(c.sx) + c.ssx);
  const __m256d y_hi = _mm256_set1_pd(static_cast<double>(c.sy) + c.ssy);
  const __m256d eps = _mm256_set1_pd(1e-10);
  const __m128i x0 = _mm_set1_epi32(c.sx), y0 = _mm_set1_epi32(c.sy);
  const __m128i x_last = _mm_set1_epi32(c.ssx - 1), y_last = _mm_set1_epi32(c.ssy - 1);
  const __m256i stride = _mm256_set1_epi64x(c.ssx), other = _mm256_set1_epi64x(-2);
  const __m256i zero = _mm256_setzero_si256();
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d px = _mm256_loadu_pd(x + i), py = _mm256_loadu_pd(y + i);
    const __m256d qx = _mm256_add_pd(px, eps), qy = _mm256_add_pd(py, eps);
    __m256d in =
        _mm256_and_pd(_mm256_cmp_pd(px, x_lo, _CMP_GE_OQ), _mm256_cmp_pd(py, y_lo, _CMP_GE_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(qx, x_hi, _CMP_LE_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(qy, y_hi, _CMP_LE_OQ));
    const __m256i ok64 =
        _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(ok + i)));
    const __m256i good =
        _mm256_andnot_si256(_mm256_cmpeq_epi64(ok64, zero), _mm256_castpd_si256(in));
    const __m128i ix = _mm_min_epi32(
        _mm_sub_epi32(_mm256_cvttpd_epi32(_mm256_blendv_pd(x_lo, qx, in)), x0), x_last);
    const __m128i iy = _mm_min_epi32(
        _mm_sub_epi32(_mm256_cvttpd_epi32(_mm256_blendv_pd(y_lo, qy, in)), y0), y_last);
    const __m256i offset = _mm256_add_epi64(_mm256_cvtepi32_epi64(ix),
                                            _mm256_mul_epi32(_mm256_cvtepi32_epi64(iy), stride));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i),
                        _mm256_blendv_epi8(other, offset, good));
  }
  inside_offsets_scalar(x, y, ok, i, n, c, out);
}

// RFM_SIMD_LEVEL=baseline (as for the batch kernels) keeps the scalar loop,
// so that the tests check both on one machine.
bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") != 0 &&
                          !(std::getenv("RFM_SIMD_LEVEL") &&
                            std::strcmp(std::getenv("RFM_SIMD_LEVEL"), "baseline") == 0);
  return yes;
}
#endif

void inside_offsets(const double* x, const double* y, const int* ok, int n, const WarpChunk36& c,
                    std::ptrdiff_t* out) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(RFM_NO_MULTIVERSION)
  if (have_avx2()) return inside_offsets_avx2(x, y, ok, n, c, out);
#endif
  inside_offsets_scalar(x, y, ok, 0, n, c, out);
}

inline bool is_valid(const std::vector<GUInt32>& mask, std::ptrdiff_t k) {
  return mask.empty() || (mask[static_cast<std::size_t>(k >> 5)] & (1U << (k & 31))) != 0;
}

// Rows [r0, r1) of the chunk with transformer (func, arg).
template <typename T>
void warp_rows(ChunkBuffers& b, GDALTransformerFunc func, void* arg, int r0, int r1,
               const std::atomic<bool>& stop, std::atomic<int>& rows_done) {
  const WarpChunk36& c = *b.chunk;
  const int w = c.dsx;
  std::vector<double> x(static_cast<std::size_t>(w)), y(x.size()), z(x.size());
  std::vector<int> ok(x.size());
  std::vector<std::ptrdiff_t> offsets(x.size());
  std::vector<double> x_centres(x.size());
  for (int i = 0; i < w; ++i) x_centres[static_cast<std::size_t>(i)] = i + 0.5 + c.dx;
  const RowContext rc{func, arg, &c};
  const std::size_t src_plane = static_cast<std::size_t>(c.ssx) * c.ssy;
  const std::size_t dst_plane = static_cast<std::size_t>(c.dsx) * c.dsy;
  const T* src = reinterpret_cast<const T*>(b.src.data());
  T* dst = reinterpret_cast<T*>(b.dst.data());
  bool any_mask = false;
  for (const auto& m : b.valid) any_mask = any_mask || !m.empty();
  for (int row = r0; row < r1 && !stop.load(std::memory_order_relaxed); ++row) {
    std::copy(x_centres.begin(), x_centres.end(), x.begin());
    std::fill(y.begin(), y.end(), row + 0.5 + c.dy);
    std::fill(z.begin(), z.end(), 0.0);
    func(arg, TRUE, w, x.data(), y.data(), z.data(), ok.data());
    // Most pixels fall well inside the window: their offsets without a
    // branch; the others (-2) through GDAL's full rule.
    inside_offsets(x.data(), y.data(), ok.data(), w, c, offsets.data());
    for (int i = 0; i < w; ++i)
      if (offsets[static_cast<std::size_t>(i)] == -2)
        offsets[static_cast<std::size_t>(i)] =
            source_offset(rc, i, row, x.data(), y.data(), ok.data());
    const std::size_t line = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
    for (int band = 0; band < b.bands; ++band) {
      const T* s = src + band * src_plane;
      T* d = dst + band * dst_plane + line;
      const std::vector<GUInt32>& mask = b.valid[static_cast<std::size_t>(band)];
      if (!any_mask || mask.empty()) {
        for (int i = 0; i < w; ++i) {
          const std::ptrdiff_t k = offsets[static_cast<std::size_t>(i)];
          if (k >= 0) d[i] = s[k];
        }
      } else {
        for (int i = 0; i < w; ++i) {
          const std::ptrdiff_t k = offsets[static_cast<std::size_t>(i)];
          if (k >= 0 && is_valid(mask, k)) d[i] = s[k];
        }
      }
    }
    rows_done.fetch_add(1, std::memory_order_relaxed);
  }
}

using RowsFn = void (*)(ChunkBuffers&, GDALTransformerFunc, void*, int, int,
                        const std::atomic<bool>&, std::atomic<int>&);

RowsFn rows_function(GDALDataType t) {
  switch (t) {
    case GDT_Byte:
      return warp_rows<std::uint8_t>;
    case GDT_UInt16:
    case GDT_Int16:
      return warp_rows<std::uint16_t>;
    case GDT_UInt32:
    case GDT_Int32:
    case GDT_Float32:
      return warp_rows<std::uint32_t>;  // bit copies: a float is moved, not converted
    case GDT_Float64:
      return warp_rows<std::uint64_t>;
    default:
      return nullptr;
  }
}

// The per-band copies of the transformer for threads 1..n-1.
class TransformerCopies {
 public:
  ~TransformerCopies() {
    for (void* a : args_) GDALDestroyTransformer(a);
  }
  bool make(GDALTransformerFunc func, void* arg, int count) {
    if (!arg) return false;  // not one of GDAL's serializable transformers
    CPLXMLNode* tree = GDALSerializeTransformer(func, arg);
    if (!tree) return false;
    bool good = true;
    for (int i = 0; i < count && good; ++i) {
      GDALTransformerFunc f = nullptr;
      void* a = nullptr;
      good = GDALDeserializeTransformer(tree, &f, &a) == CE_None && a && f == func;
      if (a && !good) GDALDestroyTransformer(a);
      if (good) args_.push_back(a);
    }
    CPLDestroyXMLNode(tree);
    return good;
  }
  void* operator[](std::size_t i) const { return args_[i]; }

 private:
  std::vector<void*> args_;
};

// The INIT_DEST value of band `band` (GDAL's CreateDestinationBuffer).
double init_value(const GDALWarpOptions* o, int band) {
  const char* init = CSLFetchNameValue(o->papszWarpOptions, "INIT_DEST");
  if (EQUAL(init, "NO_DATA") && o->padfDstNoDataReal) return o->padfDstNoDataReal[band];
  return CPLAtof(init);  // "NO_DATA" without nodata: 0, as CPLStringToComplex
}

}  // namespace

std::string nearest_warp_limitation(GDALWarpOperationH operation) {
#if GDAL_VERSION_MAJOR != 3 || GDAL_VERSION_MINOR != 6
  (void)operation;
  return "built with a GDAL other than 3.6";
#else
  if (GDALVersionInfo("VERSION_NUM") == nullptr ||
      std::atoi(GDALVersionInfo("VERSION_NUM")) / 10000 != 306)
    return "runs with a GDAL other than 3.6";
  const GDALWarpOptions* o = static_cast<GDALWarpOperation*>(operation)->GetOptions();
  if (o->eResampleAlg != GRA_NearestNeighbour) return "resampling other than nearest";
  if (!o->hSrcDS || !o->hDstDS || o->nBandCount < 1) return "no source or destination";
  if (!copies_exactly(o->eWorkingDataType)) return "working data type";
  if (o->nSrcAlphaBand > 0 || o->nDstAlphaBand > 0) return "alpha band";
  if (o->hCutline || o->pfnSrcDensityMaskFunc || o->pfnDstDensityMaskFunc ||
      o->pfnSrcValidityMaskFunc || o->pfnDstValidityMaskFunc || o->papfnSrcPerBandValidityMaskFunc)
    return "mask or cutline";
  if (o->padfSrcNoDataImag || o->padfDstNoDataImag) return "complex nodata";
  // Options GDAL's path handles and this one does not: anything but
  // INIT_DEST (one value or NO_DATA), SAMPLE_GRID and rfm's own.
  for (char** kv = o->papszWarpOptions; kv && *kv; ++kv) {
    // EXTRA_ELTS: GDALWarpOperation::Initialize's own, the margin of its
    // source buffers for vectorized reads.
    if (is_rfm_option(*kv) || STARTS_WITH_CI(*kv, "SAMPLE_GRID=") ||
        STARTS_WITH_CI(*kv, "EXTRA_ELTS="))
      continue;
    if (STARTS_WITH_CI(*kv, "INIT_DEST=")) {
      const char* v = *kv + std::strlen("INIT_DEST=");
      if (EQUAL(v, "NO_DATA") || CPLGetValueType(v) != CPL_VALUE_STRING) continue;
    }
    return std::string("warp option ") + *kv;
  }
  if (!CSLFetchNameValue(o->papszWarpOptions, "INIT_DEST")) return "no INIT_DEST";
  for (int b = 0; b < o->nBandCount; ++b) {
    GDALRasterBandH band = GDALGetRasterBand(o->hSrcDS, o->panSrcBands[b]);
    if (!band || !GDALGetRasterBand(o->hDstDS, o->panDstBands[b])) return "band missing";
    // Without nodata, GDAL takes a per-dataset mask (GeoTIFF mask, alpha).
    if (!o->padfSrcNoDataReal && (GDALGetMaskFlags(band) & GMF_PER_DATASET))
      return "source mask band";
  }
  return {};
#endif
}

CPLErr nearest_warp(GDALWarpOperationH operation, int width, int height, int threads) {
  auto& op = *static_cast<GDALWarpOperation*>(operation);
  const GDALWarpOptions* o = op.GetOptions();
  std::vector<WarpChunk36> chunks;
  if (!collect_chunks(op, width, height, chunks)) {
    CPLError(CE_Failure, CPLE_AppDefined, "unexpected chunk list from GDAL's warper");
    return CE_Failure;
  }
  const GDALDataType wt = o->eWorkingDataType;
  const RowsFn rows = rows_function(wt);
  GDALProgressFunc progress = o->pfnProgress ? o->pfnProgress : GDALDummyProgress;
  threads = std::max(1, threads);
  TransformerCopies copies;
  if (threads > 1 && !copies.make(o->pfnTransformer, o->pTransformerArg, threads - 1))
    threads = 1;  // as GDAL: a transformer that cannot be copied warps on one thread
  double total = 0.0, done = 0.0;
  for (const WarpChunk36& c : chunks) total += static_cast<double>(c.dsx) * c.dsy;
  if (!progress(0.0, "", o->pProgressArg)) {
    CPLError(CE_Failure, CPLE_UserInterrupt, "User terminated");
    return CE_Failure;
  }
  const int word = GDALGetDataTypeSizeBytes(wt);
  ChunkBuffers b;
  b.bands = o->nBandCount;
  b.word = word;
  for (const WarpChunk36& c : chunks) {
    b.chunk = &c;
    const std::size_t dst_plane = static_cast<std::size_t>(c.dsx) * c.dsy;
    if (b.dst.size() < dst_plane * b.bands * word) b.dst.resize(dst_plane * b.bands * word);
    for (int band = 0; band < b.bands; ++band) {
      const double v = init_value(o, band);
      GDALCopyWords64(&v, GDT_Float64, 0, b.dst.data() + band * dst_plane * word, wt, word,
                      static_cast<GPtrDiff_t>(dst_plane));
    }
    b.valid.assign(static_cast<std::size_t>(b.bands), {});
    if (c.ssx > 0 && c.ssy > 0) {
      const std::size_t src_plane = static_cast<std::size_t>(c.ssx) * c.ssy;
      if (b.src.size() < src_plane * b.bands * word) b.src.resize(src_plane * b.bands * word);
      if (GDALDatasetRasterIO(o->hSrcDS, GF_Read, c.sx, c.sy, c.ssx, c.ssy, b.src.data(), c.ssx,
                              c.ssy, wt, b.bands, o->panSrcBands, 0, 0, 0) != CE_None)
        return CE_Failure;
      if (o->padfSrcNoDataReal)
        for (int band = 0; band < b.bands; ++band) {
          std::vector<GUInt32>& mask = b.valid[static_cast<std::size_t>(band)];
          mask.assign((src_plane + 31) / 32, 0xFFFFFFFFU);
          double nodata[2] = {o->padfSrcNoDataReal[band], 0.0};
          GByte* data = b.src.data() + band * src_plane * word;
          int all_valid = FALSE;
          if (GDALWarpNoDataMasker(nodata, 1, wt, c.sx, c.sy, c.ssx, c.ssy, &data, FALSE,
                                   mask.data(), &all_valid) != CE_None)
            return CE_Failure;
          if (all_valid) mask.clear();
        }
      std::atomic<bool> stop{false};
      std::atomic<int> rows_done{0};
      const int n = std::min(threads, std::max(1, c.dsy / 2));
      std::vector<std::thread> workers;
      for (int t = 1; t < n; ++t)
        workers.emplace_back(rows, std::ref(b), o->pfnTransformer,
                             copies[static_cast<std::size_t>(t - 1)],
                             static_cast<int>(static_cast<long long>(t) * c.dsy / n),
                             static_cast<int>(static_cast<long long>(t + 1) * c.dsy / n),
                             std::cref(stop), std::ref(rows_done));
      // The calling thread warps the first rows in strips, reporting
      // progress after each.
      const int own_end = static_cast<int>(static_cast<long long>(c.dsy) / n);
      constexpr int kStrip = 64;
      bool cancelled = false;
      for (int r = 0; r < own_end && !cancelled; r += kStrip) {
        rows(b, o->pfnTransformer, o->pTransformerArg, r, std::min(own_end, r + kStrip), stop,
             rows_done);
        const double f = (done + static_cast<double>(rows_done.load()) * c.dsx) / total;
        if (!progress(std::min(f, 1.0), "", o->pProgressArg)) {
          cancelled = true;
          stop = true;
        }
      }
      for (std::thread& t : workers) t.join();
      if (cancelled) {
        CPLError(CE_Failure, CPLE_UserInterrupt, "User terminated");
        return CE_Failure;
      }
    }
    if (GDALDatasetRasterIO(o->hDstDS, GF_Write, c.dx, c.dy, c.dsx, c.dsy, b.dst.data(), c.dsx,
                            c.dsy, wt, b.bands, o->panDstBands, 0, 0, 0) != CE_None)
      return CE_Failure;
    done += static_cast<double>(dst_plane);
    if (!progress(done / total, "", o->pProgressArg)) {
      CPLError(CE_Failure, CPLE_UserInterrupt, "User terminated");
      return CE_Failure;
    }
  }
  return CE_None;
}

}  // namespace rfm::gdal
