// Rigorous sensor models as JSON (docs/rigorous-model-json.md): a frame
// camera, a linear pushbroom or a DLT, in a Cartesian CRS that PROJ knows.
// Every key is checked; an error names the file, the key (e.g.
// "interior.focal_length_mm") and what was expected. Unknown keys are errors,
// so that a misspelt optional key is not silently ignored.
#pragma once

#include <memory>
#include <string>

#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

/// Parses JSON text; `where` (usually the path) is the location of every
/// error. A document without a known "type" is ErrorKind::NotAModel.
std::unique_ptr<SensorModel> parse_rigorous_model(const std::string& text,
                                                  const ErrorLocation& where);
/// Reads a rigorous-model JSON file.
std::unique_ptr<SensorModel> read_rigorous_model(const std::string& path);

/// The JSON of a model (frame, linear pushbroom or DLT), numbers in shortest
/// round-trip form, so that parse_rigorous_model gives the same model back.
/// `description`, when not empty, is written as the "description" key.
std::string format_rigorous_model(const SensorModel& model, const std::string& description = "");

}  // namespace rfm
