// `rfm fit --gcps`: the terrain-dependent fit (Gong & Zhang 2003, section
// 3.2), the mode of `rfm fit` that --gcps selects (fit_command.cpp registers
// both modes).
#pragma once

#include "option_table.hpp"

namespace rfm::cli {

const CommandSpec& fit_gcps_spec();
int run_fit_gcps(const ParsedArgs& args);

}  // namespace rfm::cli
