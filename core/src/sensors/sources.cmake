# sensors: explicit lists; a file is part of the library only when it is named here.
set(RFM_SENSORS_SOURCES
  src/sensors/dlt_camera.cpp
  src/sensors/frame_camera.cpp
  src/sensors/linear_pushbroom.cpp
  src/sensors/location_grid_model.cpp
  src/sensors/orbital_pushbroom.cpp
  src/sensors/sensor_model.cpp
)
# Headers of the library's own use: not installed.
set(RFM_SENSORS_PRIVATE_HEADERS
  src/sensors/location_grid_model.hpp
)
# The public API of sensors: installed.
set(RFM_SENSORS_HEADERS
  include/rfm/sensors.hpp
  include/rfm/sensors/dlt_camera.hpp
  include/rfm/sensors/frame_camera.hpp
  include/rfm/sensors/linear_pushbroom.hpp
  include/rfm/sensors/orbital_pushbroom.hpp
  include/rfm/sensors/sensor_model.hpp
)
