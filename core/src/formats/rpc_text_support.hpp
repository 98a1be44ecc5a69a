// Private helpers shared by the text RPC readers (RPB, `KEY: value`, ALOS):
// refusing text that is not text, and building the model through
// model_from_rpc_metadata (so validation lives in one place) while making its
// errors name the key and line of the file the user actually has.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/text.hpp"

namespace rfm::detail {

/// Throws rfm::Error (invalid content at `where`: the caller expects this
/// format) when `text` is empty or blank, or holds binary data (NUL or other
/// control bytes); `what_format`
/// names the format that was expected, e.g. "an RPB file (name = value; ...)".
void require_text(const std::string& text, const ErrorLocation& where,
                  const std::string& what_format);

/// A short, printable excerpt of `s` for error messages.
std::string excerpt(const std::string& s, std::size_t max_chars = 40);

/// Where a GDAL RPC key (LINE_OFF, LINE_NUM_COEFF, LINE_NUM_COEFF_5 ...)
/// comes from in the source, e.g. line 7, key lineOffset; std::nullopt when
/// unknown.
using KeyLocator = std::function<std::optional<ErrorLocation>(const std::string& rpc_key)>;

/// model_from_rpc_metadata(items, where), with any error about an RPC key
/// re-addressed to locate(key), keeping its kind and message.
RfmModel model_from_items(const KeyValues& items, const ErrorLocation& where,
                          const KeyLocator& locate);

/// Where each RPC key was read, by the key's GDAL name.
using KeyLocations = std::map<std::string, ErrorLocation>;

/// A KeyLocator that finds a key in `located` by its exact name; `located`
/// must outlive the locator.
KeyLocator exact_key_locator(const KeyLocations& located);

/// The last step of every text reader: model_from_items, then the file
/// (where.file) and `source_format` (e.g. "RPB") recorded in the model.
RfmModel text_reader_model(const KeyValues& items, const ErrorLocation& where,
                           const KeyLocator& locate, const std::string& source_format);

}  // namespace rfm::detail
