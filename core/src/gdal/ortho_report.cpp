#include "rfm/gdal/ortho_report.hpp"

#include "rfm/util/json_text.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

std::string ortho_result_json(const OrthoResult& r, const std::string& output_path) {
  std::string gt;
  for (std::size_t i = 0; i < r.geotransform.size(); ++i)
    gt += (i ? ", " : "") + format_double(r.geotransform[i]);
  return "{\"output\": " + json_quoted(output_path) + ", \"width\": " + std::to_string(r.width) +
         ", \"height\": " + std::to_string(r.height) + ", \"geotransform\": [" + gt +
         "], \"points\": " + std::to_string(r.points) +
         ", \"exact_points\": " + std::to_string(r.exact_points) +
         (r.vrt_transformer.empty() ? ""
                                    : ", \"vrt_transformer\": " + json_quoted(r.vrt_transformer)) +
         (r.warp_kernel.empty() ? "" : ", \"warp_kernel\": " + json_quoted(r.warp_kernel)) +
         (r.warp_kernel_reason.empty()
              ? ""
              : ", \"warp_kernel_reason\": " + json_quoted(r.warp_kernel_reason)) +
         "}";
}

}  // namespace rfm
