#pragma once
// SIGINT, SIGTERM and SIGHUP ask the run to stop (design.md section 4: exit status 3). The
// handler only records the signal; the step loop checks it after every step (and writes a
// checkpoint), the long setup loops (packing relaxation, lighting solve) and the phases of a
// restart's setup throw Interrupted.
#include <csignal>
#include <stdexcept>
#include <string>

namespace csph {

// A stop asked for by a signal, thrown where no checkpoint can be written (setup).
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int sig, const std::string& where);
  int signal() const { return sig_; }

 private:
  int sig_;
};

// Installs the handler for SIGINT, SIGTERM and SIGHUP while it lives (nested guards keep the
// outermost one's state). One-shot (SA_RESETHAND): a second signal of the same kind takes the
// default action, so a user can always stop the process at once.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_[3]{};
};

// The signal received while a guard is installed (0: none).
int interrupt_signal();
// Throws Interrupted(where) when a signal was received.
void throw_if_interrupted(const char* where);

}  // namespace csph
