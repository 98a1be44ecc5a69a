// Orthorectification benchmark: rfm ortho against gdalwarp -rpc -to RPC_DEM=
// on the same image, DEM and output grid, single-threaded and with
// -multi -wo NUM_THREADS=2: wall time (best of 3 runs of the CLIs) and the
// largest geometric deviation (source pixels) of each from its exact mapping
// over every output pixel.
//   build/bench/ortho_bench [WORK_DIR]      (not run by CI)
// Scenes: the sample (samples/ortho) on a 0.5 m grid, and the real
// QuickBird-2 crop of ../shared/data (its RPC) on synthetic 30 m and 90 m
// DEMs.
#include <cpl_conv.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <ogr_srs_api.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "ortho_scene.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/orthorectify.hpp"

namespace fs = std::filesystem;
using namespace rfm;
using bench::max_deviation;
using bench::wgs84_wkt;

namespace {

struct Timing {
  double wall = 1e300, cpu = 1e300;  // seconds, best of the runs
};

double children_cpu() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Wall and CPU (user + system of the child) time; the machine is shared, so
// CPU time is the steadier of the two.
Timing time_command(const std::string& cmd, int runs = 3) {
  Timing best;
  for (int i = 0; i < runs; ++i) {
    const double c0 = children_cpu();
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system((cmd + " > /dev/null 2>&1").c_str()) != 0) {
      std::fprintf(stderr, "failed: %s\n", cmd.c_str());
      std::exit(1);
    }
    best.wall = std::min(
        best.wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    best.cpu = std::min(best.cpu, children_cpu() - c0);
  }
  return best;
}

struct Scene {
  std::string name, image, dem, te, tr;
  std::array<double, 6> gt;
  int w, h;
};

void run_scene(const Scene& s, const std::string& rfm, const std::string& work) {
  std::printf("\n== %s: %d x %d output pixels (%s %s)\n", s.name.c_str(), s.w, s.h, s.te.c_str(),
              s.tr.c_str());
  const std::string grid = " " + s.te + " " + s.tr + " -r near -overwrite -q ";
  const std::string gw = "gdalwarp -rpc -to RPC_DEM=" + s.dem + grid + s.image + " ";
  const std::string ro = rfm + " ortho " + s.image + " ";
  const std::string mt = " -multi -wo NUM_THREADS=2";
  const Timing t_gw = time_command(gw + work + "/gw.tif");
  const Timing t_gw_et0 = time_command(gw + "-et 0 " + work + "/gw_et0.tif", 1);
  const Timing t_gw_m = time_command(gw + mt + " " + work + "/gw_m.tif");
  const Timing t_ro = time_command(ro + work + "/ro.tif --dem " + s.dem + grid);
  const Timing t_ro_m = time_command(ro + work + "/ro_m.tif --dem " + s.dem + grid + mt);
  const Timing t_rt = time_command(ro + work + "/rt.tif --no-terrain-approx --dem " + s.dem + grid);

  // gdalwarp's own approximation: does its default differ from -et 0?
  std::string cmp = "gdalcompare.py " + work + "/gw.tif " + work + "/gw_et0.tif";
  const bool gw_exact = std::system((cmp + " > /dev/null 2>&1").c_str()) == 0;

  // Geometric deviations from the exact mappings.
  GDALDatasetH src = GDALOpen(s.image.c_str(), GA_ReadOnly);
  const std::string dem_opt = "RPC_DEM=" + s.dem;
  const char* to[] = {"METHOD=RPC", dem_opt.c_str(), "DST_SRS=EPSG:4326", nullptr};
  void* g_exact = GDALCreateGenImgProjTransformer2(src, nullptr, const_cast<char**>(to));
  double gt[6];
  std::copy(s.gt.begin(), s.gt.end(), gt);
  GDALSetGenImgProjTransformerDstGeoTransform(g_exact, gt);
  void* g_approx = GDALCreateApproxTransformer(GDALGenImgProjTransform, g_exact, 0.125);
  RfmTransformerOptions o;
  o.heights.dem_path = s.dem;
  const RfmTransformer t(read_model(s.image), o);
  GDALTransformerFunc fe = nullptr, fa = nullptr;
  void* r_exact = create_ortho_transformer(t, wgs84_wkt(), s.gt, 0.0, 16, &fe);
  void* r_approx = create_ortho_transformer(t, wgs84_wkt(), s.gt, 0.01, 256, &fa, true);
  const double dev_ro = max_deviation(fa, r_approx, fe, r_exact, s.w, s.h);
  GDALTransformerFunc ft = nullptr;
  void* r_terrain = create_ortho_transformer(t, wgs84_wkt(), s.gt, 0.01, 16, &ft, false);
  const double dev_rt = max_deviation(ft, r_terrain, fe, r_exact, s.w, s.h);
  GDALDestroyTransformer(r_terrain);
  const double dev_gw_approx =
      max_deviation(GDALApproxTransform, g_approx, GDALGenImgProjTransform, g_exact, s.w, s.h);
  const double dev_between = max_deviation(fe, r_exact, GDALGenImgProjTransform, g_exact, s.w, s.h);
  GDALDestroyApproxTransformer(g_approx);
  GDALDestroyGenImgProjTransformer(g_exact);
  GDALDestroyTransformer(r_exact);
  GDALDestroyTransformer(r_approx);
  GDALClose(src);

  std::printf("gdalwarp default output %s its -et 0 output (exact per pixel)\n",
              gw_exact ? "equals" : "DIFFERS FROM");
  std::printf("%-40s %17s %17s %11s\n", "", "1 thread wall/cpu", "-multi wall/cpu", "max dev px");
  auto row = [](const char* name, const Timing& a, const Timing* b, double dev) {
    std::printf("%-40s %7.3fs %7.3fs ", name, a.wall, a.cpu);
    if (b)
      std::printf("%7.3fs %7.3fs ", b->wall, b->cpu);
    else
      std::printf("%17s ", "");
    std::printf("%11.3g\n", dev);
  };
  row("gdalwarp -rpc -to RPC_DEM (default)", t_gw, &t_gw_m, gw_exact ? 0.0 : dev_gw_approx);
  row("gdalwarp ... -et 0", t_gw_et0, nullptr, 0.0);
  row("rfm ortho --dem (default -et 0.01)", t_ro, &t_ro_m, dev_ro);
  row("rfm ortho --dem --no-terrain-approx", t_rt, nullptr, dev_rt);
  std::printf(
      "speed-up rfm / gdalwarp: wall %.2fx single, %.2fx -multi; cpu %.2fx single, "
      "%.2fx -multi\n",
      t_gw.wall / t_ro.wall, t_gw_m.wall / t_ro_m.wall, t_gw.cpu / t_ro.cpu,
      t_gw_m.cpu / t_ro_m.cpu);
  std::printf("GDAL's ApproxTransformer at gdalwarp's 0.125 px would deviate up to %.3g px\n",
              dev_gw_approx);
  std::printf("exact mappings, rfm vs GDAL: max %.3g px apart\n", dev_between);
}

}  // namespace

