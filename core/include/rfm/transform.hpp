// rfm/transform.hpp: the front door of the transform layer. RfmTransformer: ground <-> image
// through any RFM rfm reads, with heights from a DEM or a constant.
#pragma once

#include "rfm/transform/rfm_transformer.hpp"
