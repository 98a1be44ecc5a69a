// The physical model of a SPOT 5 DIMAP METADATA.DIM (Dimap_Document with
// Data_Strip: Ephemeris, Satellite_Attitudes, Sensor_Configuration) as an
// OrbitalPushbroom, in the SPOT geometry conventions that public code
// (OSSIM/OTB's ossimSpot5Model) documents:
// * Data_Strip.Ephemeris.Points: ECEF Location (m), Velocity (m/s), TIME
//   (UTC) every 30 s; Lagrange interpolation over 8 points;
// * Data_Strip.Satellite_Attitudes.Corrected_Attitudes.Corrected_Attitude:
//   YAW, PITCH, ROLL (radians) at TIME, the navigation frame in the local
//   orbital frame (Z = P/|P|, X = V x Z, Y = Z x X):
//   M = [[cr cy, -cr sy, -sr], [cp sy + sp sr cy, cp cy - sp sr sy, sp cr],
//        [-sp sy + cp sr cy, -sp cy - cp sr sy, cp cr]] (p pitch, r roll, y yaw),
//   each sample turned into a body -> ECEF quaternion, SLERP between them;
// * Sensor_Configuration.Time_Stamp: line l (1-based, row centre) at
//   SCENE_CENTER_TIME + (l - SCENE_CENTER_LINE) LINE_PERIOD (s);
// * Instrument_Look_Angles.Look_Angles: detector DETECTOR_ID = column
//   (1-based; GDAL column id - 0.5) looks along (-tan PSI_Y, tan PSI_X, -1)
//   in the navigation frame;
// * no aberration or refraction correction.
#pragma once

#include <memory>
#include <string>

#include "rfm/sensors/orbital_pushbroom.hpp"

namespace rfm {

OrbitalPushbroomData parse_spot5_dimap_sensor_data(const std::string& text,
                                                   const std::string& where);
std::unique_ptr<OrbitalPushbroom> read_spot5_dimap_sensor_model(const std::string& path);

/// True when DIMAP text is a SPOT 1-5 scene with a Data_Strip physical model.
bool is_spot5_dimap(const std::string& text);

}  // namespace rfm
