// The physical model of a CNES Pleiades PHR DIMAP v1 document
// (PHR_Dimap_Document, Geometric_Data.Sensor_Model_Characteristics) as an
// OrbitalPushbroom:
// * Sensor_Ephemeris.Point_List: ECEF LOCATION_VALUES (m), VELOCITY_VALUES
//   (inertial velocity in ECEF axes: omega x P is subtracted), UTC_TIME
//   every 30 s; Lagrange interpolation over 8 points;
// * Sensor_Attitudes.Polynomial_Models: quaternion components Q0 (scalar) ..
//   Q3 as polynomials of (t - OFFSET) / SCALE, t in UTC seconds of the day,
//   body -> ECEF; sampled every 10 ms and interpolated by SLERP;
// * line dating: line l (1-based, row centre) at UTC_Sensor_Model_Range.START
//   + (l - 1) * SENSOR_LINE_PERIOD (ms);
// * Sensor_Viewing_Model: detector c (1-based, FIRST_COL..LAST_COL, the
//   centre of GDAL column c - 0.5) looks along (PsiY(c - 1), -PsiX(c - 1), 1)
//   in the body frame, the polynomials giving tangents of the 0-based index;
// * no aberration or refraction correction (CNES's model applies none).
// Raster_Dimensions NCOLS/NROWS give the image size.
#pragma once

#include <memory>
#include <string>

#include "rfm/sensors/orbital_pushbroom.hpp"

namespace rfm {

OrbitalPushbroomData parse_phr_dimap_sensor_data(const std::string& text, const std::string& where);
std::unique_ptr<OrbitalPushbroom> read_phr_dimap_sensor_model(const std::string& path);

/// True for the root element of a PHR DIMAP v1 document (PHR_Dimap_Document).
bool is_phr_dimap_root_element(const std::string& name);

}  // namespace rfm
