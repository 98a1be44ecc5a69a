// Transform benchmark: rfm vs GDAL's RPC transformer, single thread, on the
// same arrays of 1e6 points, in the same run.
//
//   cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
//   cmake --build build -j2 --target transform_bench
//   build/bench/transform_bench [rpc_dataset] [points] [pairs]
//
// Default dataset: ../shared/data/rpc/shareloc/wv3_20.NTF (WorldView-3 RPC00B)
// relative to the repository; default 1000000 points, 5 pairs.
//
// It prints, for the set-up, ground->image and image+height->ground, the
// median time of each side and min/median/max of the ratio GDAL/rfm over
// pairs of runs interleaved (rfm, GDAL, rfm, GDAL, ...), and the accuracy
// each side reached (forward check: |ground_to_image(result) - target| in
// pixels). GDAL's inverse runs with RPC_PIXEL_ERROR_THRESHOLD chosen as the
// loosest value that reaches 1e-6 px on all points, i.e. at equal accuracy.
// Times are the thread's CPU time (the machine may be shared);
// RFM_BENCH_VERBOSE=1 prints every pair's times to stderr. RFM_SIMD_LEVEL=
// avx2 or =baseline forces a narrower SIMD path. Results: bench/README.md.
#include <cpl_string.h>
#include <gdal.h>
#include <gdal_alg.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"

namespace {

std::string default_dataset() {
  std::string here = __FILE__;  // <repo>/bench/transform_bench.cpp
  const std::string repo = here.substr(0, here.rfind("/bench/"));
  return repo + "/../shared/data/rpc/shareloc/wv3_20.NTF";
}

char** read_rpc_domain(const std::string& path) {
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) {
    std::fprintf(stderr, "cannot open %s\n", path.c_str());
    std::exit(2);
  }
  char** md = CSLDuplicate(GDALGetMetadata(ds, "RPC"));
  GDALClose(ds);
  if (!md) {
    std::fprintf(stderr, "%s has no RPC metadata domain\n", path.c_str());
    std::exit(2);
  }
  return md;
}

