#include "support/affine_rfm.hpp"

namespace rfm::test {

RfmModel unit_denominator_rfm() {
  RfmModel m;
  m.norm = {200.0, 100.0, 45.0, 7.0, 500.0, 80.0, 50.0, 0.1, 0.2, 300.0};
  m.line_den[0] = 1.0;
  m.samp_den[0] = 1.0;
  return m;
}

RfmModel affine_rfm() {
  RfmModel m = unit_denominator_rfm();
  m.line_num[2] = -1.0;
  m.samp_num[1] = 1.0;
  return m;
}

}  // namespace rfm::test
