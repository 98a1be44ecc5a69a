#include "error_output.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <utility>

namespace rfm::cli {

namespace {

/// Library option fields and the flags that set them. The library names
/// fields (location key, label "option"); only the CLI knows its flags.
constexpr std::pair<const char*, const char*> kFlagOfOption[] = {
    {"overwrite", "--overwrite"},
    {"allow_poles", "--allow-poles"},
    {"as", "--as"},
    {"check_fraction", "--check-fraction"},
    {"model_format", "--model-format"},
    {"FitOptions.order", "--order"},
    {"FitOptions.denominator", "--denominator"},
    {"FitOptions.regularization", "--regularization"},
    // TerrainPointOptions (the item "terrain-independent points").
    {"heights", "--height-range"},
    {"layers", "--layers"},
    {"control_grid", "--grid"},
    {"check_grid", "--check-grid"},
    {"GcpReadOptions.srs", "--gcp-srs"},
    {"GcpReadOptions.dem_path", "--dem"},
    {"GcpReadOptions.allow_outside", "--allow-outside"},
    {"GcpReadOptions.pixel_convention", "--pixel-convention"},
    {"DemOptions.vertical_crs", "--geoid"},
    {"RefineOptions.kind", "--correction"},
    {"OrthoOptions.model_path", "--model"},
    {"OrthoOptions.target_srs", "-t_srs"},
    {"OrthoOptions.resolution", "-tr"},
    {"OrthoOptions.extent", "-te"},
    {"OrthoOptions.resampling", "-r"},
    {"OrthoOptions.format", "-of"},
    {"OrthoOptions.max_error", "-et"},
    {"OrthoOptions.warp_options", "-wo"},
    {"RfmTransformerOptions.heights.constant", "--height"},
    {"SensorFitOptions.model_path", "--model"},
    {"SensorFitOptions.outputs", "-o"},
    {"SensorFitOptions.height_range", "--height-range"},
    {"SensorFitOptions.report_path", "--report"},
    {"GcpFitJobOptions.outputs", "-o"},
    {"RefineJobOptions.outputs", "-o"},
};

void print_json(const std::string& line) {
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace

int exit_code_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Usage:
      return 2;
    case ErrorKind::NotAModel:
      return 3;
    case ErrorKind::InvalidContent:
    case ErrorKind::Unsupported:
    case ErrorKind::Io:
    case ErrorKind::Numerical:
      return 1;
  }
  return 1;
}

std::string flag_for_option(const std::string& field) {
  for (const auto& [option, flag] : kFlagOfOption)
    if (field == option) return flag;
  return "";
}

// "use --order 2 or add points": the library's suggestion in flags.
std::string suggestion_in_flags(const ErrorSuggestion& s) {
  return s.text([](const std::string& field) {
    const std::string flag = flag_for_option(field);
    return flag.empty() ? field : flag;
  });
}

std::string cli_text(const rfm::Error& e) {
  const ErrorLocation& at = e.location();
  const std::string flag = flag_for_option(at.key);
  if (!e.suggestion().empty()) {
    const std::string where = at.text();
    return (where.empty() ? "" : where + ": ") + e.message() + "; " +
           suggestion_in_flags(e.suggestion());
  }
  if (flag.empty() || (at.key_label != "option" && !at.names_remedy())) return e.what();
  // The flag where the library names its field: in the location for an
  // option whose value is wrong, after the message for a remedy.
  ErrorLocation shown = at;
  shown.key = at.names_remedy() ? "" : flag;
  const std::string where = shown.text();
  return (where.empty() ? "" : where + ": ") + e.message() +
         (at.names_remedy() ? " (option " + flag + ")" : "");
}

UsageError usage_error(const std::string& flag, const rfm::Error& e) {
  return UsageError(flag.empty() ? std::string(e.what()) : flag + ": " + e.message());
}

std::string error_json(const std::string& kind, const ErrorLocation& where,
                       const std::string& message) {
  // Ordered: kind, file, line, key, message, as documented.
  using json = nlohmann::ordered_json;
  json error = {{"kind", kind},
                {"file", where.file.empty() ? json() : json(where.file)},
                {"line", where.line > 0 ? json(where.line) : json()},
                {"key", where.key.empty() ? json() : json(where.key)},
                {"message", message}};
  // Paths and messages may quote bytes that are not UTF-8: replaced, never
  // an exception while reporting another one.
  return json{{"error", error}}.dump(-1, ' ', false, json::error_handler_t::replace);
}

bool wants_json(const std::vector<std::string>& args) {
  for (const std::string& a : args)
    if (a == "--json") return true;
  return false;
}

int report_usage_error(const char* command, const UsageError& e, bool json) {
  std::fprintf(stderr, "rfm %s: %s\nRun 'rfm %s --help' for usage.\n", command, e.what(), command);
  if (json) print_json(error_json(to_string(ErrorKind::Usage), {}, e.what()));
  return exit_code_for(ErrorKind::Usage);
}

int report_error(const char* command, const rfm::Error& e, bool json) {
  // The library's jobs refuse contradictory options as usage errors: shown
  // as the command line's own, with the pointer to --help.
  if (e.kind() == ErrorKind::Usage)
    std::fprintf(stderr, "rfm %s: %s\nRun 'rfm %s --help' for usage.\n", command,
                 cli_text(e).c_str(), command);
  else
    std::fprintf(stderr, "rfm %s: error: %s\n", command, cli_text(e).c_str());
  if (json) print_json(error_json(to_string(e.kind()), e.location(), e.message()));
  return exit_code_for(e.kind());
}

int report_internal_error(const char* command, const std::exception& e, bool json) {
  std::fprintf(stderr, "rfm %s: internal error: %s\n", command, e.what());
  if (json) print_json(error_json("internal", {}, std::string("internal error: ") + e.what()));
  return 1;
}

}  // namespace rfm::cli
