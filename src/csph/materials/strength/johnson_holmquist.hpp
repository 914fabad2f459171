#pragma once
// REFERENCES: shell-paper Sec. III A, Eqs. 1-4 and Table I (boron-carbide strength sigma_d(P, D));
// physics-notes.md section 7 (7.1 Table I evaluated, failure kinetics "not available" and the
// suggested law; 7.2 JH-2 equations, bulking and the B4C set; 7.3 derived values);
// Johnson & Holmquist, AIP Conf. Proc. 309 (1994) (JH-2); docs/strength.md (J1-J10).
//   sigma_d(P, D) = sigma_i(P) - D (sigma_i(P) - sigma_f(P))                        (Eq. 1, J1)
//   sigma_l(P) = s0 + (smax - s0){1 - exp[-alpha_l (P - P0)]},  P > P0               (Eq. 2, J2)
//   sigma_l(P) = s0 (P + T_l)/(P0 + T_l),                       P <= P0, >= 0        (Eq. 2, J2)
//   alpha_l = s0 / [(smax - s0)(P0 + T_l)]           (Eq. 3: value and slope continuous, J3)
//   sigma_l(P, eps*) = sigma_l(P)(1 + C ln eps*),  eps* = max(eps_dot_eq/eps_dot0, 1) (Eq. 4, J4)
//   T(D) = T_i - D (T_i - T_f)        (tensile limit, T_f = 0 default: T -> 0 when failed, J5)
//   P = K1 mu + K2 mu^2 + K3 mu^3 (mu > 0), K1 mu (mu <= 0), mu = rho/rho0 - 1; P >= -T(D) (J6)
//   c_B^2 = (dP/dmu)/rho0,  c_L^2 = c_B^2 + 4G/(3 rho)                                    (J7)
//   bulking dP_{n+1} = dP_n - X + sqrt(X^2 + 2 beta K1 dU),  X = max(K1 mu + dP_n, 0)
//           (the JH-2 form for X >= 0),
//           dU = [sigma_d(D_n)^2 - sigma_d(D_{n+1})^2]/(6G) >= 0                          (J8)
//   JH-2 damage: dD = d eps_p / eps_p^f,  eps_p^f = max(D1 (P* + T*)^D2, eps_f_min),
//           P* = P/P_HEL, T* = T_i/P_HEL                                                  (J9)
//   kinetic damage: dD/dt = (1 - D)/tau_f while the state is on the current failure surface
//           (sigma_eq_trial >= sigma_d(P, D)) or at the tensile cutoff; exact step
//           D_{n+1} = 1 - (1 - D_n) exp(-dt/tau_f)                                       (J10)
// Units: GPa, g/cm^3, km/s, us, 1/us (eps_dot0 = 1 /s = 1e-6 /us), MJ/kg.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "csph/core/vec3.hpp"
#include "csph/materials/strength/hypoelastic.hpp"

