// The job of `rfm refine` as a library call: read the source RPC and the
// GCPs (points outside the RPC's image domain are refused unless allowed),
// refine the RPC (rpc_refinement.hpp: the affine-corrected RFM of Gong &
// Zhang 2003, section 5.2), write the exact corrected model to .json outputs
// and the standard RPC to .RPB / _RPC.TXT outputs and beside an image, and
// the report. A front end parses its options into RefineJobOptions, calls
// run_refine_job and prints.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/fit/gcp_source.hpp"
#include "rfm/fit/rpc_refinement.hpp"
#include "rfm/formats/attach_model.hpp"

namespace rfm {

struct RefineJobOptions {
  std::string source_path;  ///< the RPC to refine: any model read_model reads
  /// The RPC to refine, given in memory instead of read from source_path
  /// (which then only names it).
  std::optional<RfmModel> source;
  /// The GCPs; without an image box the source's image domain bounds them.
  GcpSource gcps;
  RefineOptions refine;
  /// .json: the exact corrected model; .RPB, _RPC.TXT: the standard RPC;
  /// none: the models are only returned.
  std::vector<std::string> outputs;
  /// Also write the standard RPC where GDAL reads it for this image.
  std::optional<std::string> attach_image;
  AttachAs attach_as = AttachAs::Rpb;
  /// When the image has GCPs (QGIS prefers them): write its GCP-free version
  /// (drop_gcps, image_gcps.hpp); otherwise a warning says so.
  bool drop_gcps = false;
  std::optional<std::string> report_path;  ///< format_refine_json, as a file
  bool overwrite = false;
};

/// One model file written.
struct RefineOutput {
  std::string path;
  bool exact = false;  ///< the exact corrected model (.json), else the standard RPC
};

struct RefineJobResult {
  GcpSplit gcps;  ///< as read: all control and check points
  RefineResult refinement;
  std::vector<RefineOutput> outputs;
  std::optional<std::string> attached_path;  ///< the sidecar written for attach_image
  std::optional<std::string> gcp_free_path;  ///< what drop_gcps wrote
  std::vector<std::string> attach_warnings;  ///< attach_model's, and the GCP one
  std::string report_json;                   ///< format_refine_json(refinement)
};

/// Runs the job. Refuses before any work (rfm::Error naming the file) an
/// output name that implies no format, a missing output folder and an
/// existing output without `overwrite`; refinement errors name the GCP file.
RefineJobResult run_refine_job(const RefineJobOptions& options);

}  // namespace rfm
