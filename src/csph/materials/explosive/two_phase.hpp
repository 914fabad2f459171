#pragma once
// REFERENCES: shell-paper Sec. III B, Eqs. 6-13 (two-phase JWL in pressure and temperature
// equilibrium); physics-notes.md section 8.2 (solver not given in the paper: project choice);
// docs/explosive.md (derivations, solver design, accuracy and cost).
//
// Given (lambda, v, E) find v_s, v_g, T (and P, E_s, E_g) with, in reduced variables x = v/v_s0,
// e = rho_s0 E and mass fractions m_s = 1 - lambda, m_g = lambda (see jwl.hpp):
//   x = m_s x_s + m_g x_g                                   (Eq. 10)
//   e = m_s e_s(x_s, T) + m_g e_g(x_g, T)                     (Eq. 11, with Eq. 13 T_s = T_g = T)
//   P_s(x_s, T) = P_g(x_g, T)                                 (Eq. 12)
// 1-D reduction: Eq. 10 gives the majority phase's volume from the minority phase's (the iterate
// u = x_g for lambda < 1/2, u = x_s otherwise, so no cancellation as lambda -> 0 or 1); Eq. 11 is
// linear in T and gives T(u) in closed form; the residual is phi(u) = P_s - P_g with the thermal
// pressures evaluated at T+ = max(T, 0). With T+ the residual is continuous, has one sign at each
// end of the bracket 0 < u < u_max and its root lies where T >= 0 (the spurious negative-T roots
// of the unclamped residual are removed); below the mixture's cold curve the root is the state of
// equal cold pressures (flag cold_limited). Safeguarded Newton on u phi(u) (analytic derivative;
// exact for the 1/u thermal pressure of an expanded minority phase) inside a bracket kept by sign,
// bisection (geometric on wide brackets) when Newton leaves it; optional warm start from a
// previous solution. lambda = 0 and lambda = 1 are evaluated directly as the single
// phase (no iteration). Never returns NaN for finite inputs with v > 0.
//
// Isentropic sound speed at fixed lambda (frozen composition, P and T equilibrium kept; reversible
// along de = -P dx). With K_k = -(dP_k/dx_k)_T = omega_k C_k T/x_k^2 - Pc_k'(x_k),
// b_k = (dP_k/dT) = omega_k C_k / x_k, Cm = m_s C_s + m_g C_g and T+ = max(T, 0):
//   -dP/dx|_S = [K_s K_g Cm + T+ (m_s b_s^2 K_g + m_g b_g^2 K_s)]
//               / [(m_s K_g + m_g K_s) Cm + T+ m_s m_g (b_s - b_g)^2]
//   c^2 = v_s0 x^2 (-dP/dx|_S)                                                    (km/s)^2
// (derivation in docs/explosive.md; it reduces to jwl.hpp c2_xT for lambda = 0, 1).
#include <cmath>

#include "csph/materials/explosive/jwl.hpp"

namespace csph::explosive {

// The two phases, both normalised by the solid reference volume (JwlPhase::solid / ::products).
struct TwoPhaseJwl {
  JwlPhase solid;
  JwlPhase gas;
};

// A previous solution to start from (v_s, v_g in cm^3/g); non-positive values mean "none".
struct EquilibriumGuess {
  double v_s = 0.0;
  double v_g = 0.0;
};

struct EquilibriumOptions {
  double rtol = 1e-13;  // |P_s - P_g| <= rtol * (sum of |pressure terms| + |dphi/du| u)
  // Maximum residual evaluations.
  int max_iter = 100;
};

struct EquilibriumState {
  double p = 0.0;  // mixture pressure, GPa ((1-lambda) P_s + lambda P_g)
  double T = 0.0;  // temperature from Eq. 11, K (< 0 only when cold_limited)
  // At lambda = 0 or 1 the absent phase has no state: it is reported at (v, max(T,0)), not in
  // equilibrium (v_k = v; E_k, p_k of that point).
  double v_s = 0.0;        // cm^3/g
  double v_g = 0.0;        // cm^3/g
  double E_s = 0.0;        // MJ/kg, at (v_s, T)
  double E_g = 0.0;        // MJ/kg, at (v_g, T)
  double p_s = 0.0;        // solid pressure at (v_s, max(T,0)), GPa
  double p_g = 0.0;        // product pressure at (v_g, max(T,0)), GPa
  double c2 = 0.0;         // isentropic sound speed squared at fixed lambda, (km/s)^2 (may be <= 0)
  int iterations = 0;      // residual evaluations (0 for lambda = 0 or 1)
  bool converged = false;  // residual within tolerance
  bool cold_limited = false;  // E below the cold curve: T < 0, pressures use T = 0
  double c() const { return c2 > 0.0 ? std::sqrt(c2) : 0.0; }
};

// Pressure-temperature equilibrium of Eqs. 10-13 for lambda in [0, 1] (clamped), v > 0 (cm^3/g),
// E (MJ/kg). Invalid input (v <= 0 or non-finite) returns converged = false with zeros.
EquilibriumState solve_equilibrium(const TwoPhaseJwl& m, double lambda, double v, double E,
                                   const EquilibriumGuess& guess = {},
                                   const EquilibriumOptions& opt = {});

inline EquilibriumGuess guess_from(const EquilibriumState& s) {
  return {s.v_s, s.v_g};
}

// Sound speed squared at fixed lambda from an equilibrium state (the formula above).
double mixture_c2(const TwoPhaseJwl& m, double lambda, const EquilibriumState& s);

}  // namespace csph::explosive
