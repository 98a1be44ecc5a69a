#include "rfm/formats/attach_model.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_minixml.h>
#include <cpl_string.h>
#include <gdal.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

#include "formats/gdal_rpc_source.hpp"
#include "formats/rpb_format.hpp"
#include "formats/rpc_txt_format.hpp"
#include "rfm/formats/image_gcps.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/text.hpp"
#include "util/gdal_handles.hpp"
#include "util/open_failure.hpp"
#include "util/vsi_input.hpp"

namespace fs = std::filesystem;

namespace rfm {

const char* to_string(AttachAs as) {
  switch (as) {
    case AttachAs::Rpb:
      return "rpb";
    case AttachAs::RpcTxt:
      return "rpc-txt";
    case AttachAs::Aux:
      return "aux";
  }
  return "rpb";
}

AttachAs attach_as_from_string(const std::string& s) {
  const std::string l = to_lower(s);
  if (l == "rpb") return AttachAs::Rpb;
  if (l == "rpc-txt" || l == "rpctxt" || l == "txt" || l == "rpc_txt") return AttachAs::RpcTxt;
  if (l == "aux" || l == "aux.xml" || l == "pam") return AttachAs::Aux;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("as"),
              "expected 'rpb', 'rpc-txt' or 'aux', found '" + s + "'");
}

namespace {

// GDAL forms sidecar names from the image path without its last extension
// (CPLResetExtension / CPLGetBasename), exactly like fs::path::stem.
std::string path_without_extension(const std::string& image_path) {
  const fs::path p(image_path);
  return (p.parent_path() / p.stem()).string();
}

// GDAL matches sidecar names case-insensitively against the directory
// listing (CPLCheckForFile), so "scene.rpb" counts for "scene.RPB".
std::optional<std::string> existing_nocase(const std::string& wanted) {
  const fs::path w(wanted);
  const fs::path dir = w.parent_path().empty() ? fs::path(".") : w.parent_path();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (iequals(e.path().filename().string(), w.filename().string())) return e.path().string();
  return std::nullopt;
}

bool file_starts_with_isd(const std::string& path) {
  return detail::read_file_head(path, 1024).find("<isd>") != std::string::npos;
}

std::optional<std::string> read_if_exists(const std::string& path) {
  if (!detail::input_exists(path)) return std::nullopt;
  return read_text_file(path);
}

CPLXMLNode* find_pam_root(CPLXMLNode* tree) {
  for (CPLXMLNode* n = tree; n; n = n->psNext)
    if (n->eType == CXT_Element && EQUAL(n->pszValue, "PAMDataset")) return n;
  return nullptr;
}

CPLXMLNode* find_rpc_metadata(CPLXMLNode* pam_root) {
  for (CPLXMLNode* c = pam_root->psChild; c; c = c->psNext)
    if (c->eType == CXT_Element && EQUAL(c->pszValue, "Metadata") &&
        EQUAL(CPLGetXMLValue(c, "domain", ""), "RPC"))
      return c;
  return nullptr;
}

bool aux_has_rpc_domain(const std::string& aux_path) {
  const std::optional<std::string> text = read_if_exists(aux_path);
  if (!text) return false;
  CPLXMLTreeCloser tree(nullptr);
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    tree.reset(CPLParseXMLString(text->c_str()));
  }
  CPLXMLNode* root = find_pam_root(tree.get());
  return root && find_rpc_metadata(root);
}

// The PAM document with the model as its RPC domain: an existing document
// keeps all its other content (georeferencing, other domains, bands).
std::string merged_aux_xml(const std::optional<std::string>& existing, const RfmModel& model,
                           const std::string& aux_path, bool overwrite) {
  CPLXMLTreeCloser tree(nullptr);
  CPLXMLNode* root = nullptr;
  if (existing) {
    CPLErrorReset();
    {
      CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
      tree.reset(CPLParseXMLString(existing->c_str()));
    }
    if (!tree)
      throw Error(ErrorKind::InvalidContent, aux_path,
                  std::string("existing PAM file is not well-formed XML (") + CPLGetLastErrorMsg() +
                      "); fix or remove it first");
    root = find_pam_root(tree.get());
    if (!root)
      throw Error(ErrorKind::InvalidContent, aux_path,
                  "existing file has no <PAMDataset> root element; refusing to merge "
                  "into it");
    if (CPLXMLNode* old = find_rpc_metadata(root)) {
      if (!overwrite)
        throw Error(ErrorKind::Io, ErrorLocation(aux_path).with_remedy("overwrite"),
                    "already holds an RPC metadata domain; refusing to replace it");
      CPLRemoveXMLChild(root, old);
      CPLXMLTreeCloser removed(old);
    }
  } else {
    tree.reset(CPLCreateXMLNode(nullptr, CXT_Element, "PAMDataset"));
    root = tree.get();
  }
  CPLXMLNode* md = CPLCreateXMLNode(root, CXT_Element, "Metadata");
  CPLAddXMLAttributeAndValue(md, "domain", "RPC");
  for (const auto& [key, value] : rpc_metadata_from_model(model)) {
    CPLXMLNode* item = CPLCreateXMLElementAndValue(md, "MDI", value.c_str());
    CPLAddXMLAttributeAndValue(item, "key", key.c_str());
  }
  const detail::CplCharPtr text(CPLSerializeXMLTree(root));
  return text ? std::string(text.get()) : std::string();
}

