// rfm/model.hpp: the front door of the model layer. The Rational Function Model itself: RPC00B
// terms, the normalized forward model, its exact inverse, the fitted inverse RFM, affine
// corrections, footprints, descriptions.
#pragma once

#include "rfm/model/affine_correction.hpp"
#include "rfm/model/fit_point.hpp"
#include "rfm/model/footprint.hpp"
#include "rfm/model/footprint_geojson.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/model/inverse_rfm.hpp"
#include "rfm/model/model_description.hpp"
#include "rfm/model/points.hpp"
#include "rfm/model/polynomial_terms.hpp"
#include "rfm/model/rfm_model.hpp"
