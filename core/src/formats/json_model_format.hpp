// The project's own JSON model format (docs/model-json.md): versioned, holds
// everything RfmModel holds plus the ground CRS and the pixel convention, with
// room for what later issues add (affine correction, fitted inverse, fit
// report).
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

RfmModel parse_json_model(const std::string& text, const ErrorLocation& where);
RfmModel read_json_model(const std::string& path);
std::string format_json_model(const RfmModel& model);

}  // namespace rfm
