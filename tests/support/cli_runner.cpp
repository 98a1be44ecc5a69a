#include "support/cli_runner.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>

namespace rfm::test {

int run_command(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* p = popen(full.c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string stdout_of(const std::string& command, int* rc) {
  std::string out;
  const int code = run_command("{ " + command + " 2>/dev/null; }", &out);
  if (rc) *rc = code;
  return out;
}

}  // namespace rfm::test
