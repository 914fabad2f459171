#pragma once
// REFERENCES: shell-paper Sec. III B, Eq. 5 (ignition and growth); physics-notes.md section 8.1
// (sign convention, Lee-Tarver constants and the 2/9 versus 2/3 growth exponent);
// docs/explosive.md.
//
//   dlambda/dt = I (1 - lambda)^x eta^r + J (1 - lambda)^x lambda^y P^z,   eta = v_0s/v_s - 1
// The printed leading minus signs of Eq. 5 are a sign convention: lambda (the product mass
// fraction) grows. eta <= 0 (solid not compressed) switches ignition off and P <= 0 switches growth
// off. Defaults: x = 2/9, y = 2/9 (paper; Lee-Tarver 1980 use y = 2/3), r = 4, z = 1.6, I = 44 /us,
// J = 0.126 /us GPa^-z (= Lee-Tarver's G = 200 Mbar^-1.6 /us).
//
// In-step update (advance_lambda): eta and P are frozen over the step (operator split; the caller
// passes the values it trusts, e.g. from the start of the step). With frozen a = I eta^r and
// b = J P^z the ODE is integrated in the variable m = 1 - (1 - lambda)^(1-x):
//   dm/dt = (1 - x) (a + b lambda^y),   lambda = 1 - (1 - m)^(1/(1-x)),
// whose right side is bounded (0 <= dm/dt <= (1-x)(a+b)) and regular at lambda = 1, so the finite-
// time completion lambda -> 1 is reached without overshoot and lambda stays in [0, 1] by
// construction (m is clamped to [0, 1]). Sub-cycling: adaptive Dormand-Prince 5(4) steps with
// local error control on m; the growth singularity lambda^y at small lambda is resolved by the step
// control. lambda = 0 with a = 0 stays 0 (the physical branch of the non-unique solutions).
#include <algorithm>
#include <cmath>

namespace csph::explosive {

struct IgnitionGrowthParams {
  double I = 44.0;       // ignition coefficient, 1/us
  double J = 0.126;      // growth coefficient, 1/us GPa^-z
  double x = 2.0 / 9.0;  // (1 - lambda) exponent
  double y = 2.0 / 9.0;  // growth exponent on lambda (2/9 paper, 2/3 Lee-Tarver)
  double r = 4.0;        // compression exponent
  double z = 1.6;        // pressure exponent ("Z" of Eq. 5)
};

// Ignition compression eta = v_0s/v_s - 1 of the solid phase (Eq. 5); > 0 in compression.
inline double ig_eta(double v0s, double vs) {
  return v0s / vs - 1.0;
}

// Frozen coefficients of one step: a = I eta^r (eta > 0), b = J P^z (P > 0).
inline double ig_ignition_coeff(const IgnitionGrowthParams& q, double eta) {
  return eta > 0.0 ? q.I * std::pow(eta, q.r) : 0.0;
}
inline double ig_growth_coeff(const IgnitionGrowthParams& q, double p) {
  return p > 0.0 ? q.J * std::pow(p, q.z) : 0.0;
}

// The rate of Eq. 5 in 1/us at one state (lambda clamped to [0, 1]).
inline double ig_rate(const IgnitionGrowthParams& q, double lambda, double eta, double p) {
  const double l = std::clamp(lambda, 0.0, 1.0);
  if (l >= 1.0) return 0.0;
  const double g = l > 0.0 ? ig_growth_coeff(q, p) * std::pow(l, q.y) : 0.0;
  return std::pow(1.0 - l, q.x) * (ig_ignition_coeff(q, eta) + g);
}

struct IgUpdate {
  double lambda = 0.0;  // lambda(t + dt), in [0, 1]
  int substeps = 0;     // accepted sub-steps
  int rejected = 0;     // rejected sub-steps
  bool ok = true;       // false: max_substeps reached (lambda still in [0, 1], less accurate)
};

namespace detail {
struct IgMap {
  double a, b, x, y;
  double lam(double m) const {  // lambda(m), accurate for small m
    if (m >= 1.0) return 1.0;
    return std::clamp(-std::expm1(std::log1p(-m) / (1.0 - x)), 0.0, 1.0);
  }
  double f(double m) const {  // dm/dt
    const double l = lam(m);
    return (1.0 - x) * (a + (l > 0.0 ? b * std::pow(l, y) : 0.0));
  }
};
}  // namespace detail

// lambda(t + dt) for frozen eta and P (see header). tol: local error per sub-step in m relative to
// |m| + 1e-6 (mostly relative, because errors made at small lambda are amplified by the growth
// term). Typical cost 10-30 sub-steps of 6 rate evaluations for a step that reacts most of the
// material. max_substeps bounds the cost; on reaching it the remainder is taken in one bounded
// explicit step (ok = false).
inline IgUpdate advance_lambda(const IgnitionGrowthParams& q, double lambda0, double eta, double p,
                               double dt, double tol = 1e-8, int max_substeps = 1000) {
  IgUpdate out;
  const double l0 = std::clamp(lambda0, 0.0, 1.0);
  out.lambda = l0;
  if (!(dt > 0.0) || l0 >= 1.0) return out;
  const detail::IgMap g{ig_ignition_coeff(q, eta), ig_growth_coeff(q, p), q.x, q.y};
  if (g.a <= 0.0 && (l0 <= 0.0 || g.b <= 0.0)) return out;  // nothing drives the reaction
  // Dormand-Prince 5(4) tableau (FSAL), local extrapolation.
  constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45, a42 = -56.0 / 15,
                   a43 = 32.0 / 9, a51 = 19372.0 / 6561, a52 = -25360.0 / 2187,
                   a53 = 64448.0 / 6561, a54 = -212.0 / 729, a61 = 9017.0 / 3168, a62 = -355.0 / 33,
                   a63 = 46732.0 / 5247, a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384,
                   b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84,
                   e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  double m = (l0 > 0.0) ? -std::expm1((1.0 - q.x) * std::log1p(-l0)) : 0.0;
  double t = 0.0;
  double k1 = g.f(m);
  double h = std::min(dt, 0.05 / std::max(k1, 1e-300));
  while (t < dt && m < 1.0) {
    h = std::min(h, dt - t);
    if (out.substeps + out.rejected >= max_substeps) {
      m = std::min(1.0, m + (dt - t) * g.f(m));
      out.ok = false;
      break;
    }
    const double k2 = g.f(m + h * a21 * k1);
    const double k3 = g.f(m + h * (a31 * k1 + a32 * k2));
    const double k4 = g.f(m + h * (a41 * k1 + a42 * k2 + a43 * k3));
    const double k5 = g.f(m + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4));
    const double k6 = g.f(m + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5));
    const double mn = m + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const double k7 = g.f(mn);
    const double err = std::abs(h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7));
    const double tl = tol * (std::abs(mn) + 1e-6);
    if (err <= tl || h <= 1e-14 * dt) {
      m = std::min(mn, 1.0);
      t += h;
      k1 = k7;
      ++out.substeps;
    } else {
      ++out.rejected;
    }
    const double fac = err > 0.0 ? 0.9 * std::pow(tl / err, 0.2) : 5.0;
    h *= std::clamp(fac, 0.2, 5.0);
  }
  out.lambda = g.lam(m);
  return out;
}

}  // namespace csph::explosive
