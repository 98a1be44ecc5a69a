#include "rfm/util/temporary_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace rfm {

namespace {

// A signal handler may only call async-signal-safe functions (unlink,
// raise), so the paths live in fixed buffers that a slot's flag publishes.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096 + 16;
struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax];
  char aux[kPathMax];
};
Slot g_slots[kSlots];
std::mutex g_mutex;  // serializes registration only; the handler takes no lock

extern "C" void on_signal(int sig) {
  for (Slot& s : g_slots)
    if (s.used.load()) {
      ::unlink(s.path);
      ::unlink(s.aux);
    }
  // The default action: the process ends as killed by `sig`.
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void remove_temporary_files_on_signals() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
      struct sigaction old {};
      ::sigaction(sig, nullptr, &old);
      if (old.sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring it
      struct sigaction sa {};
      sa.sa_handler = on_signal;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

TemporaryFileGuard::TemporaryFileGuard(const std::string& path) {
  if (path.size() + 9 >= kPathMax) return;  // too long to register; never for real outputs
  const std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kSlots; ++i) {
    Slot& s = g_slots[i];
    if (s.used.load()) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    std::memcpy(s.aux, path.c_str(), path.size());
    std::memcpy(s.aux + path.size(), ".aux.xml", 9);
    s.used.store(true);
    slot_ = i;
    return;
  }
}

TemporaryFileGuard::~TemporaryFileGuard() {
  if (slot_ < 0) return;
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_slots[slot_].used.store(false);
}

}  // namespace rfm
