#pragma once
// REFERENCES: physics-notes.md section 4 caution 4 (s = (gamma+1)/2 for the Dukowicz solver).
// p = (gamma - 1) rho e,  c^2 = gamma p / rho.
#include <algorithm>
#include <cmath>

#include "csph/materials/eos.hpp"

namespace csph::eos {

struct IdealGas {
  static constexpr bool energy_nonnegative = true;  // p = (gamma - 1) rho e >= 0 needs e >= 0
  double gamma = 1.4;
  double rho0 = 1.0;  // reference density, only for setup defaults

  EosResult eval(double rho, double e) const {
    const double p = (gamma - 1.0) * rho * std::max(e, 0.0);
    return {p, std::sqrt(gamma * p / rho), 0.5 * (gamma + 1.0), 0.0, 0.0};
  }
  double energy_from_pressure(double rho, double p) const { return p / ((gamma - 1.0) * rho); }
};

}  // namespace csph::eos
