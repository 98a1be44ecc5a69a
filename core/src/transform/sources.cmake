# transform: explicit lists; a file is part of the library only when it is named here.
set(RFM_TRANSFORM_SOURCES
  src/transform/rfm_transformer.cpp
)
# Headers of the library's own use: not installed.
set(RFM_TRANSFORM_PRIVATE_HEADERS
)
# The public API of transform: installed.
set(RFM_TRANSFORM_HEADERS
  include/rfm/transform.hpp
  include/rfm/transform/rfm_transformer.hpp
)
