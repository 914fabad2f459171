#pragma once
// REFERENCES: shell-paper Sec. III B, Table II (CJ state), Eq. 16 (unreacted Hugoniot), Eqs. 14-15
// (Riemann parameter mixing), c_s = 2319 m/s, s_s = 1.447, s_g = (omega_g + 2)/2;
// physics-notes.md sections 8.3 (CJ scan, von Neumann spike, Eq. 16 caution) and 8.4;
// docs/explosive.md.
//
// All Hugoniots start from the unreacted reference state x = 1, E = 0, P = 0 (Eq. 6). With
// e = E/v_s0 = P (1 - x)/2 (Rankine-Hugoniot energy) in Eq. 6/7:
//   P_H(x) = (F(x) - e0) / (x/omega - (1 - x)/2),   D^2 = U_s^2 = v_s0 P_H / (1 - x),
//   u_p = U_s (1 - x)   (mass flow),   P = rho_s0 U_s u_p   (momentum).
// Products (e0 = -rho_s0 Q): the CJ point minimises D^2 on the product Hugoniot, equivalently
// the Rayleigh line is tangent: -P_H'(x) (1 - x) = P_H(x); then c_CJ = D - u = D x.
// Solid (e0 = F_s(1)): Eq. 16 in its corrected form (physics-notes 8.3; the printed equation has
// an extra factor 2 on the F term):
//   x^2 - 2 (1+w)/(2+w) x + w/(2+w) - (2w/(2+w)) (v_s0/U_s^2) [F_s(1) - F_s(x)] = 0,
// which is the same curve as P_H above.
#include <cmath>

#include "csph/materials/explosive/jwl.hpp"

namespace csph::explosive {

// Hugoniot pressure of a JWL phase from the unreacted reference state (GPa); x in (x_lim, 1),
// x_lim = omega/(2 + omega).
double hugoniot_pressure(const JwlPhase& ph, double x);

struct ShockPoint {
  double x = 1.0;   // v/v_s0 behind the shock
  double p = 0.0;   // GPa
  double us = 0.0;  // shock speed, km/s
  double up = 0.0;  // particle speed, km/s
};
// The shock state at compression x on the Hugoniot of ph (solid: Eq. 16 corrected).
ShockPoint hugoniot_point(const JwlPhase& ph, double x);

// Residual of Eq. 16 at (x, U_s); f_factor = 1 is the corrected form, 2 the printed one.
double eq16_residual(const JwlPhase& solid, double x, double us, double f_factor = 1.0);
// U_s from Eq. 16 solved for given x (f_factor as above), km/s.
double eq16_shock_speed(const JwlPhase& solid, double x, double f_factor = 1.0);

struct CjState {
  double p = 0.0;      // GPa
  double d = 0.0;      // detonation speed, km/s
  double x = 0.0;      // v_CJ / v_s0
  double rho = 0.0;    // g/cm^3
  double u = 0.0;      // particle speed, km/s
  double c = 0.0;      // sound speed D - u, km/s
  double c_eos = 0.0;  // products' isentropic sound speed at the CJ state (checks tangency)
  double E = 0.0;      // specific energy, MJ/kg
  double T = 0.0;      // temperature, K
  int iterations = 0;
  bool ok = false;
};
// The CJ state of the products' Hugoniot (scan of D^2 on [x_lo, x_hi], then bisection of the
// tangency condition to rounding level).
CjState cj_state(const JwlPhase& products, double x_lo = 0.5, double x_hi = 0.95);

// The von Neumann spike: the unreacted Hugoniot point with U_s = D.
ShockPoint von_neumann_point(const JwlPhase& solid, double d);

// Linear U_s = c + s u_p descriptions of a Hugoniot.
struct UsUp {
  double c = 0.0;  // km/s
  double s = 0.0;
};
// c0 (weak-shock limit, = isentropic c at the reference state) and the initial slope s0.
UsUp hugoniot_origin(const JwlPhase& ph);
// Least-squares fit on points uniform in x (step dx) with 0 < P <= p_max.
UsUp hugoniot_fit(const JwlPhase& ph, double p_max, double dx = 1e-4);
// u_p where the local slope dU_s/du_p equals s (first crossing going up in pressure), km/s;
// NaN if the slope never falls to s.
double hugoniot_up_at_slope(const JwlPhase& ph, double s);

// Eqs. 14-15: c^2 = lambda c_g^2 + (1 - lambda) c_s^2,  s = lambda s_g + (1 - lambda) s_s.
inline UsUp mix_riemann(double lambda, const UsUp& solid, const UsUp& gas) {
  const double l = lambda < 0.0 ? 0.0 : (lambda > 1.0 ? 1.0 : lambda);
  return {std::sqrt(l * gas.c * gas.c + (1.0 - l) * solid.c * solid.c),
          l * gas.s + (1.0 - l) * solid.s};
}
// Product slope s_g = (omega_g + 2)/2 (strong-shock limit of the products' Hugoniot).
inline double products_slope(double omega_g) {
  return 0.5 * (omega_g + 2.0);
}

}  // namespace csph::explosive