struct OpenedState {
  std::string driver;
  KeyValues rpc;
};

// Opens IMAGE read-only and returns its driver and RPC domain; with
// `without_pam`, GDAL ignores .aux.xml files (GDAL_PAM_ENABLED=NO), which
// tells which RPC a driver finds elsewhere (file tags, sidecars).
OpenedState open_state(const std::string& image, bool without_pam) {
  ensure_gdal_registered();
  if (without_pam) CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "NO");
  CPLErrorReset();
  OpenedState st;
  std::string msg;
  bool opened = false;
  {
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    const GDALDatasetUniquePtr ds = detail::own_dataset(
        GDALOpenEx(image.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
    msg = CPLGetLastErrorMsg();
    opened = ds != nullptr;
    if (ds) {
      st.driver = GDALGetDriverShortName(GDALGetDatasetDriver(detail::handle_of(ds)));
      st.rpc = rpc_domain_of(detail::handle_of(ds));
    }
  }
  if (without_pam) CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
  if (!opened)
    throw Error(detail::open_failure_kind(image), image,
                "GDAL cannot open the image" + (msg.empty() ? "" : " (" + msg + ")") +
                    "; attach needs an image GDAL reads");
  return st;
}

bool close_enough(double a, double b) {
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::max(std::fabs(a), std::fabs(b)));
}

bool same_model(const RfmModel& a, const RfmModel& b) {
  const Normalization& x = a.norm;
  const Normalization& y = b.norm;
  const double xs[] = {x.line_off,   x.samp_off,   x.lat_off,   x.lon_off,   x.height_off,
                       x.line_scale, x.samp_scale, x.lat_scale, x.lon_scale, x.height_scale};
  const double ys[] = {y.line_off,   y.samp_off,   y.lat_off,   y.lon_off,   y.height_off,
                       y.line_scale, y.samp_scale, y.lat_scale, y.lon_scale, y.height_scale};
  for (int i = 0; i < 10; ++i)
    if (!close_enough(xs[i], ys[i])) return false;
  const Coefficients* ca[] = {&a.line_num, &a.line_den, &a.samp_num, &a.samp_den};
  const Coefficients* cb[] = {&b.line_num, &b.line_den, &b.samp_num, &b.samp_den};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < kTermCount; ++i)
      if (!close_enough((*ca[k])[i], (*cb[k])[i])) return false;
  return true;
}

// The RPC sources other than .aux.xml that GDAL's metadata readers find for
// IMAGE, in the order GDAL 3.6.2 tries them (DigitalGlobe reader first:
// .RPB, then an <isd> .XML; GeoEye reader: _rpc.txt / _RPC.TXT).
struct Sidecars {
  std::optional<std::string> rpb, imd, isd_xml, rpc_txt;
};

Sidecars find_sidecars(const std::string& image) {
  const std::string stem = path_without_extension(image);
  Sidecars s;
  s.rpb = existing_nocase(stem + ".RPB");
  s.imd = existing_nocase(stem + ".IMD");
  if (auto x = existing_nocase(stem + ".XML"); x && file_starts_with_isd(*x)) s.isd_xml = x;
  s.rpc_txt = existing_nocase(stem + "_RPC.TXT");
  return s;
}

