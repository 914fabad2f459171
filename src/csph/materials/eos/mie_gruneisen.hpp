#pragma once
// REFERENCES: shell-paper Eqs. 17-18 (Mie-Grueneisen with a linear Us-up Hugoniot reference);
// docs/equations.md (E1-E4).
//   x = rho0/rho, eta = 1 - x
//   P_r = rho0 c0^2 eta / (1 - s eta)^2                      (Eq. 18)
//   e_r = P_r eta / (2 rho0)                                  (Eq. 18)
//   P   = P_r + Gamma(rho) rho (e - e_r),  Gamma rho = Gamma0 rho0^q rho^(1-q)     (Eq. 17)
// q = 0 is Eq. 17 as printed (Gamma constant); q = 1 is the common Gamma rho = Gamma0 rho0.
// Isentropic sound speed c^2 = (dP/drho)_e + (P/rho^2)(dP/de)_rho.
#include <algorithm>
#include <cmath>

#include "csph/materials/eos.hpp"

namespace csph::eos {

struct MieGruneisen {
  static constexpr bool energy_nonnegative = false;  // e < 0 below the reference state is fine
  double rho0 = 1.0;                                 // g/cm^3
  double c0 = 1.0;                                   // km/s, bulk sound speed of the Us-up fit
  double s = 1.0;                                    // Us-up slope
  double gamma0 = 1.0;                               // Grueneisen coefficient
  double q = 0.0;                                    // Gamma rho = Gamma0 rho0^q rho^(1-q)
  double c_floor = 0.1;          // c >= c_floor * c0 in deep tension, where c^2 would vanish
  double tension_limit = 1e300;  // GPa: contact pressures below -tension_limit are cut off

  // eta is capped below the Hugoniot singularity eta = 1/s (physics-notes section 10).
  double eta_of(double rho) const { return std::min(1.0 - rho0 / rho, 0.9 / s); }

  EosResult eval(double rho, double e) const {
    const double eta = eta_of(rho);
    const double d = 1.0 - s * eta;
    const double k0 = rho0 * c0 * c0;
    const double pr = k0 * eta / (d * d);
    const double dpr_deta = k0 * (1.0 + s * eta) / (d * d * d);
    const double er = pr * eta / (2.0 * rho0);
    const double der_deta = (dpr_deta * eta + pr) / (2.0 * rho0);
    const double deta_drho = rho0 / (rho * rho);
    const double grho = gamma0 * std::pow(rho0, q) * std::pow(rho, 1.0 - q);
    const double dgrho_drho = (1.0 - q) * grho / rho;
    const double p = pr + grho * (e - er);
    const double dp_drho_e = (dpr_deta - grho * der_deta) * deta_drho + dgrho_drho * (e - er);
    const double c2 = dp_drho_e + p / (rho * rho) * grho;
    const double cmin = c_floor * c0;
    return {p, std::sqrt(std::max(c2, cmin * cmin)), s, 0.0, -tension_limit};
  }
  double energy_from_pressure(double rho, double p) const {
    const double eta = eta_of(rho);
    const double d = 1.0 - s * eta;
    const double pr = rho0 * c0 * c0 * eta / (d * d);
    const double er = pr * eta / (2.0 * rho0);
    const double grho = gamma0 * std::pow(rho0, q) * std::pow(rho, 1.0 - q);
    return er + (p - pr) / grho;
  }
};

}  // namespace csph::eos
