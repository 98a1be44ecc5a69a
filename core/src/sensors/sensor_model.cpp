#include "rfm/sensors/sensor_model.hpp"

#include <proj.h>

#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "util/proj_handles.hpp"

namespace rfm {

namespace {

using ContextPtr = detail::ProjContextPtr;
using detail::PjPtr;
using detail::proj_error;

// The ellipsoidal height of an ECEF point on the ellipsoid (a, b), and the
// unit normal there (the gradient of the height) when asked for.
double geodetic_height(double a, double b, const CartesianPoint& p, CartesianPoint* normal) {
  const Geodetic g = ecef_to_geodetic({a, b}, p);
  if (normal) *normal = ellipsoid_normal(g.lon, g.lat);
  return g.height;
}

}  // namespace

CartesianCrs resolve_cartesian_crs(const std::string& definition, const ErrorLocation& where) {
  ContextPtr ctx(proj_context_create());
  PjPtr crs(proj_create(ctx.get(), definition.c_str()));
  if (!crs)
    throw Error(ErrorKind::Unsupported, where,
                "PROJ does not know the CRS '" + definition + "' (" + proj_error(ctx.get()) +
                    "); expected e.g. \"EPSG:32650\" or \"EPSG:4978\"");
  if (proj_get_type(crs.get()) == PJ_TYPE_BOUND_CRS)
    crs.reset(proj_get_source_crs(ctx.get(), crs.get()));
  const PJ_TYPE type = crs ? proj_get_type(crs.get()) : PJ_TYPE_UNKNOWN;
  if (type != PJ_TYPE_PROJECTED_CRS && type != PJ_TYPE_GEOCENTRIC_CRS)
    throw Error(ErrorKind::Unsupported, where,
                "the CRS '" + definition +
                    "' is not Cartesian; expected a projected CRS (X, Y in metres, Z = "
                    "ellipsoidal height) or a geocentric CRS such as EPSG:4978");
  CartesianCrs out;
  out.definition = definition;
  const char* name = proj_get_name(crs.get());
  out.name = name ? name : definition;
  out.geocentric = type == PJ_TYPE_GEOCENTRIC_CRS;

  PjPtr cs(proj_crs_get_coordinate_system(ctx.get(), crs.get()));
  if (!cs)
    throw Error(ErrorKind::Unsupported, where,
                "cannot read the coordinate system of '" + definition + "'");
  const int axes = proj_cs_get_axis_count(ctx.get(), cs.get());
  for (int i = 0; i < axes; ++i) {
    double factor = 0.0;
    const char* unit = nullptr;
    if (!proj_cs_get_axis_info(ctx.get(), cs.get(), i, nullptr, nullptr, nullptr, &factor, &unit,
                               nullptr, nullptr) ||
        std::abs(factor - 1.0) > 1e-12)
      throw Error(ErrorKind::Unsupported, where,
                  "the CRS '" + definition + "' has an axis in " +
                      (unit ? std::string(unit) : std::string("an unknown unit")) +
                      "; expected metres");
  }
  PjPtr ellipsoid(proj_get_ellipsoid(ctx.get(), crs.get()));
  int computed = 0;
  double inv_flattening = 0.0;
  if (!ellipsoid || !proj_ellipsoid_get_parameters(ctx.get(), ellipsoid.get(), &out.semi_major,
                                                   &out.semi_minor, &computed, &inv_flattening))
    throw Error(ErrorKind::Unsupported, where, "cannot read the ellipsoid of '" + definition + "'");
  return out;
}

double height_above_ellipsoid(const CartesianCrs& crs, const CartesianPoint& p) {
  if (!crs.geocentric) return p.z;
  return geodetic_height(crs.semi_major, crs.semi_minor, p, nullptr);
}

CartesianPoint intersect_height_surface(const CartesianCrs& crs, const CartesianPoint& origin,
                                        const CartesianPoint& direction, double h, bool ray_only) {
  // Every failure: no such point on this ray (Numerical).
  const auto fail = [](const std::string& what) {
    return Error(ErrorKind::Numerical, {}, "height surface intersection: " + what);
  };
  if (!crs.geocentric) {
    if (direction.z == 0.0) throw fail("the ray is parallel to the plane Z = h");
    const double s = (h - origin.z) / direction.z;
    if (ray_only && s <= 0.0)
      throw fail("the plane Z = " + std::to_string(h) + " is behind the camera");
    CartesianPoint p = along(origin, direction, s);
    p.z = h;  // exactly on the plane
    return p;
  }
  // First the ellipsoid with semi-axes a + h, b + h (a quadratic), then
  // Newton on the true ellipsoidal height along the line.
  const double a = crs.semi_major + h, b = crs.semi_minor + h;
  if (a <= 0.0 || b <= 0.0) throw fail("height below the centre of the ellipsoid");
  const CartesianPoint os{origin.x / a, origin.y / a, origin.z / b};
  const CartesianPoint ds{direction.x / a, direction.y / a, direction.z / b};
  const double qa = dot(ds, ds), qb = 2.0 * dot(os, ds), qc = dot(os, os) - 1.0;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (qa == 0.0 || disc < 0.0)
    throw fail("the ray misses the surface at height " + std::to_string(h) + " m");
  const double root = std::sqrt(disc);
  // Numerically stable roots.
  const double q = -0.5 * (qb + std::copysign(root, qb));
  double s1 = q / qa, s2 = q != 0.0 ? qc / q : s1;
  if (s1 > s2) std::swap(s1, s2);
  double s;
  if (ray_only) {
    if (s2 <= 0.0)
      throw fail("the surface at height " + std::to_string(h) + " m is behind the camera");
    s = s1 > 0.0 ? s1 : s2;
  } else {
    s = std::abs(s1) <= std::abs(s2) ? s1 : s2;
  }
  const double norm = std::sqrt(dot(direction, direction));
  for (int i = 0; i < 50; ++i) {
    CartesianPoint normal;
    const double g =
        geodetic_height(crs.semi_major, crs.semi_minor, along(origin, direction, s), &normal) - h;
    const double slope = dot(normal, direction);
    if (slope == 0.0)
      throw fail("the ray grazes the surface at height " + std::to_string(h) + " m");
    const double step = g / slope;
    s -= step;
    if (std::abs(step) * norm < 1e-10) break;
  }
  return along(origin, direction, s);
}

SensorModel::SensorModel(CartesianCrs crs, int width, int height)
    : crs_(std::move(crs)), width_(width), height_(height) {
  if (width <= 0 || height <= 0)
    throw Error(ErrorKind::InvalidContent, {},
                "sensor model: the image size must be positive, got " + std::to_string(width) +
                    " x " + std::to_string(height));
}

SensorModel::~SensorModel() = default;

}  // namespace rfm
