// Running the `rfm` binary (or any shell command) from a test and capturing
// what it prints and its exit code.
#pragma once

#include <string>

namespace rfm::test {

/// The `rfm` binary under test.
inline const std::string kCli = RFM_CLI;

/// Runs a shell command, returns its exit status; stdout and stderr are
/// captured into `output` when given.
int run_command(const std::string& command, std::string* output = nullptr);

/// Standard output only (standard error discarded); the exit code in `rc`.
std::string stdout_of(const std::string& command, int* rc = nullptr);

}  // namespace rfm::test
