// rfm/sensors/readers.hpp: the front door of the sensors/readers layer. Rigorous sensor models
// from files: rfm's rigorous JSON and vendor/photogrammetry metadata (DigitalGlobe, Pleiades, SPOT,
// OpenSfM, orthority).
#pragma once

#include "rfm/sensors/readers/frame_camera_readers.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/sensors/readers/sensor_model_io.hpp"
