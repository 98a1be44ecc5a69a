# model: explicit lists; a file is part of the library only when it is named here.
set(RFM_MODEL_SOURCES
  src/model/footprint.cpp
  src/model/footprint_geojson.cpp
  src/model/ground_to_image.cpp
  src/model/image_to_ground.cpp
  src/model/inverse_rfm.cpp
  src/model/model_description.cpp
  src/model/rfm_model.cpp
)
# Headers of the library's own use: not installed.
set(RFM_MODEL_PRIVATE_HEADERS
  src/model/easting_frame.hpp
  src/model/simd.hpp
)
# The public API of model: installed.
set(RFM_MODEL_HEADERS
  include/rfm/model.hpp
  include/rfm/model/affine_correction.hpp
  include/rfm/model/fit_point.hpp
  include/rfm/model/footprint.hpp
  include/rfm/model/footprint_geojson.hpp
  include/rfm/model/ground_to_image.hpp
  include/rfm/model/image_to_ground.hpp
  include/rfm/model/inverse_rfm.hpp
  include/rfm/model/model_description.hpp
  include/rfm/model/points.hpp
  include/rfm/model/polynomial_terms.hpp
  include/rfm/model/rfm_model.hpp
)