// Refuses to write a file GDAL 3.6.2 would not use (docs/attach.md has the
// precedence, measured with GDAL 3.6.2). Returns warnings about sources the
// attached file will now shadow.
std::vector<std::string> check_precedence(const std::string& image, AttachAs as,
                                          const std::string& target, const OpenedState& with_pam,
                                          const OpenedState& without_pam) {
  std::vector<std::string> warnings;
  const Sidecars s = find_sidecars(image);
  const std::string aux = image + ".aux.xml";
  const bool gtiff = with_pam.driver == "GTiff";
  auto shadowed = [&](const std::string& by, const std::string& why) {
    throw Error(ErrorKind::Unsupported, target,
                std::string("GDAL would not use this file: ") + by + " takes precedence " + why +
                    " (see docs/attach.md); remove it or attach as another format");
  };
  switch (as) {
    case AttachAs::Rpb:
      if (!gtiff && aux_has_rpc_domain(aux))
        shadowed(aux, "(its RPC domain wins over sidecars for the " + with_pam.driver + " driver)");
      break;
    case AttachAs::RpcTxt:
      if (s.rpb && !iequals(*s.rpb, target))
        shadowed(*s.rpb, "(GDAL's DigitalGlobe reader is tried before the _RPC.TXT reader)");
      if (s.imd)
        shadowed(*s.imd,
                 "(with an .IMD, GDAL's DigitalGlobe reader claims the image and never "
                 "reads _RPC.TXT)");
      if (s.isd_xml)
        shadowed(*s.isd_xml,
                 "(a DigitalGlobe <isd> XML makes GDAL's DigitalGlobe reader claim "
                 "the image and never read _RPC.TXT)");
      if (!gtiff && aux_has_rpc_domain(aux))
        shadowed(aux, "(its RPC domain wins over sidecars for the " + with_pam.driver + " driver)");
      break;
    case AttachAs::Aux:
      if (gtiff && !without_pam.rpc.empty()) {
        if (s.rpb) shadowed(*s.rpb, "over .aux.xml for GeoTIFF");
        if (s.rpc_txt) shadowed(*s.rpc_txt, "over .aux.xml for GeoTIFF");
        if (s.isd_xml) shadowed(*s.isd_xml, "over .aux.xml for GeoTIFF");
        shadowed(image + " (its own RPC tag, or a sidecar found by a GDAL metadata reader)",
                 "over .aux.xml for GeoTIFF");
      }
      break;
  }
  if (!with_pam.rpc.empty())
    warnings.push_back(image + " already had an RPC source; GDAL now uses the attached " + target +
                       " instead");
  return warnings;
}

}  // namespace

std::string attached_model_path(const std::string& image_path, AttachAs as) {
  switch (as) {
    case AttachAs::Rpb:
      return path_without_extension(image_path) + ".RPB";
    case AttachAs::RpcTxt:
      return path_without_extension(image_path) + "_RPC.TXT";
    case AttachAs::Aux:
      return image_path + ".aux.xml";
  }
  return image_path + ".aux.xml";
}

AttachResult attach_model(const RfmModel& model, const std::string& image_path, AttachAs as,
                          bool overwrite) {
  model.validate(model.source_path);
  // GDAL's RPC transformer would silently ignore these (docs/plugin.md).
  if (!is_plain_rpc00b(model))
    throw Error(ErrorKind::Unsupported, model.source_path,
                std::string("GDAL's RPC cannot hold ") +
                    (model.affine_correction ? "an affine correction"
                                             : "a ground CRS other than EPSG:4979") +
                    "; orthorectify with rfm ortho (or write a warped VRT with it) instead");
  const OpenedState before = open_state(image_path, false);
  const OpenedState before_no_pam = open_state(image_path, true);

  AttachResult result;
  result.driver = before.driver;
  // An existing sidecar under another case (scene.rpb) is the one GDAL
  // reads: replace that one rather than creating a second file.
  std::string target = attached_model_path(image_path, as);
  if (as != AttachAs::Aux)
    if (auto existing = existing_nocase(target)) target = *existing;
  result.written_path = target;

  const std::optional<std::string> previous = read_if_exists(target);
  if (previous && !overwrite && as != AttachAs::Aux)
    throw Error(ErrorKind::Io, ErrorLocation(target).with_remedy("overwrite"),
                "already exists; refusing to replace it");
  result.warnings = check_precedence(image_path, as, target, before, before_no_pam);

  std::string content;
  switch (as) {
    case AttachAs::Rpb:
      content = format_rpb(model);
      break;
    case AttachAs::RpcTxt:
      content = format_rpc_txt(model);
      break;
    case AttachAs::Aux:
      content = merged_aux_xml(previous, model, target, overwrite);
      break;
  }
  write_file_atomically(target, content, /*overwrite=*/true);

  // GDAL itself is the judge: reopen and compare what it reads with MODEL.
  std::string problem;
  try {
    const OpenedState after = open_state(image_path, false);
    if (after.rpc.empty())
      problem = "GDAL's " + after.driver + " driver finds no RPC for the image after writing";
    else if (!same_model(model_from_rpc_metadata(after.rpc, image_path), model))
      problem = "GDAL's " + after.driver +
                " driver still reads another RPC for the image (it prefers another source)";
  } catch (const Error& e) {
    problem = std::string("GDAL rejects the RPC it reads after writing: ") + e.what();
  }
  if (!problem.empty()) {
    std::error_code ec;
    if (previous)
      write_file_atomically(target, *previous, true);
    else
      fs::remove(target, ec);
    throw Error(ErrorKind::Unsupported, target,
                problem + "; the file was " + (previous ? "restored" : "removed") +
                    ". See docs/attach.md for what each driver reads");
  }
  // QGIS georeferences by the GCPs when an image has both.
  result.gcp_count = image_gcps(image_path).count;
  return result;
}

}  // namespace rfm
