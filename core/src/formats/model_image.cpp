#include "rfm/formats/model_image.hpp"

#include <cpl_error.h>
#include <gdal.h>

#include "formats/gdal_rpc_source.hpp"
#include "util/gdal_handles.hpp"

namespace rfm {

std::optional<ImageBox> image_box_of_model_source(const RfmModel& model) {
  if (model.source_format.rfind("GDAL_", 0) != 0) return std::nullopt;
  ensure_gdal_registered();
  GDALDatasetUniquePtr ds;
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    ds = detail::own_dataset(GDALOpenEx(
        model.source_path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  }
  if (!ds) return std::nullopt;
  const int width = ds->GetRasterXSize(), height = ds->GetRasterYSize();
  if (width <= 0 || height <= 0) return std::nullopt;
  return ImageBox{0.0, static_cast<double>(width), 0.0, static_cast<double>(height)};
}

}  // namespace rfm
