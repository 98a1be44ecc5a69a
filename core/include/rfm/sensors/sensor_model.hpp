// Rigorous sensor models (Gong & Zhang 2003, section 2: eq. 5 frame camera,
// eq. 7 linear pushbroom, eq. 8 DLT) behind one interface, so that the
// terrain-independent fit (terrain_independent_points.hpp) treats them alike.
//
// Conventions (explicit, as COLMAP does for its camera models):
// * Ground coordinates are Cartesian, in metres, in the model's CRS: either a
//   projected CRS (X, Y; Z = ellipsoidal height) or a geocentric one (ECEF).
// * "At height h" is the plane Z = h in a projected CRS and the surface of
//   ellipsoidal height h (the ellipsoid raised by h along its normals) in a
//   geocentric CRS.
// * Image coordinates follow GDAL: (0,0) is the top-left corner of the
//   top-left pixel, col to the right, row down.
#pragma once

#include <string>

#include "rfm/model/points.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/vec3.hpp"

namespace rfm {

/// A point in a Cartesian CRS, metres (or a direction in it).
using CartesianPoint = Vec3;

/// A Cartesian CRS as PROJ resolved it.
struct CartesianCrs {
  std::string definition;  ///< as the user gave it, e.g. "EPSG:32650"
  std::string name;        ///< PROJ's name of the CRS
  bool geocentric = false;
  double semi_major = 0.0;  ///< of the CRS's ellipsoid, metres
  double semi_minor = 0.0;
};

/// Resolves `definition` through PROJ. Throws rfm::Error (unsupported, at
/// `where`) unless it is a projected CRS with metre axes or a geocentric CRS.
CartesianCrs resolve_cartesian_crs(const std::string& definition, const ErrorLocation& where);

/// The ellipsoidal height of a point: z in a projected CRS, the geodetic
/// height above the ellipsoid in a geocentric one.
double height_above_ellipsoid(const CartesianCrs& crs, const CartesianPoint& p);

/// Where the line origin + s * direction meets the surface "at height h".
/// With `ray_only` only s > 0 is accepted (a camera ray); otherwise the
/// intersection nearest to the origin on the whole line. Throws rfm::Error
/// (ErrorKind::Numerical) when there is none.
CartesianPoint intersect_height_surface(const CartesianCrs& crs, const CartesianPoint& origin,
                                        const CartesianPoint& direction, double h, bool ray_only);

class SensorModel {
 public:
  SensorModel(CartesianCrs crs, int width, int height);
  virtual ~SensorModel();

  /// "frame", "linear_pushbroom" or "dlt" (the JSON "type").
  virtual const char* type() const = 0;
  /// Ground (model CRS) -> image (GDAL convention). Throws rfm::Error when
  /// the point cannot be imaged (behind the camera, no sensor line instant).
  virtual ImagePoint ground_to_image(const CartesianPoint& ground) const = 0;
  /// Image (GDAL convention) + ellipsoidal height -> ground (model CRS): the
  /// image ray intersected with the surface at height h.
  virtual CartesianPoint image_to_ground(const ImagePoint& image, double height) const = 0;

  const CartesianCrs& crs() const { return crs_; }
  int width() const { return width_; }
  int height() const { return height_; }

  /// Ellipsoidal height of a ground point in this model's CRS.
  double height_of(const CartesianPoint& p) const { return height_above_ellipsoid(crs_, p); }

 protected:
  SensorModel(const SensorModel&) = default;
  SensorModel& operator=(const SensorModel&) = default;

 private:
  CartesianCrs crs_;
  int width_ = 0, height_ = 0;
};

}  // namespace rfm
