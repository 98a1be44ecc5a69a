// Three-vectors and 3x3 matrices for the sensor models: points and
// directions in a Cartesian CRS (metres), rotations between frames. Small
// value types with the handful of operations the models need, so that every
// file uses the same ones.
#pragma once

#include <array>
#include <cmath>

namespace rfm {

/// A point or a direction in a Cartesian frame.
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// Row-major 3x3 matrix.
using Matrix3 = std::array<std::array<double, 3>, 3>;

inline Vec3 add(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 scale(const Vec3& a, double s) {
  return {a.x * s, a.y * s, a.z * s};
}
/// origin + s * direction.
inline Vec3 along(const Vec3& origin, const Vec3& direction, double s) {
  return {origin.x + s * direction.x, origin.y + s * direction.y, origin.z + s * direction.z};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
/// a / |a| (non-finite for the zero vector).
inline Vec3 unit(const Vec3& a) {
  return scale(a, 1.0 / norm(a));
}
inline bool finite(const Vec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

/// m v.
inline Vec3 matrix_times(const Matrix3& m, const Vec3& v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
          m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}
/// m^T v (the inverse rotation).
inline Vec3 transposed_times(const Matrix3& m, const Vec3& v) {
  return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
          m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
          m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
}
/// a b.
inline Matrix3 multiply(const Matrix3& a, const Matrix3& b) {
  Matrix3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}
inline Matrix3 transpose(const Matrix3& a) {
  Matrix3 t{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = a[j][i];
  return t;
}

}  // namespace rfm
