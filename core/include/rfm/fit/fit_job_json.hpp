// The JSON summaries of the fit jobs, the objects `rfm fit --json` and
// `rfm fit --gcps --json` print and the Python module returns: what was
// written, the chosen variant, ERR_RAND and the accuracy report.
#pragma once

#include <string>
#include <vector>

#include "rfm/fit/gcp_fit_job.hpp"
#include "rfm/fit/sensor_fit.hpp"

namespace rfm {

/// {"name", "outputs", "order", "denominator", "err_rand_m",
/// "inverse_check_m", "report"} of one image of a sensor fit (no newline at
/// the end).
std::string sensor_fit_image_json(const SensorFitImage& image);

/// {"outputs", "order", "denominator", "err_rand_m", "report"} of a GCP fit
/// (no newline at the end).
std::string gcp_fit_job_json(const GcpFitJobResult& result,
                             const std::vector<std::string>& outputs);

}  // namespace rfm
