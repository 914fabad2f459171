#pragma once
// REFERENCES: physics-notes.md section 7.4 (B4C Us-up c and s: K2 < 0 gives a negative small-strain
// slope), section 4 caution 5 (s > 0 is a divisor of the Dukowicz solver), section 3 (elastic
// precursor needs rho c_L); docs/strength.md (R1-R3).
// The polynomial EOS has no energy term, so its Hugoniot is the curve P(mu) itself. With
// eta = mu/(1 + mu) (= 1 - rho0/rho), the Rayleigh line gives
//   Us = sqrt(P/(rho0 eta)),  up = Us eta                                              (R1)
// and a least-squares line Us = c0 + s up over mu in (0, mu(P_fit_max)] (uniform in mu) gives s
// (R2). The solver's c is the particle's own Eulerian speed, chosen by RiemannSpeed (R3).
#include <algorithm>
#include <cmath>
#include <string>

#include "csph/materials/strength/johnson_holmquist.hpp"

namespace csph::strength {

struct UsUpFit {
  double c0 = 0;  // intercept, km/s
  double s = 0;   // slope as fitted (may be <= 0 for a short range)
};

// Least-squares Us-up line of the polynomial EOS between 0 and p_max (GPa), n samples.
inline UsUpFit usup_fit(const JhParams& p, double p_max, int n = 2000) {
  double lo = 0.0, hi = 1.0;  // mu(p_max) by bisection; P(mu) is monotone (validate())
  while (eos_pressure(p, hi) < p_max && hi < 64.0) hi *= 2.0;
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (lo + hi);
    (eos_pressure(p, m) < p_max ? lo : hi) = m;
  }
  const double mu_max = 0.5 * (lo + hi);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 1; k <= n; ++k) {
    const double mu = mu_max * k / n, eta = mu / (1.0 + mu);
    const double us = std::sqrt(eos_pressure(p, mu) / (p.rho0 * eta)), up = us * eta;
    sx += up, sy += us, sxx += up * up, sxy += up * us;
  }
  const double s = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - s * sx) / n, s};
}

// Which Eulerian speed the contact solver gets for a B4C particle.
enum class RiemannSpeed {
  longitudinal,     // c_L = sqrt(c_B^2 + 4G/(3 rho)): elastic precursor impedance (default)
  bulk,             // c_B from the EOS tangent: plastic/bulk shock impedance
  damage_weighted,  // c^2 = c_B^2 + (1 - D) 4G/(3 rho): c_L intact, c_B fully failed
};

struct RiemannParams {
  RiemannSpeed speed = RiemannSpeed::longitudinal;
  double p_fit_max = 40.0;  // GPa, upper end of the Us-up fit (the shell's B4C working range)
  double s_min = 0.1;       // floor of s, > 0 (fits below ~30 GPa give s < 0)
};

// Empty string if physical, else a message naming the parameter.
inline std::string validate(const RiemannParams& r) {
  if (!(std::isfinite(r.p_fit_max) && r.p_fit_max > 0))
    return "riemann_params: p_fit_max must be > 0";
  if (!(std::isfinite(r.s_min) && r.s_min > 0)) return "riemann_params: s_min must be > 0";
  return {};
}

// s for the Dukowicz solver: the working-range fit, floored at s_min (always > 0).
inline double riemann_slope(const JhParams& p, const RiemannParams& r) {
  return std::max(usup_fit(p, r.p_fit_max).s, std::max(r.s_min, 1e-6));
}

// c for the Dukowicz solver from the particle's bulk speed, density and damage.
inline double riemann_speed(const RiemannParams& r, double c_bulk, double G, double rho, double D) {
  switch (r.speed) {
    case RiemannSpeed::bulk:
      return c_bulk;
    case RiemannSpeed::damage_weighted:
      return std::sqrt(c_bulk * c_bulk + (1.0 - std::clamp(D, 0.0, 1.0)) * 4.0 * G / (3.0 * rho));
    case RiemannSpeed::longitudinal:
    default:
      return longitudinal_sound_speed(c_bulk, G, rho);
  }
}

}  // namespace csph::strength
