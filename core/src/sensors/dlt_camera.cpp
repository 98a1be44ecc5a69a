#include "rfm/sensors/dlt_camera.hpp"

#include <cmath>
#include <utility>

#include "rfm/util/error.hpp"
#include "rfm/util/vec3.hpp"

namespace rfm {

DltCamera::DltCamera(CartesianCrs crs, int width, int height, const DltParameters& parameters)
    : SensorModel(std::move(crs), width, height), l_(parameters) {
  for (double v : l_)
    if (!std::isfinite(v))
      throw Error(ErrorKind::InvalidContent, {}, "DLT camera: every parameter must be finite");
  // Rows of M (the left 3x3 of P = [M | m4]); the centre C solves M C = -m4.
  const CartesianPoint r1{l_[0], l_[1], l_[2]}, r2{l_[4], l_[5], l_[6]}, r3{l_[8], l_[9], l_[10]};
  const CartesianPoint c23 = cross(r2, r3), c31 = cross(r3, r1), c12 = cross(r1, r2);
  const double det = dot(r1, c23);
  const double scale = std::sqrt(dot(r1, r1) * dot(r2, r2) * dot(r3, r3));
  if (!(std::abs(det) > 1e-12 * scale))
    throw Error(ErrorKind::InvalidContent, {},
                "DLT camera: the parameters L1-L3, L5-L7, L9-L11 are linearly dependent: no "
                "perspective centre");
  // Cramer: C = -(m4_1 c23 + m4_2 c31 + m4_3 c12) / det, m4 = (L4, L8, 1).
  const double a = l_[3], b = l_[7], c = 1.0;
  centre_ = {-(a * c23.x + b * c31.x + c * c12.x) / det, -(a * c23.y + b * c31.y + c * c12.y) / det,
             -(a * c23.z + b * c31.z + c * c12.z) / det};
}

ImagePoint DltCamera::ground_to_image(const CartesianPoint& g) const {
  const double den = l_[8] * g.x + l_[9] * g.y + l_[10] * g.z + 1.0;
  if (den == 0.0)
    throw Error(ErrorKind::Numerical, {},
                "DLT camera: the ground point lies on the vanishing plane");
  return {(l_[0] * g.x + l_[1] * g.y + l_[2] * g.z + l_[3]) / den,
          (l_[4] * g.x + l_[5] * g.y + l_[6] * g.z + l_[7]) / den};
}

CartesianPoint DltCamera::image_to_ground(const ImagePoint& image, double h) const {
  // Points imaged at (col, row) lie on two planes: (r1 - col r3) . X + L4 - col = 0
  // and (r2 - row r3) . X + L8 - row = 0; their line passes through the centre.
  const CartesianPoint n1{l_[0] - image.col * l_[8], l_[1] - image.col * l_[9],
                          l_[2] - image.col * l_[10]};
  const CartesianPoint n2{l_[4] - image.row * l_[8], l_[5] - image.row * l_[9],
                          l_[6] - image.row * l_[10]};
  const CartesianPoint dir = cross(n1, n2);
  return intersect_height_surface(crs(), centre_, dir, h, false);
}

}  // namespace rfm
