// GCPs next to an RPC. QGIS (3.22) georeferences an image that has both by
// its GCPs, so an RPC attached to it changes nothing there; GDAL's own
// programs use the RPC only with -rpc. This finds the GCPs and writes a
// GCP-free version of the image, never touching its pixels.
#pragma once

#include <string>

namespace rfm {

struct ImageGcps {
  int count = 0;        ///< GCPs GDAL reports for the image
  bool in_pam = false;  ///< they come from IMAGE.aux.xml (not from the file)
};

/// The GCPs GDAL reads for the image. rfm::Error (io) naming the image when
/// GDAL cannot open it.
ImageGcps image_gcps(const std::string& image_path);

/// What to tell the user when an RPC was attached to an image with `count`
/// GCPs: QGIS will use the GCPs, and where drop_gcps() would write.
std::string gcp_precedence_warning(const std::string& image_path, int count);

/// The file drop_gcps() writes for IMAGE: IMAGE.aux.xml when the GCPs are
/// there, else IMAGE-basename.nogcps.vrt next to it.
std::string gcp_free_path(const std::string& image_path);

/// Makes the image GCP-free for programs that prefer GCPs to the RPC:
/// GCPs held in IMAGE.aux.xml are removed from it (the rest of it kept);
/// GCPs inside the image file give IMAGE-basename.nogcps.vrt, a VRT of the
/// image's pixels with its metadata and RPC and no GCPs (replaced only with
/// `overwrite`). Returns the path written; rfm::Error when the image has no
/// GCPs or a file cannot be written.
std::string drop_gcps(const std::string& image_path, bool overwrite);

}  // namespace rfm
