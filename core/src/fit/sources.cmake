# fit: explicit lists; a file is part of the library only when it is named here.
set(RFM_FIT_SOURCES
  src/fit/fit_normalization.cpp
  src/fit/fit_report.cpp
  src/fit/fit_requirements.cpp
  src/fit/fitted_model_finish.cpp
  src/fit/gcp_fit.cpp
  src/fit/rational_fit.cpp
  src/fit/regularized_least_squares.cpp
  src/fit/rfm_fit.cpp
  src/fit/rpc_refinement.cpp
  src/fit/terrain_independent_points.cpp
  src/fit/tikhonov_regularization.cpp
)
# Headers of the library's own use: not installed.
set(RFM_FIT_PRIVATE_HEADERS
  src/fit/outlier_rejection.hpp
  src/fit/rational_fit.hpp
  src/fit/regularized_least_squares.hpp
  src/fit/unwrapped_longitude.hpp
)
# The public API of fit: installed.
set(RFM_FIT_HEADERS
  include/rfm/fit.hpp
  include/rfm/fit/fit_normalization.hpp
  include/rfm/fit/fit_report.hpp
  include/rfm/fit/fit_requirements.hpp
  include/rfm/fit/fitted_model_finish.hpp
  include/rfm/fit/gcp_fit.hpp
  include/rfm/fit/rfm_fit.hpp
  include/rfm/fit/rpc_refinement.hpp
  include/rfm/fit/terrain_independent_points.hpp
  include/rfm/fit/tikhonov_regularization.hpp
)
