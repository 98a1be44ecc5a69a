// GCPs next to an RPC, and the GCP-free version of an image (image_gcps.hpp).
#include "rfm/formats/image_gcps.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_minixml.h>
#include <gdal.h>

#include <filesystem>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "util/gdal_handles.hpp"

namespace fs = std::filesystem;

namespace rfm {

namespace {

std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  return (m && *m) ? m : "no message from GDAL";
}

GDALDatasetUniquePtr open_image(const std::string& path, bool without_pam) {
  GDALAllRegister();
  if (without_pam) CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "NO");
  CPLErrorReset();
  GDALDatasetUniquePtr ds;
  std::string message;
  {
    const CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    ds = detail::own_dataset(
        GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    message = last_gdal_error();
  }
  if (without_pam) CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
  if (!ds) throw Error(ErrorKind::Io, path, "GDAL cannot open the image: " + message);
  return ds;
}

// IMAGE.aux.xml without its <GCPList>.
std::string pam_without_gcps(const std::string& aux_path) {
  const std::string text = read_text_file(aux_path);
  const CPLXMLTreeCloser tree(CPLParseXMLString(text.c_str()));
  CPLXMLNode* pam = tree ? CPLGetXMLNode(tree.get(), "=PAMDataset") : nullptr;
  if (!pam) throw Error(ErrorKind::InvalidContent, aux_path, "expected a PAMDataset XML document");
  while (CPLXMLNode* gcps = CPLGetXMLNode(pam, "GCPList")) {
    CPLRemoveXMLChild(pam, gcps);
    CPLDestroyXMLNode(gcps);
  }
  const detail::CplCharPtr out(CPLSerializeXMLTree(tree.get()));
  return out ? std::string(out.get()) : std::string();
}

}  // namespace

ImageGcps image_gcps(const std::string& image_path) {
  ImageGcps g;
  g.count = GDALGetGCPCount(detail::handle_of(open_image(image_path, false)));
  if (g.count > 0) g.in_pam = GDALGetGCPCount(detail::handle_of(open_image(image_path, true))) == 0;
  return g;
}

std::string gcp_precedence_warning(const std::string& image_path, int count) {
  return image_path + " has " + std::to_string(count) +
         " GCPs: QGIS georeferences an image by its GCPs before its RPC, so it will not use the "
         "attached RPC; dropping the GCPs writes a GCP-free version, " +
         gcp_free_path(image_path) + " (the image's pixels stay untouched)";
}

std::string gcp_free_path(const std::string& image_path) {
  if (image_gcps(image_path).in_pam) return image_path + ".aux.xml";
  const fs::path p(image_path);
  return (p.parent_path() / (p.stem().string() + ".nogcps.vrt")).string();
}

std::string drop_gcps(const std::string& image_path, bool overwrite) {
  const ImageGcps g = image_gcps(image_path);
  if (g.count == 0)
    throw Error(ErrorKind::Usage, image_path, "the image has no GCPs; nothing to drop");
  const std::string target = gcp_free_path(image_path);
  if (g.in_pam) {
    write_file_atomically(target, pam_without_gcps(target), /*overwrite=*/true);
    return target;
  }
  // A VRT of the pixels: CreateCopy keeps the metadata and the RPC, then the
  // GCPs go. Paths inside are relative to the VRT's folder.
  const GDALDatasetUniquePtr src = open_image(image_path, false);
  CPLErrorReset();
  GDALDatasetUniquePtr vrt = detail::own_dataset(GDALCreateCopy(
      GDALGetDriverByName("VRT"), "", detail::handle_of(src), FALSE, nullptr, nullptr, nullptr));
  if (!vrt)
    throw Error(ErrorKind::Io, target, "GDAL cannot make a VRT of the image: " + last_gdal_error());
  GDALSetGCPs2(detail::handle_of(vrt), 0, nullptr, nullptr);
  const std::string absolute_target = fs::absolute(target).lexically_normal().string();
  GDALSetDescription(detail::handle_of(vrt), absolute_target.c_str());
  char** xml = GDALGetMetadata(detail::handle_of(vrt), "xml:VRT");
  const std::string text = (xml && xml[0]) ? xml[0] : "";
  GDALSetDescription(detail::handle_of(vrt), "");
  vrt.reset();
  if (text.empty()) throw Error(ErrorKind::Io, target, "GDAL did not serialize the VRT");
  write_file_atomically(target, text, overwrite);
  return target;
}

}  // namespace rfm
