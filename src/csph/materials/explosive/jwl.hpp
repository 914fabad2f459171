#pragma once
// REFERENCES: shell-paper Sec. III B, Eqs. 6-9 (JWL of the unreacted solid and of the products,
// with the functions F_i, G_i printed after Eq. 13); physics-notes.md section 8.2;
// docs/explosive.md.
//
// Reduced variables (both phases are normalised by the SOLID reference volume v_s0 = 1/rho_s0):
//   x = v/v_s0 (Eq. 6-9 "v~"),  e = E/v_s0 = rho_s0 E  (GPa),  C = rho_s0 c_v  (GPa/K).
//   F(x) = A (x/w - 1/R1) exp(-R1 x) + B (x/w - 1/R2) exp(-R2 x)
//   G(x) = (A/R1) exp(-R1 x) + (B/R2) exp(-R2 x)
//   Eq. 6/7 (caloric):  e = P x / w - F(x) + e0,   e0 = F_s(1) (solid), -rho_s0 Q (products)
//   Eq. 8/9 (thermal):  P = (w/x) [C T + G(x) + F(x)]
// Since G + F = (x/w)(A e^{-R1 x} + B e^{-R2 x}), Eqs. 6-9 are the Mie-Grueneisen form
//   P(x,T) = w C T / x + Pc(x),   e(x,T) = C T + G(x) + e0,   Pc = -G' = A e^{-R1 x} + B e^{-R2 x},
// i.e. a T = 0 isentrope Pc(x) plus a thermal part with constant Grueneisen w and constant c_v:
// thermodynamically consistent, isentropes T x^w = const, and the isentropic sound speed is
//   c^2 = v_s0 [ w (1 + w) C T + x^2 (R1 A e^{-R1 x} + R2 B e^{-R2 x}) ]            (km/s)^2.
// With Table II the solid reference state (x = 1, E = 0) has P = 0 and T = 298 K.
// Units: v cm^3/g, E MJ/kg, P GPa, T K, c_v MJ/(kg K); GPa cm^3/g = MJ/kg = (km/s)^2.
#include <cmath>

namespace csph::explosive {

// JWL coefficients of one phase as printed in Table II.
struct JwlCoeffs {
  double A = 0.0;      // GPa
  double B = 0.0;      // GPa
  double R1 = 1.0;     // -
  double R2 = 1.0;     // -
  double omega = 0.3;  // Grueneisen coefficient w
  double cv = 1e-3;    // MJ/(kg K)
};

// The cold (T = 0) part at one reduced volume: two exponentials, shared by all derived values.
struct JwlCold {
  double G;    // G(x), GPa
  double pc;   // Pc(x) = -G'(x), GPa
  double dpc;  // Pc'(x), GPa
};

// One JWL phase of Eqs. 6-9 bound to the solid reference density and its energy constant e0.
class JwlPhase {
 public:
  JwlPhase() = default;
  JwlPhase(const JwlCoeffs& k, double rho_s0, double e0)
      : k_(k), rho0_(rho_s0), v0_(1.0 / rho_s0), C_(rho_s0 * k.cv), e0_(e0) {}
  // Eq. 6: e0 = F_s(1), so that E = 0 and P = 0 at x = 1 (the unreacted reference state).
  static JwlPhase solid(const JwlCoeffs& k, double rho_s0) {
    JwlPhase p(k, rho_s0, 0.0);
    p.e0_ = p.F(1.0);
    return p;
  }
  // Eq. 7: e0 = -Q per unit v_s0, Q in MJ/kg (Q of Eq. 7 is rho_s0 Q, GPa).
  static JwlPhase products(const JwlCoeffs& k, double rho_s0, double q_mj_per_kg) {
    return JwlPhase(k, rho_s0, -rho_s0 * q_mj_per_kg);
  }

  const JwlCoeffs& coeffs() const { return k_; }
  double rho0() const { return rho0_; }  // g/cm^3 (solid reference)
  double v0() const { return v0_; }      // cm^3/g
  double C() const { return C_; }        // GPa/K
  double e0() const { return e0_; }      // GPa
  double omega() const { return k_.omega; }

