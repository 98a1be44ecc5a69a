// GCP files: CSV, QGIS .points and GeoJSON, read from GDAL's in-memory file
// system (the readers take paths); the first byte picks the format, the
// rest is the file.
#include <cpl_vsi.h>

#include "fuzz_support.hpp"
#include "rfm/gcps/gcp_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kNames[] = {"/vsimem/fuzz.csv", "/vsimem/fuzz.points",
                                       "/vsimem/fuzz.geojson"};
  const char* name = kNames[data[0] % 3];
  VSILFILE* f = VSIFileFromMemBuffer(name, const_cast<GByte*>(data + 1), size - 1, FALSE);
  if (!f) return 0;
  VSIFCloseL(f);
  rfm::fuzz::only_rfm_errors([&] { rfm::read_gcps(name); });
  VSIUnlink(name);
  return 0;
}
