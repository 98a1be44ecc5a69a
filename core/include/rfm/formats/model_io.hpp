// Reading any RPC source and writing any RPC destination, format by name or
// content. This is what `rfm info`, `rfm convert` and `rfm eval` call.
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

enum class ModelFormat { Auto, Rpb, RpcTxt, Json, DimapXml, DigitalGlobeXml, AlosTxt, GdalDataset };

const char* to_string(ModelFormat f);

/// Reads a model from SOURCE: a standalone .RPB, *_RPC.TXT / *_rpc.txt,
/// KOMPSAT/EROS .rpc, ALOS RPC-*.txt, Pleiades/SPOT DIMAP RPC_*.XML (1-based
/// offsets converted to RPC00B's 0-based), a DigitalGlobe .XML with an RPB
/// block, the project's JSON, or any GDAL dataset carrying an RPC domain
/// (GeoTIFF tag, NITF RPC00B, sidecars, .aux.xml, VRT). Sets source_path and
/// source_format. Throws rfm::Error naming the file and what is wrong:
/// ErrorKind::NotAModel when SOURCE is in none of these formats (text in no
/// format above, a DigitalGlobe .IMD, a raster without RPC metadata),
/// ErrorKind::InvalidContent when it is one of them (by content or name)
/// with a bad or missing value, or binary data GDAL cannot read,
/// ErrorKind::Io when it cannot be read.
RfmModel read_model(const std::string& source, ModelFormat format = ModelFormat::Auto);

/// The output format a destination name implies: .RPB -> Rpb, _RPC.TXT /
/// _rpc.txt -> RpcTxt, .json -> Json; throws rfm::Error
/// (ErrorKind::Unsupported: no writer for that name) otherwise.
ModelFormat format_for_destination(const std::string& dest);

/// Writes a model to DEST in the format its name implies (write to a
/// temporary file, then rename; refuses to replace an existing file unless
/// `overwrite`: ErrorKind::Io, location option "overwrite"). A model the
/// format cannot hold (ground CRS, affine correction outside JSON) is
/// ErrorKind::Unsupported.
void write_model(const RfmModel& model, const std::string& dest, bool overwrite);

/// The model as the text write_model writes to NAME.json (docs/model-json.md),
/// for front ends that keep models in memory (the Python module pickles
/// models this way); the source path and format are not part of it.
std::string model_to_json(const RfmModel& model);
/// A model from that text, validated; errors name `where`.
RfmModel model_from_json(const std::string& text, const ErrorLocation& where);

}  // namespace rfm