  // ---- reduced-variable pieces (x = v/v_s0, e = E/v_s0) ----
  double F(double x) const {
    return k_.A * (x / k_.omega - 1.0 / k_.R1) * std::exp(-k_.R1 * x) +
           k_.B * (x / k_.omega - 1.0 / k_.R2) * std::exp(-k_.R2 * x);
  }
  double dF(double x) const {
    return k_.A * (1.0 / k_.omega + 1.0 - k_.R1 * x / k_.omega) * std::exp(-k_.R1 * x) +
           k_.B * (1.0 / k_.omega + 1.0 - k_.R2 * x / k_.omega) * std::exp(-k_.R2 * x);
  }
  double G(double x) const {
    return k_.A / k_.R1 * std::exp(-k_.R1 * x) + k_.B / k_.R2 * std::exp(-k_.R2 * x);
  }
  JwlCold cold(double x) const {
    const double a = k_.A * std::exp(-k_.R1 * x), b = k_.B * std::exp(-k_.R2 * x);
    return {a / k_.R1 + b / k_.R2, a + b, -(k_.R1 * a + k_.R2 * b)};
  }
  double pc(double x) const { return cold(x).pc; }
  double dpc(double x) const { return cold(x).dpc; }

  double p_xT(double x, double T) const { return k_.omega * C_ * T / x + pc(x); }    // Eq. 8/9
  double e_xT(double x, double T) const { return C_ * T + G(x) + e0_; }              // Eq. 6-9
  double T_xe(double x, double e) const { return (e - G(x) - e0_) / C_; }            // Eq. 6-9
  double p_xe(double x, double e) const { return k_.omega / x * (e - e0_ + F(x)); }  // Eq. 6/7
  double e_xp(double x, double p) const { return p * x / k_.omega - F(x) + e0_; }    // Eq. 6/7
  // Derivatives of Eq. 8/9: (dP/dx)_T, (dP/dT)_x, and (de/dx)_T = -Pc, (de/dT)_x = C.
  double dp_dx_T(double x, double T) const { return -k_.omega * C_ * T / (x * x) + dpc(x); }
  double dp_dT_x(double x) const { return k_.omega * C_ / x; }
  // (dP/dx)_e of Eq. 6/7 and (dP/de)_x.
  double dp_dx_e(double x, double e) const {
    return -k_.omega / (x * x) * (e - e0_ + F(x)) + k_.omega / x * dF(x);
  }
  double dp_de_x(double x) const { return k_.omega / x; }
  // Isentropic sound speed squared (km/s)^2 at (x, T); may be <= 0 in deep tension (spinodal).
  double c2_xT(double x, double T) const {
    return v0_ * (k_.omega * (1.0 + k_.omega) * C_ * T - x * x * dpc(x));
  }

  // ---- physical units: v cm^3/g, E MJ/kg, P GPa, T K ----
  double pressure(double v, double T) const { return p_xT(v * rho0_, T); }             // P(v,T)
  double energy(double v, double T) const { return v0_ * e_xT(v * rho0_, T); }         // E(v,T)
  double temperature(double v, double E) const { return T_xe(v * rho0_, E * rho0_); }  // T(v,E)
  double pressure_ve(double v, double E) const { return p_xe(v * rho0_, E * rho0_); }  // P(v,E)
  double energy_from_pressure(double v, double P) const {  // E(P,v), Eq. 6/7
    return v0_ * e_xp(v * rho0_, P);
  }
  // (dP/dv)_E in GPa g/cm^3 and (dP/dE)_v in GPa/(MJ/kg) = g/cm^3.
  double dp_dv_e(double v, double E) const { return rho0_ * dp_dx_e(v * rho0_, E * rho0_); }
  double dp_dE_v(double v) const { return rho0_ * dp_de_x(v * rho0_); }
  double dT_dE_v() const { return rho0_ / C_; }
  double sound_speed2(double v, double T) const { return c2_xT(v * rho0_, T); }

 private:
  JwlCoeffs k_{};
  double rho0_ = 1.0, v0_ = 1.0, C_ = 1e-3, e0_ = 0.0;
};

}  // namespace csph::explosive
