// rfm/rfm.hpp: the whole public API of the rfm library, layer by layer.
#pragma once

#include "rfm/fit.hpp"
#include "rfm/formats.hpp"
#include "rfm/gcps.hpp"
#include "rfm/gdal.hpp"
#include "rfm/model.hpp"
#include "rfm/sensors.hpp"
#include "rfm/sensors/readers.hpp"
#include "rfm/terrain.hpp"
#include "rfm/transform.hpp"
#include "rfm/util.hpp"
#include "rfm/version.hpp"
