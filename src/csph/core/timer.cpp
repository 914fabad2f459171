#include "csph/core/timer.hpp"

namespace csph {

int PhaseTimer::phase(const std::string& name) {
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (names_[k] == name) return static_cast<int>(k);
  names_.push_back(name);
  seconds_.push_back(0.0);
  return static_cast<int>(names_.size()) - 1;
}

double wall_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

}  // namespace csph
