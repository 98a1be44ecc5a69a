// The job of `rfm fit --gcps` as a library call: read the GCPs, fit the RFM
// to them (the terrain-dependent scheme, gcp_fit.hpp), finish the model
// (fitted_model_finish.hpp: the GCPs' ground box, ERR_RAND from the check
// points), write it to every output and the report. A front end parses its
// options into GcpFitJobOptions, calls run_gcp_fit_job and prints.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/gcp_fit.hpp"
#include "rfm/fit/gcp_source.hpp"

namespace rfm {

struct GcpFitJobOptions {
  GcpSource gcps;
  /// The variant (or its choice by cross-validation) and the outlier test.
  GcpFitOptions fit;
  /// .RPB, _RPC.TXT, .json; none: the model is only returned.
  std::vector<std::string> outputs;
  std::optional<std::string> report_path;
  bool overwrite = false;
};

struct GcpFitJobResult {
  GcpSplit gcps;            ///< as read: all control and check points
  GcpFitResult fit;         ///< fit.model finished and written; fit.control without outliers
  FitReport report;         ///< the chosen variant, titled with the GCP file
  std::string report_json;  ///< {"fit": report, "gcps": candidates, outliers, notes}
  std::vector<std::string> written;  ///< every file written, in order
};

/// Runs the job. Refuses before any work (rfm::Error naming the file) an
/// output name that implies no format, a missing output folder and an
/// existing output without `overwrite`; fit errors name the GCP file.
GcpFitJobResult run_gcp_fit_job(const GcpFitJobOptions& options);

}  // namespace rfm
