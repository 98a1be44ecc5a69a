// Internal helpers of the pushbroom metadata readers (DIMAP v1 and v2,
// PHR DIMAP, DigitalGlobe): the pieces of OrbitalPushbroomData their
// documents give the same way, with errors that name the file and element.
#pragma once

#include <cpl_minixml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "rfm/sensors/orbital_pushbroom.hpp"
#include "rfm/util/error.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/utc_time.hpp"

namespace rfm::detail {

/// True when TEXT holds every one of MARKS: a cheap test of which vendor
/// document (and which variant of it) TEXT is.
bool contains_all(const std::string& text, std::initializer_list<const char*> marks);

/// True for <Dimap_Document>, the root of DIMAP v1 and v2 documents.
bool is_dimap_document_root(const std::string& name);

/// The root element of DOC; throws "expected DESCRIPTION, found <name>"
/// unless `accepts(name)`.
const CPLXMLNode* required_root(const XmlDocument& doc, bool (*accepts)(const std::string&),
                                const char* description, const ErrorLocation& where);

/// The elements of a document that hold each part of an orbital pushbroom
/// model, as the errors of OrbitalPushbroom name them.
struct PushbroomElements {
  std::string ephemeris, attitude, line_time, look;
};

/// Data to be filled from the document at WHERE, its parts at ELEMENTS.
OrbitalPushbroomData pushbroom_data(const std::string& where, const PushbroomElements& elements);

/// Width and height from PREFIX.NCOLS and PREFIX.NROWS.
void read_raster_size(const CPLXMLNode* root, const std::string& prefix, const ErrorLocation& where,
                      OrbitalPushbroomData& d);

/// Line dating at a constant line period (seconds): row `row0` (GDAL
/// convention) at time 0.
std::vector<LineTime> constant_rate_line_times(double row0, double period);

/// The child element names of one state vector.
struct StateVectorKeys {
  const char* location;  ///< three numbers, ECEF metres
  const char* velocity;  ///< three numbers, m/s
  const char* time;      ///< UTC
};

/// State vectors, one per element of `points` (labelled LABEL.Point[i]),
/// times in seconds from `epoch`, as the document gives them.
std::vector<EphemerisSample> read_state_vectors(const std::vector<const CPLXMLNode*>& points,
                                                const StateVectorKeys& keys, const UtcTime& epoch,
                                                const ErrorLocation& where,
                                                const std::string& label);

/// The detector columns FIRST_COL..LAST_COL (1-based) below PATH.
struct ColumnRange {
  double first = 0.0, last = 0.0;
};
ColumnRange read_column_range(const CPLXMLNode* node, const std::string& path,
                              const ErrorLocation& where, const std::string& label);
/// Throws naming LABEL unless last > first.
void check_column_range(const ColumnRange& range, const ErrorLocation& where,
                        const std::string& label);

/// The body-frame look directions (psi_y(i), -psi_x(i), 1) of the detectors
/// of `range`, i = column - index_origin, the polynomials giving tangents of
/// the look angles.
std::vector<CartesianPoint> polynomial_look_directions(const std::vector<double>& psi_x,
                                                       const std::vector<double>& psi_y,
                                                       const ColumnRange& range,
                                                       double index_origin);

}  // namespace rfm::detail
