// A program outside the project that uses the installed rfm package: reads a
// model and prints the image position of its normalization centre.
#include <cstdio>

// The umbrella header: every installed header must compile on its own.
#include "rfm/rfm.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const rfm::RfmModel m = rfm::read_model(argv[1]);
  const rfm::ImagePoint p =
      rfm::ground_to_image(m, {m.norm.lon_off, m.norm.lat_off, m.norm.height_off});
  std::printf("%.6f %.6f\n", p.col, p.row);
  return 0;
}
