// Temporary outputs that a signal must not leave behind: every temporary file
// rfm writes before renaming it into place is registered here while it
// exists, and a front end that calls remove_temporary_files_on_signals()
// gets them removed on SIGTERM, SIGINT and SIGHUP (then the signal's default
// action runs, so the exit status still says which signal it was). A SIGKILL
// cannot be caught: it can leave a hidden ".NAME.rfm-tmp-PID.EXT" or
// ".NAME.tmp-XXXXXX" file next to the output (docs/cli.md).
#pragma once

#include <string>

namespace rfm {

/// Installs the handlers (once; idempotent). Call it from main().
void remove_temporary_files_on_signals();

/// Registers `path` (and `path` + ".aux.xml", GDAL's side file) for removal on
/// those signals while the guard lives; the destructor only unregisters.
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const std::string& path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace rfm