// CPU time of this thread (the machine may be shared: wall time would count
// the time other processes hold the core).
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Thread CPU seconds of one run of f.
template <class F>
double time_once(F&& f) {
  const double t0 = thread_seconds();
  f();
  return thread_seconds() - t0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// `pairs` interleaved runs of ours and theirs (a warm-up of each first):
// median seconds of each side and min/median/max of theirs / ours per pair.
struct Pairs {
  double ours = 0.0, theirs = 0.0, min = 0.0, med = 0.0, max = 0.0;
};
template <class A, class B>
Pairs interleaved(int pairs, A&& ours, B&& theirs) {
  ours();
  theirs();
  std::vector<double> a, b, r;
  for (int i = 0; i < pairs; ++i) {
    a.push_back(ours());
    b.push_back(theirs());
    if (std::getenv("RFM_BENCH_VERBOSE"))
      std::fprintf(stderr, "pair %d: %.3f ms / %.3f ms\n", i, 1e3 * a.back(), 1e3 * b.back());
    r.push_back(b.back() / a.back());
  }
  Pairs p;
  p.ours = median(a);
  p.theirs = median(b);
  p.min = *std::min_element(r.begin(), r.end());
  p.med = median(r);
  p.max = *std::max_element(r.begin(), r.end());
  return p;
}

void print_ratio(const char* what, const Pairs& p) {
  std::printf("  ratio GDAL/rfm %s: min/median/max %.1f / %.1f / %.1fx\n", what, p.min, p.med,
              p.max);
}

void* gdal_transformer(char** md, const std::vector<std::string>& options) {
  GDALRPCInfoV2 info;
  if (!GDALExtractRPCInfoV2(md, &info)) {
    std::fprintf(stderr, "GDAL refused the RPC domain\n");
    std::exit(2);
  }
  char** opts = nullptr;
  for (const std::string& o : options) opts = CSLAddString(opts, o.c_str());
  void* t = GDALCreateRPCTransformerV2(&info, FALSE, 0.0, opts);
  CSLDestroy(opts);
  return t;
}

struct Accuracy {
  double max_px = 0.0, p99_px = 0.0;
  std::size_t failed = 0;
};

// Forward check of inverse results against the targets.
Accuracy forward_check(const rfm::RfmModel& m, const std::vector<double>& lon,
                       const std::vector<double>& lat, const std::vector<double>& h,
                       const std::vector<double>& col, const std::vector<double>& row,
                       const std::vector<int>& ok) {
  const std::size_t n = lon.size();
  std::vector<double> c(n), r(n), err;
  err.reserve(n);
  rfm::ground_to_image(m, n, lon.data(), lat.data(), h.data(), c.data(), r.data());
  Accuracy a;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok[i] || !std::isfinite(c[i])) {
      ++a.failed;
      continue;
    }
    err.push_back(std::hypot(c[i] - col[i], r[i] - row[i]));
  }
  if (!err.empty()) {
    std::sort(err.begin(), err.end());
    a.max_px = err.back();
    a.p99_px = err[static_cast<std::size_t>(0.99 * static_cast<double>(err.size() - 1))];
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  GDALAllRegister();
  const std::string path = argc > 1 ? argv[1] : default_dataset();
  const std::size_t n = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1000000;
  const int pairs = std::max(3, argc > 3 ? std::atoi(argv[3]) : 5);
  char** md = read_rpc_domain(path);
  rfm::KeyValues kv;
  for (char** it = md; *it; ++it) {
    char* key = nullptr;
    const char* value = CPLParseNameValue(*it, &key);
    if (key && value) kv.emplace_back(key, value);
    CPLFree(key);
  }
  const rfm::RfmModel m = rfm::model_from_rpc_metadata(kv, path);
  std::printf("dataset: %s\npoints: %zu, single thread, %d interleaved pairs (thread CPU time)\n\n",
              path.c_str(), n, pairs);
  std::printf("start polynomial of the inverse: worst %.3g px over its fitting grid\n",
              rfm::ImageToGround(m).initial_fit_residual_px());
  // Set-up, paid once per transformer (and per clone): rfm's inverse (its
  // start polynomial) against GDAL's RPC transformer creation, each the mean
  // of 50 constructions.
  const int setups = 50;
  const Pairs setup = interleaved(
      pairs,
      [&] {
        return time_once([&] {
                 for (int i = 0; i < setups; ++i) const rfm::ImageToGround inv(m);
               }) /
               setups;
      },
      [&] {
        return time_once([&] {
                 for (int i = 0; i < setups; ++i)
                   GDALDestroyRPCTransformer(gdal_transformer(md, {}));
               }) /
               setups;
      });
  std::printf("set-up: rfm ImageToGround %.3f ms, GDAL RPC transformer %.3f ms (medians)\n\n",
              1e3 * setup.ours, 1e3 * setup.theirs);

  // Random ground points over the model's domain (fixed seed).
  const rfm::GroundBox dom = m.ground_domain();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> ux(0.0, 1.0);
  std::vector<double> lon(n), lat(n), h(n);
  for (std::size_t i = 0; i < n; ++i) {
    lon[i] = dom.min_lon + (dom.max_lon - dom.min_lon) * ux(rng);
    lat[i] = dom.min_lat + (dom.max_lat - dom.min_lat) * ux(rng);
    h[i] = dom.min_height + (dom.max_height - dom.min_height) * ux(rng);
  }
  const double per_point = 1e9 / static_cast<double>(n);

  // ---- ground -> image ---------------------------------------------------
  // GDAL transforms in place: the copies of the inputs are made outside the
  // timed call.
  std::vector<double> col(n), row(n);
  std::vector<double> gx(n), gy(n), gz(n);
  std::vector<int> gok(n);
  void* gdal_fwd = gdal_transformer(md, {});
  const Pairs fwd = interleaved(
      pairs,
      [&] {
        return time_once([&] {
          rfm::ground_to_image(m, n, lon.data(), lat.data(), h.data(), col.data(), row.data());
        });
      },
      [&] {
        std::copy(lon.begin(), lon.end(), gx.begin());
        std::copy(lat.begin(), lat.end(), gy.begin());
        std::copy(h.begin(), h.end(), gz.begin());
        return time_once([&] {
          GDALRPCTransform(gdal_fwd, TRUE, static_cast<int>(n), gx.data(), gy.data(), gz.data(),
                           gok.data());
        });
      });
  GDALDestroyRPCTransformer(gdal_fwd);
  double fwd_diff = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    fwd_diff = std::max({fwd_diff, std::fabs(gx[i] - col[i]), std::fabs(gy[i] - row[i])});
  std::printf("ground -> image\n");
  std::printf("  rfm   %8.2f ns/point\n", fwd.ours * per_point);
  std::printf("  GDAL  %8.2f ns/point\n", fwd.theirs * per_point);
  print_ratio("", fwd);
  std::printf("  max |rfm - GDAL| %.3g px\n\n", fwd_diff);

  // ---- image + height -> ground ------------------------------------------
  std::printf("image + height -> ground (targets: the images of the ground points)\n");
  // GDAL at the loosest threshold that reaches 1e-6 px on every point.
  void* gdal_inv = nullptr;
  auto run_gdal = [&] {
    std::copy(col.begin(), col.end(), gx.begin());
    std::copy(row.begin(), row.end(), gy.begin());
    std::copy(h.begin(), h.end(), gz.begin());
    return time_once([&] {
      GDALRPCTransform(gdal_inv, FALSE, static_cast<int>(n), gx.data(), gy.data(), gz.data(),
                       gok.data());
    });
  };
  const char* threshold = nullptr;
  Accuracy ga;
  for (const char* t : {"1e-6", "3e-7", "1e-7", "3e-8", "1e-8"}) {
    if (gdal_inv) GDALDestroyRPCTransformer(gdal_inv);
    gdal_inv = gdal_transformer(
        md, {std::string("RPC_PIXEL_ERROR_THRESHOLD=") + t, "RPC_MAX_ITERATIONS=100"});
    run_gdal();
    ga = forward_check(m, gx, gy, h, col, row, gok);
    std::printf("  GDAL threshold %-6s max %.3g px  p99 %.3g px  failed %zu\n", t, ga.max_px,
                ga.p99_px, ga.failed);
    threshold = t;
    if (ga.max_px <= 1e-6 && ga.failed == 0) break;
  }
  const double tolerances[2] = {1e-6, 1e-9};
  for (double tol : tolerances) {
    rfm::InverseOptions opt;
    opt.pixel_tolerance = tol;
    const rfm::ImageToGround inv(m, opt);
    std::vector<double> olon(n), olat(n);
    std::vector<rfm::InverseStatus> st(n);
    const Pairs p = interleaved(
        pairs,
        [&] {
          return time_once([&] {
            inv.solve(n, col.data(), row.data(), h.data(), olon.data(), olat.data(), st.data());
          });
        },
        run_gdal);
    std::vector<int> ok(n);
    for (std::size_t i = 0; i < n; ++i) ok[i] = st[i] == rfm::InverseStatus::Converged;
    const Accuracy a = forward_check(m, olon, olat, h, col, row, ok);
    std::printf("  rfm  tolerance %-6g %8.2f ns/point  max %.3g px  p99 %.3g px  failed %zu\n", tol,
                p.ours * per_point, a.max_px, a.p99_px, a.failed);
    std::printf("  GDAL threshold %-6s %8.2f ns/point  max %.3g px  p99 %.3g px  failed %zu\n",
                threshold, p.theirs * per_point, ga.max_px, ga.p99_px, ga.failed);
    const std::string what =
        std::string("(GDAL at ") + threshold + ", rfm at " + (tol == 1e-6 ? "1e-6" : "1e-9") + ")";
    print_ratio(what.c_str(), p);
  }
  GDALDestroyRPCTransformer(gdal_inv);
  CSLDestroy(md);
  return 0;
}
