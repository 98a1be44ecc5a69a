// Image-space correction benchmark: ground -> image through RfmTransformer
// (the plugin's and rfm ortho's path) for the plain RFM and for the same RFM
// with a Brown-Conrady distortion and a correction grid, single thread, on
// the same arrays, interleaved A B A B ... (7 pairs).
//
//   cmake --build build --target image_correction_bench
//   cd build && bench/image_correction_bench [rpc_dataset|""] [points] [scanlines]
//
// Default dataset: ../shared/data/rpc/shareloc/wv3_20.NTF; 1000000 points in
// random order, or with "scanlines" in the order of an output grid's rows.
// It prints the time per point of each and the ratio corrected / plain
// (min, median, max over the pairs). Times are the thread's CPU time.
#include <gdal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "rfm/formats/model_io.hpp"
#include "rfm/transform/rfm_transformer.hpp"

namespace {

std::string default_dataset() {
  std::string here = __FILE__;  // <repo>/bench/image_correction_bench.cpp
  const std::string repo = here.substr(0, here.rfind("/bench/"));
  return repo + "/../shared/data/rpc/shareloc/wv3_20.NTF";
}

double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A lens distortion about the image centre and/or a 515 x 7 node grid (the
// size of the WorldView-1 fit): the work of the corrected model, whatever
// the values.
rfm::RfmModel corrected(rfm::RfmModel m, bool distortion, bool grid) {
  const rfm::ImageBox b = m.image_domain();
  const double w = b.max_col - b.min_col, h = b.max_row - b.min_row;
  rfm::BrownConradyDistortion d;
  d.principal_col = b.min_col + 0.5 * w;
  d.principal_row = b.min_row + 0.5 * h;
  d.scale_col = d.scale_row = std::max(w, h);
  d.k1 = -0.26;
  d.k2 = 0.10;
  d.k3 = -0.026;
  d.p1 = 7e-4;
  d.p2 = 2.6e-4;
  if (distortion) m.distortion = d;
  if (!grid) return m;
  rfm::CorrectionGrid g;
  g.rows = 515;
  g.cols = 7;
  g.row_spacing = h / 512.0;
  g.col_spacing = w / 4.0;
  g.row_origin = b.min_row - g.row_spacing;
  g.col_origin = b.min_col - g.col_spacing;
  for (int i = 0; i < g.rows * g.cols; ++i) {
    g.d_row.push_back(0.01 * std::sin(0.37 * i));
    g.d_col.push_back(0.01 * std::cos(0.21 * i));
  }
  m.correction_grid = g;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  GDALAllRegister();
  const std::string path = argc > 1 && argv[1][0] ? argv[1] : default_dataset();
  const std::size_t n = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1000000;
  const rfm::RfmModel plain = rfm::read_model(path);
  const rfm::RfmTransformer a(plain, {});

  // Two orders of the same kind of points over the model's domain: random
  // (fixed seed), and scanlines of an output grid as GDAL's warper asks for
  // them (west to east, north to south, a random height each).
  const rfm::GroundBox dom = plain.ground_domain();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> ux(0.0, 1.0);
  std::vector<double> lon(n), lat(n), h(n);
  const bool scanlines = argc > 3 && std::string(argv[3]) == "scanlines";
  const std::size_t side = static_cast<std::size_t>(std::sqrt(static_cast<double>(n))) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double fx =
        scanlines ? (static_cast<double>(i % side) + 0.5) / static_cast<double>(side) : ux(rng);
    const double fy =
        scanlines ? (static_cast<double>(i / side) + 0.5) / static_cast<double>(side) : ux(rng);
    lon[i] = dom.min_lon + (dom.max_lon - dom.min_lon) * fx;
    lat[i] = dom.max_lat - (dom.max_lat - dom.min_lat) * fy;
    h[i] = dom.min_height + (dom.max_height - dom.min_height) * ux(rng);
  }
  std::vector<double> x(n), y(n), z(n);
  std::vector<int> ok(n);
  // The constant height is 0; each point's height travels in z (GDAL's
  // extra height).
  auto run = [&](const rfm::RfmTransformer& t) {
    x = lon;
    y = lat;
    z = h;
    const double t0 = thread_seconds();
    t.transform(true, n, x.data(), y.data(), z.data(), ok.data());
    return thread_seconds() - t0;
  };
  std::printf(
      "dataset: %s\npoints: %zu (%s), single thread, 7 interleaved pairs plain/corrected, "
      "thread CPU time\n",
      path.c_str(), n, scanlines ? "scanline order" : "random order");
  const struct {
    const char* name;
    bool distortion, grid;
  } variants[] = {{"distortion", true, false},
                  {"grid 515 x 7", false, true},
                  {"distortion + grid", true, true}};
  for (const auto& v : variants) {
    const rfm::RfmTransformer b(corrected(plain, v.distortion, v.grid), {});
    std::vector<double> ratios, ta, tb;
    run(a);
    run(b);  // warm-up
    for (int pair = 0; pair < 7; ++pair) {
      const double pa = run(a);
      const double pb = run(b);
      ta.push_back(pa);
      tb.push_back(pb);
      ratios.push_back(pb / pa);
    }
    std::sort(ratios.begin(), ratios.end());
    std::sort(ta.begin(), ta.end());
    std::sort(tb.begin(), tb.end());
    const double per = 1e9 / static_cast<double>(n);
    std::printf(
        "ground -> image %-18s plain %.1f ns/point, corrected %.1f ns/point; ratio "
        "min %.2f median %.2f max %.2f\n",
        v.name, ta[3] * per, tb[3] * per, ratios.front(), ratios[ratios.size() / 2], ratios.back());
  }
  return 0;
}
