// rfm/formats.hpp: the front door of the formats layer. Reading and writing RFMs in the formats
// users have (RPB, _RPC.TXT, DIMAP, ALOS, DigitalGlobe XML, GDAL datasets, rfm JSON) and attaching
// them where GDAL finds them.
#pragma once

#include "rfm/formats/attach_model.hpp"
#include "rfm/formats/image_gcps.hpp"
#include "rfm/formats/model_image.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
