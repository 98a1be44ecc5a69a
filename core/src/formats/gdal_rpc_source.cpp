#include "formats/gdal_rpc_source.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>

#include <mutex>
#include <optional>

#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/gdal_handles.hpp"
#include "util/open_failure.hpp"

namespace rfm {

void ensure_gdal_registered() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

namespace {

// Owns an open dataset; GDAL's own messages are captured, not printed.
class ReadOnlyDataset {
 public:
  /// Null get() when GDAL cannot open `path`; message() then says why.
  explicit ReadOnlyDataset(const std::string& path) {
    ensure_gdal_registered();
    CPLErrorReset();
    {
      CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
      ds_ = detail::own_dataset(
          GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    }
    if (!ds_) message_ = CPLGetLastErrorMsg();
  }
  GDALDatasetH get() const { return detail::handle_of(ds_); }
  const std::string& message() const { return message_; }

 private:
  GDALDatasetUniquePtr ds_;
  std::string message_;
};

// No GDAL driver opens PATH: a local file is then data no driver reads (a
// damaged raster or another format); anything else (a missing file, a
// connection string) cannot be opened at all.
Error cannot_open(const std::string& path, const ReadOnlyDataset& ds) {
  return Error(detail::open_failure_kind(path), path,
               "GDAL cannot open this file as a raster dataset" +
                   (ds.message().empty() ? std::string() : " (" + ds.message() + ")"));
}

}  // namespace

KeyValues rpc_domain_of(GDALDatasetH ds) {
  KeyValues kv;
  char** md = nullptr;
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    md = GDALGetMetadata(ds, "RPC");
  }
  for (char** it = md; it && *it; ++it) {
    char* key = nullptr;
    const char* value = CPLParseNameValue(*it, &key);
    const detail::CplCharPtr owned_key(key);
    if (key && value) kv.emplace_back(key, value);
  }
  return kv;
}

KeyValues read_gdal_rpc_domain(const std::string& path) {
  const ReadOnlyDataset ds(path);
  if (!ds.get()) throw cannot_open(path, ds);
  return rpc_domain_of(ds.get());
}

std::optional<RfmModel> read_gdal_rpc_model_if_gdal_opens(const std::string& path) {
  const ReadOnlyDataset ds(path);
  if (!ds.get()) return std::nullopt;
  const KeyValues kv = rpc_domain_of(ds.get());
  const char* driver = GDALGetDriverShortName(GDALGetDatasetDriver(ds.get()));
  if (kv.empty())
    throw Error(ErrorKind::NotAModel, path,
                std::string("GDAL opens this file (driver ") + driver +
                    ") but finds no RPC in it: no RPC metadata domain (looked at what GDAL "
                    "reads: GeoTIFF RPC tag, NITF RPC00B, .RPB, _RPC.TXT, RPC_*.XML, "
                    ".aux.xml, VRT metadata)");
  RfmModel m = model_from_rpc_metadata(kv, path);
  m.source_path = path;
  m.source_format = std::string("GDAL_") + driver;
  return m;
}

RfmModel read_gdal_rpc_model(const std::string& path) {
  if (std::optional<RfmModel> m = read_gdal_rpc_model_if_gdal_opens(path)) return std::move(*m);
  throw cannot_open(path, ReadOnlyDataset(path));
}

RfmModel read_pam_rpc_model(const std::string& path) {
  const detail::XmlDocument doc(read_text_file(path), path);
  const CPLXMLNode* root = doc.root();
  if (!root || !EQUAL(root->pszValue, "PAMDataset"))
    throw Error(ErrorKind::NotAModel, path,
                std::string("root element is <") + (root ? root->pszValue : "") +
                    ">, expected <PAMDataset> (a GDAL .aux.xml)");
  const CPLXMLNode* rpc = nullptr;
  for (const CPLXMLNode* c = root->psChild; c && !rpc; c = c->psNext)
    if (c->eType == CXT_Element && EQUAL(c->pszValue, "Metadata") &&
        EQUAL(CPLGetXMLValue(const_cast<CPLXMLNode*>(c), "domain", ""), "RPC"))
      rpc = c;
  if (!rpc)
    throw Error(ErrorKind::NotAModel, path,
                "this PAM file has no <Metadata domain=\"RPC\"> element");
  KeyValues kv;
  for (const CPLXMLNode* c = rpc->psChild; c; c = c->psNext)
    if (c->eType == CXT_Element && EQUAL(c->pszValue, "MDI")) {
      const char* key = CPLGetXMLValue(const_cast<CPLXMLNode*>(c), "key", nullptr);
      const char* value = CPLGetXMLValue(const_cast<CPLXMLNode*>(c), nullptr, "");
      if (key) kv.emplace_back(key, value ? value : "");
    }
  RfmModel m = model_from_rpc_metadata(kv, path);
  m.source_path = path;
  m.source_format = "PAM_AUX_XML";
  return m;
}

}  // namespace rfm
