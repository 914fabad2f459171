#pragma once
// Phase timer: accumulates wall time per named phase of the step (design.md section 2).
#include <chrono>
#include <string>
#include <vector>

namespace csph {

class PhaseTimer {
 public:
  // Returns the index of a phase, creating it on first use; keep the index to avoid lookups.
  int phase(const std::string& name);
  void add(int phase, double seconds) { seconds_[phase] += seconds; }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& seconds() const { return seconds_; }
  void set(int phase, double s) { seconds_[phase] = s; }

  class Scope {
   public:
    Scope(PhaseTimer& t, int phase) : t_(t), phase_(phase), start_(clock::now()) {}
    ~Scope() { t_.add(phase_, std::chrono::duration<double>(clock::now() - start_).count()); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    using clock = std::chrono::steady_clock;
    PhaseTimer& t_;
    int phase_;
    clock::time_point start_;
  };

 private:
  std::vector<std::string> names_;
  std::vector<double> seconds_;
};

double wall_seconds();  // monotonic seconds since an arbitrary origin

}  // namespace csph
