// The physical model of an Airbus DIMAP v2 document (SPOT 6/7, Pleiades
// 1A/1B DIM_*.XML: Geometric_Data.Refined_Model) as an OrbitalPushbroom:
// * Ephemeris.Point_List: LOCATION_XYZ (m), VELOCITY_XYZ (m/s, ECEF), TIME;
//   Hermite interpolation (samples ~0.1 s apart);
// * Attitudes.Quaternion_List: Q0 (scalar) .. Q3, TIME, body -> ECEF, SLERP;
// * Time.Time_Range.START is line 1 (1-based row centre), then
//   Time_Stamp.LINE_PERIOD (microseconds) per line;
// * Polynomial_Look_Angles of the first Band_Calibration: the tangents
//   XLOS(c) = sum XLOS_i c^i, YLOS(c) likewise, of the 0-based detector
//   c = column - FIRST_COL, and the look direction (YLOS, -XLOS, 1) in the
//   body frame (the same conventions that reproduce the PHR DIMAP v1 vendor
//   RFM to 0.0013 px, phr_dimap_sensor_model.hpp);
// * Instrument_Biases must be zero (their convention is not documented);
// * no aberration or refraction correction.
#pragma once

#include <memory>
#include <string>

#include "rfm/sensors/orbital_pushbroom.hpp"

namespace rfm {

OrbitalPushbroomData parse_dimap_v2_sensor_data(const std::string& text, const std::string& where);
std::unique_ptr<OrbitalPushbroom> read_dimap_v2_sensor_model(const std::string& path);

/// True when DIMAP text has a Geometric_Data.Refined_Model physical model.
bool is_dimap_v2_physical(const std::string& text);

}  // namespace rfm
