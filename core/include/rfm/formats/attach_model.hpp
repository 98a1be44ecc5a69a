// Attaching a model to an image: writing it where GDAL 3.6.2 looks for RPCs
// of that image, so that `gdalwarp -rpc` and `gdaltransform -rpc` use it with
// no other step. Which source GDAL prefers when several exist is in
// docs/attach.md; attach_model refuses (rfm::Error) to write a file GDAL
// would ignore, and checks after writing that GDAL now reads this model.
#pragma once

#include <string>
#include <vector>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Where the model goes: IMAGE-basename.RPB, IMAGE-basename_RPC.TXT, or the
/// RPC metadata domain of the PAM file IMAGE.aux.xml (merged into an existing
/// one, its other content kept).
enum class AttachAs { Rpb, RpcTxt, Aux };

const char* to_string(AttachAs as);
/// Parses "rpb", "rpc-txt" (or "rpctxt", "txt") or "aux"; throws rfm::Error.
AttachAs attach_as_from_string(const std::string& s);

/// The file attach_model writes for IMAGE_PATH: "dir/scene.tif" ->
/// "dir/scene.RPB", "dir/scene_RPC.TXT" or "dir/scene.tif.aux.xml".
std::string attached_model_path(const std::string& image_path, AttachAs as);

struct AttachResult {
  std::string written_path;
  /// The GDAL driver that opened the image.
  std::string driver;
  /// Things the caller should show the user (e.g. other RPC sources that are
  /// now shadowed by the attached one).
  std::vector<std::string> warnings;
  /// GCPs GDAL reports for the image: QGIS prefers them to the RPC
  /// (gcp_precedence_warning, drop_gcps in image_gcps.hpp).
  int gcp_count = 0;
};

/// Writes MODEL for IMAGE_PATH (temporary file + rename). Throws rfm::Error
/// naming the file when: GDAL cannot open the image; the target sidecar
/// exists (or IMAGE.aux.xml already holds an RPC domain) and !overwrite; an
/// existing RPC source would take precedence over the attached one for this
/// driver (the message names it); or GDAL, reopening the image, does not
/// return this model (then the previous state of the target file is restored).
AttachResult attach_model(const RfmModel& model, const std::string& image_path, AttachAs as,
                          bool overwrite);

}  // namespace rfm
