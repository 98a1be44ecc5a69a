# formats: explicit lists; a file is part of the library only when it is named here.
set(RFM_FORMATS_SOURCES
  src/formats/alos_rpc_format.cpp
  src/formats/attach_model.cpp
  src/formats/dg_xml_rpc_format.cpp
  src/formats/dimap_rpc_format.cpp
  src/formats/gdal_rpc_source.cpp
  src/formats/image_gcps.cpp
  src/formats/json_model_format.cpp
  src/formats/model_image.cpp
  src/formats/model_io.cpp
  src/formats/rpb_format.cpp
  src/formats/rpc_metadata.cpp
  src/formats/rpc_text_support.cpp
  src/formats/rpc_txt_format.cpp
)
# Headers of the library's own use: not installed.
set(RFM_FORMATS_PRIVATE_HEADERS
  src/formats/alos_rpc_format.hpp
  src/formats/dg_xml_rpc_format.hpp
  src/formats/dimap_rpc_format.hpp
  src/formats/gdal_rpc_source.hpp
  src/formats/json_model_format.hpp
  src/formats/rpb_format.hpp
  src/formats/rpc_text_support.hpp
  src/formats/rpc_txt_format.hpp
)
# The public API of formats: installed.
set(RFM_FORMATS_HEADERS
  include/rfm/formats.hpp
  include/rfm/formats/attach_model.hpp
  include/rfm/formats/image_gcps.hpp
  include/rfm/formats/model_image.hpp
  include/rfm/formats/model_io.hpp
  include/rfm/formats/rpc_metadata.hpp
)
