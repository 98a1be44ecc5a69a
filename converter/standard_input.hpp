// "-" as an input path: standard input, read once, completely, into a GDAL
// in-memory file (/vsimem/) whose path goes to the library like any other,
// so every reader (text formats, GDAL datasets) works on it unchanged.
// Messages name it "standard input".
#pragma once

#include <string>

namespace rfm::cli {

/// What is expected on standard input; it decides the temporary file name,
/// for the readers that know a format by its name.
enum class StandardInputKind {
  Model,     ///< an RPC/RFM in any format: sniffed from the content
  Sensor,    ///< a rigorous model: sniffed from the content
  GcpTable,  ///< GCPs: CSV, or GeoJSON / QGIS .points told by the content
};

/// `arg` unchanged, or for "-" the path of standard input's content. Standard
/// input can be read once: a second "-" is a UsageError naming `what`.
std::string input_path(const std::string& arg, StandardInputKind kind, const std::string& what);

/// "standard input" for the path input_path() gave for "-", else `path`.
std::string display_name(const std::string& path);

/// `text` with every occurrence of that path replaced by "standard input"
/// (reports and messages the library made from the path).
std::string with_display_names(std::string text);

/// While a command runs: afterwards the in-memory copy is freed.
class StandardInputScope {
 public:
  StandardInputScope() = default;
  ~StandardInputScope();
  StandardInputScope(const StandardInputScope&) = delete;
  StandardInputScope& operator=(const StandardInputScope&) = delete;

  /// True when the command read standard input through input_path().
  bool used() const;
  /// with_display_names(text).
  std::string named(std::string text) const { return with_display_names(std::move(text)); }
};

}  // namespace rfm::cli
