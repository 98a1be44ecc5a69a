// Owning handles for PROJ objects and PROJ's last error as text: shared by
// every file of the library that calls PROJ's C API. Internal header.
#pragma once

#include <proj.h>

#include <memory>
#include <string>

namespace rfm::detail {

struct ProjContextDeleter {
  void operator()(PJ_CONTEXT* c) const { proj_context_destroy(c); }
};
struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using ProjContextPtr = std::unique_ptr<PJ_CONTEXT, ProjContextDeleter>;
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

/// PROJ's message for the last error of `ctx`.
inline std::string proj_error(PJ_CONTEXT* ctx) {
  const int err = proj_context_errno(ctx);
  const char* s = err ? proj_context_errno_string(ctx, err) : nullptr;
  return s ? std::string(s) : std::string("unknown PROJ error");
}

}  // namespace rfm::detail
