# gdal: explicit lists; a file is part of the library only when it is named here.
set(RFM_GDAL_SOURCES
  src/gdal/gdal_rfm_transformer.cpp
  src/gdal/gdal_rpc_warp.cpp
  src/gdal/ortho_report.cpp
  src/gdal/orthorectify.cpp
  src/gdal/transformer_xml_values.cpp
  src/gdal/warp_kernel_scale.cpp
  src/gdal/warp_settings.cpp
  src/gdal/wgs84_wkt.cpp
)
# Headers of the library's own use: not installed.
set(RFM_GDAL_PRIVATE_HEADERS
  src/gdal/gdal_rpc_warp.hpp
  src/gdal/transformer_xml_values.hpp
  src/gdal/warp_kernel_scale.hpp
  src/gdal/warp_settings.hpp
)
# The public API of gdal: installed.
set(RFM_GDAL_HEADERS
  include/rfm/gdal.hpp
  include/rfm/gdal/gdal_rfm_transformer.hpp
  include/rfm/gdal/ortho_report.hpp
  include/rfm/gdal/orthorectify.hpp
  include/rfm/gdal/wgs84_wkt.hpp
)
