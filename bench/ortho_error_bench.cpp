// Helper of bench/ortho_row.sh (not run by CI).
//   ortho_error_bench scene WORK N IMAGE
//     writes WORK/dem.tif (a synthetic 1" DEM under IMAGE, the QuickBird-2
//     crop of ../shared/data) and WORK/floor.vrt (the image with a plain
//     geotransform over its footprint), prints "IMAGE -te ... -tr ..." for
//     an N x N output grid in EPSG:4326.
//   ortho_error_bench error IMAGE DEM|height=H ET KNOTS XMIN YMIN XMAX YMAX N
//     prints the largest distance (source pixels) between each side's
//     mapping at threshold ET and its exact mapping, over every output pixel
//     centre, rows of the full width: "rfm A px, GDAL B px".
//     rfm: RFMApproxTransformer with KNOTS; GDAL: GDALApproxTransformer
//     around GenImgProj(RPC[, RPC_DEM]), what gdalwarp -et ET builds.
#include <cpl_conv.h>
#include <gdal.h>
#include <gdal_alg.h>
#include <ogr_srs_api.h>

#include <algorithm>
#include <array>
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

int scene(const std::string& work, int n, const std::string& qb) {
  if (!fs::exists(qb)) {
    std::fprintf(stderr, "missing %s\n", qb.c_str());
    return 1;
  }
  fs::create_directories(work);
  const bench::LonLatBox box = bench::qb2_footprint(qb);
  const double lo0 = box.lon0, lo1 = box.lon1, la0 = box.lat0, la1 = box.lat1;
  // Hills of about 1 km wavelength on 1" (30 m) posts, as in ortho_bench.
  const std::string dem = work + "/dem.tif";
  if (!bench::write_hills_dem(dem, box, 1)) return 1;
  // The floor: the same image with a plain north-up geotransform over the
  // footprint (GDAL then uses no sensor model).
  const std::string floor = work + "/floor.vrt";
  const std::string cmd = "gdal_translate -q -of VRT -a_srs EPSG:4326 -a_ullr " +
                          std::to_string(lo0) + " " + std::to_string(la1) + " " +
                          std::to_string(lo1) + " " + std::to_string(la0) + " " + qb + " " + floor;
  if (std::system(cmd.c_str()) != 0) return 1;
  std::printf("%s -te %.10f %.10f %.10f %.10f -tr %.12g %.12g\n", qb.c_str(), lo0, la0, lo1, la1,
              (lo1 - lo0) / n, (la1 - la0) / n);
  return 0;
}

int error(int argc, char** argv) {
  if (argc < 11) return 2;
  const std::string image = argv[2], heights = argv[3];
  const double et = std::atof(argv[4]);
  const int knots = std::atoi(argv[5]);
  const double x0 = std::atof(argv[6]), y0 = std::atof(argv[7]), x1 = std::atof(argv[8]),
               y1 = std::atof(argv[9]);
  const int n = std::atoi(argv[10]);
  const std::array<double, 6> gt = {x0, (x1 - x0) / n, 0, y1, 0, -(y1 - y0) / n};
  const bool terrain = argc > 11 && std::string(argv[11]) == "terrain";

  GDALDatasetH src = GDALOpen(image.c_str(), GA_ReadOnly);
  std::vector<std::string> opts = {"METHOD=RPC", "DST_SRS=EPSG:4326"};
  RfmTransformerOptions o;
  if (heights.rfind("height=", 0) == 0) {
    o.heights.constant = std::atof(heights.c_str() + 7);
    opts.push_back("RPC_HEIGHT=" + std::to_string(o.heights.constant));
  } else {
    o.heights.dem_path = heights;
    opts.push_back("RPC_DEM=" + heights);
  }
  std::vector<const char*> to;
  for (const auto& s : opts) to.push_back(s.c_str());
  to.push_back(nullptr);
  void* g_exact = GDALCreateGenImgProjTransformer2(src, nullptr, const_cast<char**>(to.data()));
  double g[6];
  std::copy(gt.begin(), gt.end(), g);
  GDALSetGenImgProjTransformerDstGeoTransform(g_exact, g);
  const RfmTransformer t(read_model(image), o);
  GDALTransformerFunc fe = nullptr, fa = nullptr;
  void* r_exact = create_ortho_transformer(t, wgs84_wkt(), gt, 0.0, knots, &fe);
  double dev_r = 0.0, dev_g = 0.0;
  if (et > 0) {
    void* r_approx = create_ortho_transformer(t, wgs84_wkt(), gt, et, knots, &fa, terrain);
    dev_r = max_deviation(fa, r_approx, fe, r_exact, n, n);
    GDALDestroyTransformer(r_approx);
    void* g_approx = GDALCreateApproxTransformer(GDALGenImgProjTransform, g_exact, et);
    dev_g = max_deviation(GDALApproxTransform, g_approx, GDALGenImgProjTransform, g_exact, n, n);
    GDALDestroyApproxTransformer(g_approx);
  }
  GDALDestroyTransformer(r_exact);
  GDALDestroyGenImgProjTransformer(g_exact);
  GDALClose(src);
  std::printf("max error vs exact: rfm %.3g px, GDAL %.3g px\n", dev_r, dev_g);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  GDALAllRegister();
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "scene" && argc == 5) return scene(argv[2], std::atoi(argv[3]), argv[4]);
  if (mode == "error") return error(argc, argv);
  std::fprintf(stderr,
               "usage: ortho_error_bench scene WORK N IMAGE\n"
               "       ortho_error_bench error IMAGE DEM|height=H ET KNOTS XMIN YMIN XMAX YMAX N "
               "[terrain]\n");
  return 2;
}
