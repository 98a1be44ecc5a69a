#include "rfm/formats/model_io.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <new>
#include <optional>
#include <string_view>

#include "formats/alos_rpc_format.hpp"
#include "formats/dg_xml_rpc_format.hpp"
#include "formats/dimap_rpc_format.hpp"
#include "formats/gdal_rpc_source.hpp"
#include "formats/json_model_format.hpp"
#include "formats/rpb_format.hpp"
#include "formats/rpc_txt_format.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/text.hpp"
#include "util/cpl_xml_document.hpp"
#include "util/vsi_input.hpp"

namespace fs = std::filesystem;

namespace rfm {

const char* to_string(ModelFormat f) {
  switch (f) {
    case ModelFormat::Auto:
      return "auto";
    case ModelFormat::Rpb:
      return "RPB";
    case ModelFormat::RpcTxt:
      return "RPC TXT";
    case ModelFormat::Json:
      return "JSON";
    case ModelFormat::DimapXml:
      return "DIMAP XML";
    case ModelFormat::DigitalGlobeXml:
      return "DigitalGlobe XML";
    case ModelFormat::AlosTxt:
      return "ALOS RPC";
    case ModelFormat::GdalDataset:
      return "GDAL dataset";
  }
  return "auto";
}

namespace {

constexpr const char* kSupportedSources =
    "supported sources: DigitalGlobe .RPB; _RPC.TXT/_rpc.txt, KOMPSAT/EROS .rpc (KEY: value "
    "text); ALOS RPC-*.txt; Pleiades/SPOT/Pleiades Neo DIMAP RPC_*.XML and CNES PHRDIMAP_*.XML; "
    "DigitalGlobe .XML with an RPB block; rfm JSON; any GDAL raster with RPC metadata (GeoTIFF "
    "RPC tag, NITF RPC00B, VRT, .aux.xml, sidecars); a GDAL .aux.xml with an RPC domain";

constexpr const char* kSupportedDestinations =
    "supported destinations: NAME.RPB (DigitalGlobe RPB), NAME_RPC.TXT or NAME_rpc.txt (GDAL's "
    "RPC text), NAME.json (rfm JSON)";

bool looks_binary(std::string_view head) {
  return head.find('\0') != std::string_view::npos;
}

// "BEGIN_GROUP = IMAGE" with any spacing.
bool has_rpb_group(std::string_view head) {
  std::size_t pos = 0;
  while ((pos = head.find("BEGIN_GROUP", pos)) != std::string_view::npos) {
    std::size_t i = pos + 11;
    while (i < head.size() && (head[i] == ' ' || head[i] == '\t')) ++i;
    if (i < head.size() && head[i] == '=') {
      ++i;
      while (i < head.size() && (head[i] == ' ' || head[i] == '\t')) ++i;
      // IMAGE itself, not IMAGE_1 of a DigitalGlobe .IMD.
      const std::size_t e = i + 5;
      if (head.substr(i, 5) == "IMAGE" &&
          (e == head.size() ||
           !(std::isalnum(static_cast<unsigned char>(head[e])) || head[e] == '_')))
        return true;
    }
    pos += 11;
  }
  return false;
}

// ALOS RPC-*.txt: one fixed-width line of the NITF RPC00B fields (about
// 1000 characters of digits, signs, '.' and 'E', no blanks).
bool looks_like_alos(std::string_view head) {
  std::size_t b = 0, e = head.size();
  while (e > b && (head[e - 1] == '\n' || head[e - 1] == '\r' || head[e - 1] == ' ')) --e;
  if (e - b < 900) return false;
  for (std::size_t i = b; i < e; ++i) {
    const char c = head[i];
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.' ||
          c == 'E' || c == 'e'))
      return false;
  }
  return true;
}

ModelFormat sniff_content(std::string_view head) {
  if (looks_binary(head)) return ModelFormat::GdalDataset;
  std::size_t i = 0;
  if (head.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  while (i < head.size() && std::isspace(static_cast<unsigned char>(head[i]))) ++i;
  if (i < head.size() && head[i] == '<') {
    const std::string root = detail::xml_root_element(head);
    if (is_dimap_root_element(root)) return ModelFormat::DimapXml;
    if (is_dg_xml_root_element(root)) return ModelFormat::DigitalGlobeXml;
    return ModelFormat::GdalDataset;  // VRT, PAM, other XML GDAL may read
  }
  if (i < head.size() && head[i] == '{') return ModelFormat::Json;
  // RPB keys outside any group also make an RPB; inside other groups they
  // are another vendor's keyword file (an OrbView .pvl), not an RPB.
  if (has_rpb_group(head) || (head.find("lineOffset") != std::string_view::npos &&
                              head.find("BEGIN_GROUP") == std::string_view::npos))
    return ModelFormat::Rpb;
  if (head.find("LINE_OFF:") != std::string_view::npos ||
      head.find("LINE_OFF :") != std::string_view::npos)
    return ModelFormat::RpcTxt;
  if (looks_like_alos(head)) return ModelFormat::AlosTxt;
  return ModelFormat::Auto;
}

ModelFormat guess_from_name(const std::string& path) {
  const std::string name = to_lower(detail::format_file_name(path));
  if (iends_with(name, ".rpb")) return ModelFormat::Rpb;
  if (iends_with(name, "_rpc.txt") || iends_with(name, ".rpc")) return ModelFormat::RpcTxt;
  if (name.rfind("rpc-", 0) == 0 && iends_with(name, ".txt")) return ModelFormat::AlosTxt;
  if (iends_with(name, ".json")) return ModelFormat::Json;
  if (name.rfind("rpc_", 0) == 0 && iends_with(name, ".xml")) return ModelFormat::DimapXml;
  if (name.rfind("phrdimap", 0) == 0 && iends_with(name, ".xml")) return ModelFormat::DimapXml;
  return ModelFormat::Auto;
}

RfmModel read_as_unguarded(const std::string& source, ModelFormat format) {
  RfmModel m;
  switch (format) {
    case ModelFormat::Rpb:
      m = parse_rpb(read_text_file(source), source);
      break;
    case ModelFormat::RpcTxt:
      m = parse_rpc_txt(read_text_file(source), source);
      break;
    case ModelFormat::Json:
      m = parse_json_model(read_text_file(source), source);
      break;
    case ModelFormat::AlosTxt:
      m = parse_alos_rpc(read_text_file(source), source);
      break;
    case ModelFormat::DimapXml:
      m = parse_dimap_rpc(read_text_file(source), source).model;
      break;
    case ModelFormat::DigitalGlobeXml:
      m = parse_dg_xml_rpc(read_text_file(source), source);
      break;
    case ModelFormat::GdalDataset:
    case ModelFormat::Auto:
      return read_gdal_rpc_model(source);
  }
  m.source_path = source;
  if (m.source_format.empty()) m.source_format = to_string(format);
  return m;
}

RfmModel read_as(const std::string& source, ModelFormat format) {
  try {
    return read_as_unguarded(source, format);
  } catch (const std::bad_alloc&) {
    // Reading is capped at 256 MiB; a pathological file can still exhaust
    // memory while it is parsed.
    const std::string what = format == ModelFormat::Auto || format == ModelFormat::GdalDataset
                                 ? std::string("the GDAL dataset's RPC")
                                 : std::string("the ") + to_string(format) + " model";
    throw Error(ErrorKind::Io, source, "out of memory while reading " + what);
  }
}

}  // namespace