namespace csph::strength {

// One strength limit of Eq. 2 (lambda = i intact or f failed), GPa.
struct StrengthCurve {
  double sigma0 = 0;     // sigma_l^0, strength at P = P0
  double sigma_max = 0;  // sigma_l^max, asymptote at high pressure
  double P0 = 0;         // P_l^0, end of the linear part
  double T = 0;          // T_l, tensile pressure where the linear part reaches zero
};

enum class DamageLaw {
  jh2_plastic_strain,  // JH-2: dD = d eps_p / eps_p^f (J9); the default (docs/strength.md)
  kinetic,             // explicit time kinetics with time constant tau_f (J10)
};

// Boron carbide: JH-2 B4C base (physics-notes 7.2) with the Table I(c) strength curves (the
// paper's final set). Use the presets below for the three Table I sets.
struct JhParams {
  // Elasticity and polynomial EOS (JH-2 B4C).
  double rho0 = 2.51;  // g/cm^3
  double G = 197.0;    // shear modulus, GPa
  double K1 = 233.0;   // GPa
  double K2 = -593.0;  // GPa
  double K3 = 2800.0;  // GPa
  // Strength (Eqs. 1-4).
  StrengthCurve intact{10.0, 14.3, 6.0, 0.26};  // T_i = JH-2 T
  StrengthCurve failed{1.0, 2.0, 6.0, 0.0};     // T_f = 0
  double C = 0.005;                             // strain-rate constant of Eq. 4
  double eps_dot0 = 1e-6;                       // rate divider, 1/us (= 1 /s)
  // Bulking (JH-2).
  double beta = 1.0;  // fraction of released elastic energy converted to potential energy
  // Failure kinetics.
  DamageLaw damage_law = DamageLaw::jh2_plastic_strain;
  double D1 = 0.001;  // JH-2 eps_p^f = D1 (P* + T*)^D2
  double D2 = 0.5;
  double eps_f_min = 0.0;  // floor of eps_p^f (0: JH-2 as published)
  double HEL = 19.0;       // GPa, JH-2 normalisation (P* = P/P_HEL) and derived sigma_HEL
  double P_HEL = 8.71;     // GPa
  double tau_f = 0.03;     // us, kinetic law; ~ h/c_S = 0.26 mm / 8.86 km/s (dx = 0.2 mm)
};

// Table I presets: (a) "hard" (Vogler), (b) "soft" (Grady), (c) adjusted.
constexpr JhParams b4c_hard() {
  JhParams p;
  p.intact = {6.7, 14.3, 2.3, 0.26};
  p.failed = {5.0, 8.5, 5.0, 0.0};
  return p;
}
constexpr JhParams b4c_soft() {
  JhParams p;
  p.intact = {6.7, 14.3, 2.3, 0.26};
  p.failed = {1.0, 2.0, 2.0, 0.0};
  return p;
}
constexpr JhParams b4c_adjusted() {
  JhParams p;
  p.intact = {10.0, 14.3, 6.0, 0.26};
  p.failed = {1.0, 2.0, 6.0, 0.0};
  return p;
}

// ---- Strength (Eqs. 1-4) ----

// alpha_l of Eq. 3; +inf for a flat curve (sigma_max == sigma0).
inline double curve_alpha(const StrengthCurve& c) {
  const double ds = c.sigma_max - c.sigma0;
  return ds > 0 ? c.sigma0 / (ds * (c.P0 + c.T)) : std::numeric_limits<double>::infinity();
}

// sigma_l(P) of Eq. 2, clamped at 0 below P = -T_l.
inline double curve_strength(const StrengthCurve& c, double P) {
  if (P <= c.P0) return std::max(0.0, c.sigma0 * (P + c.T) / (c.P0 + c.T));
  const double ds = c.sigma_max - c.sigma0;
  if (!(ds > 0)) return c.sigma0;
  return c.sigma0 + ds * (-std::expm1(-curve_alpha(c) * (P - c.P0)));
}

// d sigma_l/dP (continuous at P0 by Eq. 3).
inline double curve_slope(const StrengthCurve& c, double P) {
  if (P <= c.P0) return P > -c.T ? c.sigma0 / (c.P0 + c.T) : 0.0;
  const double ds = c.sigma_max - c.sigma0;
  if (!(ds > 0)) return 0.0;
  const double a = curve_alpha(c);
  return ds * a * std::exp(-a * (P - c.P0));
}

// Strain-rate factor of Eq. 4, 1 + C ln(eps*), with eps* = eps_dot_eq/eps_dot0 clamped to >= 1 so
// that the factor never drops below 1 (quasi-static and slower rates use the static curve).
inline double rate_factor(double C, double eps_dot_eq, double eps_dot0) {
  const double x = eps_dot_eq / eps_dot0;
  return x > 1.0 ? 1.0 + C * std::log(x) : 1.0;
}

// Tensile pressure limit T(D), linear in D between T_i (intact) and T_f (failed).
inline double tensile_limit(const JhParams& p, double D) {
  return p.intact.T - D * (p.intact.T - p.failed.T);
}

// sigma_d(P, D, eps_dot_eq) of Eqs. 1 and 4, GPa.
inline double strength_limit(const JhParams& p, double P, double D, double eps_dot_eq) {
  const double si = curve_strength(p.intact, P), sf = curve_strength(p.failed, P);
  return (si - D * (si - sf)) * rate_factor(p.C, eps_dot_eq, p.eps_dot0);
}

// ---- Polynomial EOS (JH-2) ----

inline double eos_mu(const JhParams& p, double rho) {
  return rho / p.rho0 - 1.0;
}

// Pressure without bulking, GPa.
inline double eos_pressure(const JhParams& p, double mu) {
  return mu > 0 ? mu * (p.K1 + mu * (p.K2 + mu * p.K3)) : p.K1 * mu;
}
inline double eos_dp_dmu(const JhParams& p, double mu) {
  return mu > 0 ? p.K1 + mu * (2.0 * p.K2 + 3.0 * mu * p.K3) : p.K1;
}
// Bulk sound speed c_B = sqrt(dP/drho) = sqrt((dP/dmu)/rho0), km/s.
inline double bulk_sound_speed(const JhParams& p, double rho) {
  return std::sqrt(std::max(eos_dp_dmu(p, eos_mu(p, rho)), 0.0) / p.rho0);
}
// Longitudinal (elastic-precursor) speed c_L = sqrt(c_B^2 + 4G/(3 rho)), km/s.
inline double longitudinal_sound_speed(double c_bulk, double G, double rho) {
  return std::sqrt(c_bulk * c_bulk + 4.0 * G / (3.0 * rho));
}
// Shear wave speed c_S = sqrt(G/rho), km/s.
inline double shear_sound_speed(double G, double rho) {
  return std::sqrt(G / rho);
}

// ---- Bulking (JH-2) ----

// Elastic shear energy per unit volume released when the strength drops from sigma_old to
// sigma_new: U = sigma^2/(6G), GPa (= energy per volume); 0 if the strength does not drop.
inline double released_elastic_energy(double sigma_old, double sigma_new, double G) {
  return std::max(0.0, sigma_old * sigma_old - sigma_new * sigma_new) / (6.0 * G);
}

// New bulking pressure (J8): the root of dP^2 - dP_n^2 + 2 K1 mu (dP - dP_n) = 2 beta K1 dU, i.e.
// the potential energy (dP^2/2 + K1 mu dP)/K1 of the bulking increment equals beta dU. X is
// clamped at 0: when K1 mu + dP_n < 0 (net tension) the increment starts from zero instead of
// jumping to the far root. Monotone: dU >= 0 never lowers dP.
inline double bulking_update(double dP_old, double mu, double K1, double beta, double dU) {
  if (!(dU > 0) || !(beta > 0)) return dP_old;
  const double x = std::max(K1 * mu + dP_old, 0.0);
  return dP_old + std::sqrt(x * x + 2.0 * beta * K1 * dU) - x;
}

// ---- Failure kinetics ----

// JH-2 plastic strain to fracture eps_p^f(P) (J9); eps_f_min when P* + T* <= 0.
inline double failure_strain(const JhParams& p, double P) {
  const double x = (P + p.intact.T) / p.P_HEL;
  const double ef = x > 0 ? p.D1 * std::pow(x, p.D2) : 0.0;
  return std::max(ef, p.eps_f_min);
}

// JH-2 damage step: D + dep/eps_p^f, capped at 1; eps_p^f = 0 fails at once on any dep > 0.
inline double damage_jh2(const JhParams& p, double D, double dep, double P) {
  if (!(dep > 0)) return D;
  const double ef = failure_strain(p, P);
  return ef > 0 ? std::min(1.0, D + dep / ef) : 1.0;
}

// Kinetic damage step (J10), exact for dD/dt = (1 - D)/tau_f: stays in [0, 1], monotone, stable
// for any dt. `driving` says whether the state is on the failure surface this step.
inline double damage_kinetic(double D, double dt, double tau_f, bool driving) {
  if (!driving || !(dt > 0)) return D;
  return std::clamp(1.0 - (1.0 - D) * std::exp(-dt / tau_f), D, 1.0);
}

// tau_f = h/c_S: the time a shear wave (a crack front at most) needs to cross one smoothing length.
inline double tau_f_from_h(double h, double G, double rho0) {
  return h / shear_sound_speed(G, rho0);
}

// ---- Validation and derived values ----

// Empty string if physical, else a message naming the offending parameter.
std::string validate(const JhParams& p);

// Poisson ratio from K1 and G: (3K - 2G)/(2(3K + G)).
inline double poisson_ratio(const JhParams& p) {
  return (3.0 * p.K1 - 2.0 * p.G) / (2.0 * (3.0 * p.K1 + p.G));
}

// sigma_HEL = 1.5 (HEL - P_HEL) of the JH-2 normalisation, GPa.
inline double sigma_hel(const JhParams& p) {
  return 1.5 * (p.HEL - p.P_HEL);
}

// Elastic uniaxial-strain loading path of this code's hypoelastic model (sigma_eq = 2G ln(1+mu),
// P = P(mu)) intersected with the intact limit sigma_i(P) f: the model's HEL.
struct HelState {
  double mu = 0, P = 0;
  double sigma_eq = 0;  // = sigma_i(P) f
  double sigma_x = 0;   // longitudinal stress magnitude P + 2/3 sigma_eq (the HEL)
};
HelState hel_uniaxial(const JhParams& p, double eps_dot_eq = 0.0);

// ---- Per-particle update ----

// History variables of one B4C particle.
struct JhState {
  SymTensor3 S;        // deviatoric stress, GPa
  double D = 0;        // damage in [0, 1]
  double eps_p = 0;    // equivalent plastic strain
  double dP_bulk = 0;  // bulking pressure, GPa (>= 0)
};

struct JhStep {
  double p = 0;            // pressure with bulking and tensile cutoff, GPa
  double c_bulk = 0;       // bulk sound speed, km/s
  double c_long = 0;       // longitudinal sound speed, km/s
  double sigma_eq = 0;     // equivalent stress after the return, GPa
  double sigma_limit = 0;  // sigma_d(P, D, eps_dot) used for the return, GPa
  double dep = 0;          // plastic strain increment of the step
  double dw = 0;           // plastic work per unit mass, MJ/kg (informative)
  double dD = 0;           // damage increment of the step
};

// One step of the boron-carbide model for one particle, from its density after the step, its
// velocity gradient L (1/us) over the step, and dt (us); updates `st` and returns the new pressure
// and speeds. Order: docs/strength.md section 5. Allocates nothing.
JhStep jh_update(const JhParams& p, const Tensor3& L, double dt, double rho, JhState& st);

// The same without the elastic predictor: st.S already holds the trial deviator (a run's
// integrator advances S, E52), eps_dot_eq is the equivalent strain rate (S3) of the step.
JhStep jh_return(const JhParams& p, double eps_dot_eq, double dt, double rho, JhState& st);

}  // namespace csph::strength
