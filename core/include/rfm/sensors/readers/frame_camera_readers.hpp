// Aerial and drone frame cameras from common photogrammetry outputs, each
// image a FrameCamera (frame_camera.hpp: image plane x right / y up, camera
// looking along -z, R = Rx(omega) Ry(phi) Rz(kappa) camera -> ground, Brown
// distortion in normalized coordinates about the principal point).
//
// * orthority (leftfield-geospatial/orthority) interior parameters YAML and
//   exterior CSV:
//   - YAML: one entry per camera id with `type` (pinhole, brown, opencv;
//     fisheye is refused), `im_size: [w, h]`, `focal_len` (one value, or
//     [fx, fy] which must be equal), `sensor_size: [w, h]` (same units as
//     focal_len; without it focal_len is normalized by the image width),
//     `cx`, `cy` (principal point offsets in normalized image coordinates:
//     pixel (centre based) (w-1)/2 + max(w,h) cx), distortion k1, k2, k3, p1,
//     p2 (OpenCV convention: x right, y down; other opencv coefficients must
//     be 0).
//   - CSV: a header naming filename, x, y, z, omega, phi, kappa (degrees,
//     PATB convention = FrameCamera's omega-phi-kappa) and optionally
//     camera; comma or blank separated, values optionally quoted; or the
//     legacy header-less "name x y z omega phi kappa". The CRS: the `crs`
//     argument, else a .prj file beside the CSV (WKT or PROJ string).
// * OpenSfM / OpenDroneMap reconstruction.json: every shot of every
//   reconstruction; cameras "perspective" (focal, k1, k2) or "brown"
//   (focal_x = focal_y, c_x, c_y, k1, k2, k3, p1, p2), in normalized image
//   coordinates ((pixel + 0.5 - size/2) / max(w, h)); shot pose world ->
//   camera x_cam = Rodrigues(rotation) X + translation, camera x right, y
//   down, z forward; the world is the topocentric (east, north, up) frame at
//   reference_lla on WGS84, so each camera is expressed in ECEF (EPSG:4978).
//
// The y-down -> y-up change flips the sign of the tangential coefficient p1.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rfm/sensors/frame_camera.hpp"

namespace rfm {

struct NamedFrameCamera {
  std::string name;  ///< the image (file name without extension, or shot id)
  std::unique_ptr<FrameCamera> model;
};

/// All images of an orthority exterior file (CSV / legacy text, or
/// orthority's GeoJSON: world_crs WKT, features with filename, camera, xyz,
/// opk in radians) with the interior parameters (orthority YAML, or the
/// OpenSfM cameras of a reconstruction.json / cameras.json, ids without the
/// "v2 " prefix, as orthority reads them). Errors name the file, the line or
/// the key.
std::vector<NamedFrameCamera> read_orthority_frame_cameras(const std::string& exterior,
                                                           const std::string& interior,
                                                           const std::string& crs = "");

/// All shots of an OpenSfM/ODM reconstruction.json. The cameras' width and
/// height are those of the images OpenSfM worked on (ODM often resizes them);
/// `width` and `height`, when given (same aspect ratio), make the models for
/// the images actually delivered, since normalized coordinates scale with
/// max(w, h).
std::vector<NamedFrameCamera> read_opensfm_reconstruction(const std::string& path, int width = 0,
                                                          int height = 0);
std::vector<NamedFrameCamera> parse_opensfm_reconstruction(const std::string& text,
                                                           const ErrorLocation& where,
                                                           int width = 0, int height = 0);

/// The omega, phi, kappa angles (degrees) of a rotation R = Rx Ry Rz.
std::array<double, 3> omega_phi_kappa_of(const Matrix3& rotation);

}  // namespace rfm
