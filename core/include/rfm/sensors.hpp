// rfm/sensors.hpp: the front door of the sensors layer. Rigorous sensor models: frame camera,
// linear and orbital pushbroom, DLT, location grids.
#pragma once

#include "rfm/sensors/dlt_camera.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/sensors/orbital_pushbroom.hpp"
#include "rfm/sensors/sensor_model.hpp"
