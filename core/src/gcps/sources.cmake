# gcps: explicit lists; a file is part of the library only when it is named here.
set(RFM_GCPS_SOURCES
  src/gcps/gcp_csv_reader.cpp
  src/gcps/gcp_dataset_readers.cpp
  src/gcps/gcp_io.cpp
)
# Headers of the library's own use: not installed.
set(RFM_GCPS_PRIVATE_HEADERS
  src/gcps/gcp_readers.hpp
)
# The public API of gcps: installed.
set(RFM_GCPS_HEADERS
  include/rfm/gcps.hpp
  include/rfm/gcps/gcp_io.hpp
)
