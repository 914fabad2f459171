#include "csph/core/interrupt.hpp"

#include <fmt/format.h>

#include <atomic>

namespace csph {

namespace {
std::atomic<int> g_signal{0};
int g_depth = 0;  // installed guards (only the outermost clears the flag)
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
extern "C" void csph_on_signal(int sig) {
  g_signal.store(sig);
}
}  // namespace

Interrupted::Interrupted(int sig, const std::string& where)
    : std::runtime_error(fmt::format("interrupted by signal {} during {}", sig, where)),
      sig_(sig) {}

InterruptGuard::InterruptGuard() {
  if (g_depth++ == 0) g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = csph_on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &sa, &old_[k]);
}

InterruptGuard::~InterruptGuard() {
  for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &old_[k], nullptr);
  --g_depth;
}

int interrupt_signal() {
  return g_signal.load();
}

void throw_if_interrupted(const char* where) {
  if (const int sig = g_signal.load(); sig != 0) throw Interrupted(sig, where);
}

}  // namespace csph
