// gdal_RFM.so: GDAL loads it from GDAL_DRIVER_PATH (or the system plugin
// folder) in GDALAllRegister() and calls GDALRegister_RFM. It registers the
// RFMTransformer and RFMApproxTransformer deserializers, so warped VRTs whose
// GenImgProjTransformer nests <SrcRFMTransformer> open in every GDAL program,
// and a driver "RFM" without an Open method, which only makes the plugin
// visible (`gdalinfo --format RFM`).
#include <gdal.h>
#include <gdal_priv.h>

#include "rfm/gdal/gdal_rfm_transformer.hpp"

extern "C" void CPL_DLL GDALRegister_RFM();

void GDALRegister_RFM() {
  if (!GDAL_CHECK_VERSION("RFM")) return;
  rfm::gdal::register_deserializers();
  if (GDALGetDriverByName("RFM") != nullptr) return;
  auto* driver = new GDALDriver();
  driver->SetDescription("RFM");
  driver->SetMetadataItem(GDAL_DMD_LONGNAME,
                          "rfm: RFM transformer for warped VRTs (no datasets of its own)");
  driver->SetMetadataItem(GDAL_DMD_HELPTOPIC, "docs/plugin.md");
  GetGDALDriverManager()->RegisterDriver(driver);
}
