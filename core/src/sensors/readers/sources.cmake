# sensors/readers: explicit lists; a file is part of the library only when it is named here.
set(RFM_SENSORS_READERS_SOURCES
  src/sensors/readers/dg_xml_sensor_model.cpp
  src/sensors/readers/dimap_v2_sensor_model.cpp
  src/sensors/readers/frame_camera_readers.cpp
  src/sensors/readers/phr_dimap_sensor_model.cpp
  src/sensors/readers/pushbroom_metadata.cpp
  src/sensors/readers/rigorous_model_json.cpp
  src/sensors/readers/sensor_metadata_support.cpp
  src/sensors/readers/sensor_model_io.cpp
  src/sensors/readers/spot_dimap_sensor_model.cpp
)
# Headers of the library's own use: not installed.
set(RFM_SENSORS_READERS_PRIVATE_HEADERS
  src/sensors/readers/dg_xml_sensor_model.hpp
  src/sensors/readers/dimap_v2_sensor_model.hpp
  src/sensors/readers/phr_dimap_sensor_model.hpp
  src/sensors/readers/pushbroom_metadata.hpp
  src/sensors/readers/sensor_metadata_support.hpp
  src/sensors/readers/spot_dimap_sensor_model.hpp
)
# The public API of sensors/readers: installed.
set(RFM_SENSORS_READERS_HEADERS
  include/rfm/sensors/readers.hpp
  include/rfm/sensors/readers/frame_camera_readers.hpp
  include/rfm/sensors/readers/rigorous_model_json.hpp
  include/rfm/sensors/readers/sensor_model_io.hpp
)
