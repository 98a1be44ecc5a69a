// How `rfm` reports errors: the exit code of each kind, the human line on
// standard error (the library's option fields named by the command-line
// flags that set them), and with --json the same error as one JSON object
// on one line of standard error.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rfm/util/error.hpp"

namespace rfm::cli {

/// 2 for usage (the CLI's UsageError and ErrorKind::Usage), 3 for a file
/// that is not a model rfm reads (ErrorKind::NotAModel), 1 for the rest.
int exit_code_for(ErrorKind kind);

/// The flag that sets a library option field, e.g. "overwrite" ->
/// "--overwrite", "FitOptions.order" -> "--order", "OrthoOptions.extent" ->
/// "-te"; empty when no flag sets it.
std::string flag_for_option(const std::string& field);

/// The error as the CLI prints it: e.what() with the library's option
/// fields as their flags ("option --order: expected 1, 2 or 3", "...;
/// refusing to replace it (option --overwrite)").
std::string cli_text(const rfm::Error& e);

/// A library error about the value of an option, as the usage error of the
/// flag that gave the value: "--denominator: expected 'separate', ..."
/// (e.what() when `flag` is empty).
UsageError usage_error(const std::string& flag, const rfm::Error& e);

/// {"error": {"kind": ..., "file": ..., "line": N|null, "key": ...,
/// "message": ...}} on one line (no newline); unknown parts are null.
std::string error_json(const std::string& kind, const ErrorLocation& where,
                       const std::string& message);

/// Whether --json is among the arguments of the command.
bool wants_json(const std::vector<std::string>& args);

/// The catch blocks of main: print the error (human text, then the JSON
/// line with `json`) and return the exit code.
int report_usage_error(const char* command, const UsageError& e, bool json);
int report_error(const char* command, const rfm::Error& e, bool json);
int report_internal_error(const char* command, const std::exception& e, bool json);

}  // namespace rfm::cli
