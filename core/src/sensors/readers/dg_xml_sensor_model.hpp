// The rigorous model of a DigitalGlobe/Maxar product XML (<isd> with IMD,
// EPH, ATT and GEO blocks) as an OrbitalPushbroom, in the conventions of the
// DG camera model as public code documents it (ASP's LinescanDGModel):
// * EPH.EPHEMLISTList.EPHEMLIST: "index X Y Z VX VY VZ cov..." (ECEF m, m/s),
//   point i at EPH.STARTTIME + (index - 1) * EPH.TIMEINTERVAL;
// * ATT.ATTLISTList.ATTLIST: "index q1 q2 q3 q4 cov...", q4 the scalar, the
//   rotation of body vectors into ECEF, timed like EPH;
// * IMD.IMAGE.TLCTIME and TLCLISTList ("line seconds", line 0 = centre of the
//   first row; with one entry, AVGLINERATE gives the slope);
// * GEO: detector c (0-based, the centre of GDAL column c + 0.5) sits on the
//   focal plane at (DETORIGINX, DETORIGINY) + c * DETPITCH * (sin r, -cos r),
//   r = DETROTANGLE (degrees), at PRINCIPAL_DISTANCE.PD (all mm); the camera
//   frame turns into the body frame by CAMERA_ATTITUDE (QCS4 the scalar) and
//   the perspective centre is PERSPECTIVE_CENTER (body frame, m) off the
//   ephemeris point. OPTICAL_DISTORTION must be absent or zero (POLYORDER
//   <= 0 or all coefficients 0).
// Velocity aberration and light time are applied (orbital_pushbroom.hpp):
// WorldView-1's vendor RPB agrees with the model only with them.
#pragma once

#include <memory>
#include <string>

#include "rfm/sensors/orbital_pushbroom.hpp"

namespace rfm {

/// The model data of DG XML text; `where` (usually the path) prefixes every
/// error, which names the element (e.g. "rpc_WV1.xml, element EPH").
OrbitalPushbroomData parse_dg_xml_sensor_data(const std::string& text, const std::string& where);

/// The model of DG XML text / of a DG .XML file.
std::unique_ptr<OrbitalPushbroom> parse_dg_xml_sensor_model(const std::string& text,
                                                            const std::string& where);
std::unique_ptr<OrbitalPushbroom> read_dg_xml_sensor_model(const std::string& path);

}  // namespace rfm
