// rfm/gdal.hpp: the front door of the gdal layer. GDAL integration: the transformer GDAL's warper
// calls, and orthorectification.
#pragma once

#include "rfm/gdal/gdal_rfm_transformer.hpp"
#include "rfm/gdal/ortho_report.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/gdal/wgs84_wkt.hpp"
