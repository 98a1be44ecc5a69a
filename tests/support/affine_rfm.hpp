// RFMs whose ground -> image has a closed form, so tests can state the exact
// pixel a model must give.
#pragma once

#include "rfm/model/rfm_model.hpp"

namespace rfm::test {

/// Denominators 1 and every numerator term 0, normalised by line_off 200,
/// samp_off 100, lat 45 +- 0.1, lon 7 +- 0.2, height 500 +- 300, line_scale
/// 80, samp_scale 50: tests set the numerator terms they need.
RfmModel unit_denominator_rfm();

/// col = 100 + 50 L (+0.5 GDAL shift), row = 200 - 80 P (+0.5).
RfmModel affine_rfm();

}  // namespace rfm::test
