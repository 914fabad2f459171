#pragma once
// REFERENCES: physics-notes.md section 5 (Pade density update, predictor-velocity pitfall, time
// step); docs/equations.md (E40-E46) and docs/architecture.md (time integration).
// Kick-drift-kick with one pair evaluation per step. Velocity, density and specific energy are
// advanced by the trapezoidal rule from the rates at the start and at the end of the step; the
// end-of-step rates are evaluated at the predicted state (PEC), and positions drift with the
// half-step velocity (second order in time).
//   kick:    q_half = q^n + dt/2 qdot^n                   (q = v, e; rho by E40)
//   drift:   x^{n+1} = x^n + dt v_half
//   predict: q~ = q_half + dt/2 qdot^n ; h = eta (m/rho~)^(1/3)
//   [materials, halo, pair loop at the predicted state -> qdot^{n+1}]
//   correct: q^{n+1} = q_half + dt/2 qdot^{n+1}, and for e the compatible form (E45-E46)
//            e^{n+1} = e_half + dt/2 edot^{n+1} - |k1 - k0|^2/2, k0 = dt/2 a^n, k1 = dt/2 a^{n+1},
//            edot^{n+1} re-expressed at v^{n+1}: kinetic + internal energy conserved exactly
// Density uses the Pade(1,1) form rho' = rho (2 + eps)/(2 - eps), eps = (drho/dt / rho) dt (E40),
// which keeps rho positive for |eps| < 2.
#include <span>
#include <string>

#include "csph/particles/store.hpp"
#include "csph/physics/adaptive_h.hpp"

namespace csph {

struct IntegratorOptions {
  double cfl = 0.3;
  double h_factor = 1.2;
  double dt_max = 1e30;
  double dt_growth = 1.25;
  double density_change = 0.05;
};

struct DtVote {
  double dt = 0;
  std::string limiter;         // "cfl", "density", "growth", "dt_max", "output"
  std::int64_t particle = -1;  // particle id of the limiting particle (-1 if none)
};

// Pade(1,1) density update over dt (E40).
inline double pade_density(double rho, double rate, double dt) {
  const double eps = rate / rho * dt;
  return rho * (2.0 + eps) / (2.0 - eps);
}

void kick_drift_predict(ParticleStore& ps, double dt, const IntegratorOptions& opt);
// rho_end: the end-of-step density where the scheme gives it directly (E80: the kernel sum at
// x^{n+1}, owned order); empty: the Pade update of the continuity equation.
void correct(ParticleStore& ps, double dt, const IntegratorOptions& opt,
             std::span<const double> rho_end = {});
// h = h_factor (m/rho)^(1/3) on the owned particles, times F::smoothing_scale where the store has
// it (run.h_adapt, E116a).
void update_smoothing_length(ParticleStore& ps, double h_factor);
// E116b on the owned particles: F::smoothing_scale from F::moment_shape (the gradients' E115).
void update_smoothing_scale(ParticleStore& ps, const AdaptiveH& a);

// Time-step vote over owned particles; dt_prev <= 0 disables the growth limit. The CFL term takes
// h / smoothing_scale where the store has it (E116a).
DtVote vote_time_step(const ParticleStore& ps, const IntegratorOptions& opt, double dt_prev);

}  // namespace csph
