# util: explicit lists; a file is part of the library only when it is named here.
set(RFM_UTIL_SOURCES
  src/util/error.cpp
  src/util/version.cpp
  src/util/atomic_file.cpp
  src/util/distinct_files.cpp
  src/util/geodesy.cpp
  src/util/json_text.cpp
  src/util/metres_per_degree.cpp
  src/util/number_text.cpp
  src/util/temporary_files.cpp
  src/util/utc_time.cpp
  src/util/vsi_input.cpp
)
# Headers of the library's own use: not installed.
set(RFM_UTIL_PRIVATE_HEADERS
  src/util/cpl_xml_document.hpp
  src/util/gdal_handles.hpp
  src/util/open_failure.hpp
  src/util/proj_handles.hpp
  src/util/utc_time.hpp
  src/util/vsi_input.hpp
)
# The public API of util: installed.
set(RFM_UTIL_HEADERS
  include/rfm/util.hpp
  include/rfm/util/atomic_file.hpp
  include/rfm/util/distinct_files.hpp
  include/rfm/util/error.hpp
  include/rfm/util/geodesy.hpp
  include/rfm/util/json_text.hpp
  include/rfm/util/metres_per_degree.hpp
  include/rfm/util/number_text.hpp
  include/rfm/util/temporary_files.hpp
  include/rfm/util/text.hpp
  include/rfm/util/vec3.hpp
)
