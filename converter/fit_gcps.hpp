// `rfm fit --gcps`: the terrain-dependent fit (Gong & Zhang 2003, section
// 3.2) of `rfm fit`; fit_command.cpp hands the arguments over when --gcps is
// given.
#pragma once

#include <string>
#include <vector>

namespace rfm::cli {

bool has_gcps_option(const std::vector<std::string>& args);
int run_fit_gcps(const std::vector<std::string>& args);

}  // namespace rfm::cli