RfmModel read_model(const std::string& source, ModelFormat format) {
  if (format != ModelFormat::Auto) return read_as(source, format);
  // Files are looked at through GDAL's virtual file system, so a model inside
  // a zip (/vsizip/), gzip stream (/vsigzip/) or bucket (/vsicurl/, /vsis3/)
  // is sniffed like a local one. Anything else is a GDAL dataset name
  // (a folder, NITF_IM:..., a connection string).
  if (!detail::is_input_file(source)) {
    if (!detail::input_exists(source) && source.find(':') == std::string::npos &&
        source.rfind("/vsi", 0) != 0)
      throw Error(ErrorKind::Io, source, "no such file");
    return read_as(source, ModelFormat::GdalDataset);
  }
  const std::string head = detail::read_file_head(source, 64 * 1024);
  // A GDAL .aux.xml on its own: GDAL cannot open it, its RPC domain is read.
  if (detail::xml_root_element(head) == "PAMDataset") return read_pam_rpc_model(source);
  ModelFormat f = sniff_content(head);
  if (f == ModelFormat::Auto) f = guess_from_name(source);
  if (f != ModelFormat::Auto && f != ModelFormat::GdalDataset) return read_as(source, f);
  std::optional<RfmModel> from_gdal;
  try {
    from_gdal = read_gdal_rpc_model_if_gdal_opens(source);
  } catch (const std::bad_alloc&) {
    throw Error(ErrorKind::Io, source, "out of memory while reading the GDAL dataset's RPC");
  }
  if (from_gdal) return std::move(*from_gdal);
  // Text in none of the formats above is not a model; binary data is taken
  // for a raster, which GDAL then cannot read (damaged, or no driver).
  throw Error(looks_binary(head) ? ErrorKind::InvalidContent : ErrorKind::NotAModel, source,
              std::string("unknown format: not an RPC file this tool recognises, and "
                          "GDAL cannot open it; ") +
                  kSupportedSources);
}

ModelFormat format_for_destination(const std::string& dest) {
  const std::string name = to_lower(fs::path(dest).filename().string());
  if (iends_with(name, ".rpb")) return ModelFormat::Rpb;
  if (iends_with(name, "_rpc.txt")) return ModelFormat::RpcTxt;
  if (iends_with(name, ".json")) return ModelFormat::Json;
  throw Error(
      ErrorKind::Unsupported, dest,
      std::string("cannot tell the output format from this name; ") + kSupportedDestinations);
}

void write_model(const RfmModel& model, const std::string& dest, bool overwrite) {
  const ModelFormat f = format_for_destination(dest);
  // Only the JSON format has a place for the affine correction; dropping it
  // would silently move the image by the correction.
  if (f != ModelFormat::Json && !is_plain_rpc00b(model)) {
    if (!model.ground_crs.empty())
      throw Error(ErrorKind::Unsupported, dest,
                  "this model's ground CRS is " + model.ground_crs +
                      ", which only the JSON format can store; write a .json file");
    throw Error(ErrorKind::Unsupported, dest,
                std::string("this model has an affine correction, which only the JSON format "
                            "can store; write a .json file"));
  }
  std::string content;
  switch (f) {
    case ModelFormat::Rpb:
      content = format_rpb(model);
      break;
    case ModelFormat::RpcTxt:
      content = format_rpc_txt(model);
      break;
    case ModelFormat::Json:
      content = format_json_model(model);
      break;
    default:
      throw Error(ErrorKind::Unsupported, dest,
                  std::string("no writer for this format; ") + kSupportedDestinations);
  }
  write_file_atomically(dest, content, overwrite);
}

std::string model_to_json(const RfmModel& model) {
  return format_json_model(model);
}

RfmModel model_from_json(const std::string& text, const ErrorLocation& where) {
  RfmModel m = parse_json_model(text, where);
  m.validate(where);
  return m;
}

}  // namespace rfm