int main(int argc, char** argv) {
  GDALAllRegister();
  const std::string work = argc > 1 ? argv[1] : "/tmp/rfm_ortho_bench";
  fs::create_directories(work);
  const fs::path self = fs::absolute(argv[0]).parent_path();
  const std::string rfm = (self / ".." / "converter" / "rfm").lexically_normal().string();
  const fs::path root = fs::path(__FILE__).parent_path().parent_path();
  const std::string samples = (root / "samples" / "ortho").string();

  Scene a{"sample 600 x 400 image on a 0.5 m grid",
          samples + "/ortho_image.tif",
          samples + "/ortho_dem.tif",
          "-te 6.9925 44.9965 7.0075 45.0035",
          "-tr 0.000005 0.000005",
          {6.9925, 5e-6, 0, 45.0035, 0, -5e-6},
          3000,
          1400};
  run_scene(a, rfm, work);

  // The QuickBird-2 crop with its own RPC, on a synthetic 1 arc-second DEM.
  const std::string qb =
      (root.parent_path() / "shared/data/rpc/orthority/qb2_basic1b.tif").string();
  if (!fs::exists(qb)) {
    std::printf("\n(no %s: QuickBird scene skipped)\n", qb.c_str());
    return 0;
  }
  const bench::LonLatBox box = bench::qb2_footprint(qb);
  const double lo0 = box.lon0, lo1 = box.lon1, la0 = box.lat0, la1 = box.lat1;
  // The same hills (wavelengths of about 1 km, slopes up to about 40
  // degrees) sampled with 1" (30 m, SRTM1-like) and 3" (90 m) posts; output
  // grids 2x and 4x finer than the image's sampling along each axis (the
  // crop is a downsampled product, about 7 m per pixel).
  for (const auto& [arcsec, oversampling] : {std::pair{1, 4}, std::pair{1, 2}, std::pair{3, 2}}) {
    const double res = std::sqrt((lo1 - lo0) * (la1 - la0) / (850.0 * 1450.0)) / oversampling;
    const int w = static_cast<int>((lo1 - lo0) / res), hh = static_cast<int>((la1 - la0) / res);
    char te[200], tr[100];
    std::snprintf(te, sizeof te, "-te %.10f %.10f %.10f %.10f", lo0, la1 - hh * res, lo0 + w * res,
                  la1);
    std::snprintf(tr, sizeof tr, "-tr %.10g %.10g", res, res);
    const std::string dem = work + "/qb_dem_" + std::to_string(arcsec) + "s.tif";
    if (!bench::write_hills_dem(dem, box, arcsec)) return 1;
    Scene b{"QuickBird-2 crop (850 x 1450), synthetic DEM with " + std::to_string(arcsec * 30) +
                " m posts, " + std::to_string(oversampling) + "x finer grid",
            qb,
            dem,
            te,
            tr,
            {lo0, res, 0, la1, 0, -res},
            w,
            hh};
    run_scene(b, rfm, work);
  }
  return 0;
}
