// What every fit job refuses before it starts the work, so that a bad output
// name costs nothing and leaves no partial results. Internal header.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/util/distinct_files.hpp"

namespace rfm::detail {

/// Throws rfm::Error naming PATH when its name implies no model format
/// (format_for_destination), its folder does not exist, or it exists and
/// `overwrite` is false.
void require_writable_model_output(const std::string& path, bool overwrite);

/// The same for a report (any name).
void require_writable_report(const std::string& path, bool overwrite);

/// Refuses (usage) outputs and a report of which one is an input or two are
/// the same file (require_distinct_files), e.g. `-o m.json --report m.json`.
void require_distinct_outputs(const std::vector<RoleFile>& inputs,
                              const std::vector<std::string>& outputs,
                              const std::optional<std::string>& report);

}  // namespace rfm::detail
