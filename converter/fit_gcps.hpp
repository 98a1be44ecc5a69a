// `rfm fit --gcps`: the terrain-dependent fit (Gong & Zhang 2003, section
// 3.2), the mode of `rfm fit` that --gcps selects (fit_command.cpp registers
// both modes).
#pragma once

#include <string>
#include <vector>

#include "option_table.hpp"

namespace rfm::cli {

const CommandSpec& fit_gcps_spec();
int run_fit_gcps(const ParsedArgs& args);

/// Warnings of both modes on standard error, where the text report (which
/// lists them) is not printed: with --json or -q.
void print_fit_warnings(const std::vector<std::string>& warnings);

}  // namespace rfm::cli
