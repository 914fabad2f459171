#pragma once
// REFERENCES: shell-paper Sec. III B, Eqs. 5-15 and Table II (PBX-9404: two-phase JWL in P-T
// equilibrium, ignition and growth, Riemann parameters c and s of Eqs. 14-15);
// physics-notes.md sections 4 and 8; docs/explosive.md ("For the integration"); docs/equations.md
// E70-E79.
//
// The EOS model "jwl_two_phase": per particle, with lambda = reaction_progress (product mass
// fraction) and the warm-start volumes he_solid_volume / he_gas_volume of the last solve,
//   (p, T, v_s, v_g) = solve_equilibrium(lambda, v = 1/rho, E = e)                 (Eqs. 10-13,
//   E70) c^2 = lambda c_g^2 + (1 - lambda) c_s^2,  s = lambda s_g + (1 - lambda) s_s      (Eqs.
//   14-15, E71)
// c and s feed the Dukowicz solver and the signal speed. With riemann_c_thermo = 1 (the default)
// the sound speed is max(c of Eq. 14, isentropic mixture c) (E72): the paper's constant c_s is the
// sound speed of the uncompressed solid, and with it the impedance of shocked, unreacted explosive
// is 2-3 times too low (docs/verification.md, he_inert_shock).
// Ignition and growth (Eq. 5, E73) is advanced once per step by advance_reaction(), with eta of
// the solid phase and P of the last evaluation frozen over the step (ignition_growth.hpp).
// The reaction releases its energy through the EOS: e is unchanged when lambda grows, the
// products' energy constant e0_g = -rho_s0 Q does the rest (E74).
// Failures (no convergence, lambda outside [0, 1], non-finite state) throw RuntimeFailure with the
// particle's state (exit 2); no NaN is ever stored.
#include <cstdint>
#include <vector>

#include "csph/materials/eos.hpp"
#include "csph/materials/explosive/pbx9404.hpp"

namespace csph::eos {

struct JwlTwoPhaseOptions {
  explosive::Pbx9404 set{};      // JWL phases, Q, rate and Riemann parameters
  double tension_limit = 0.0;    // GPa: p_floor = -tension_limit (0: no tension)
  bool riemann_c_thermo = true;  // c = max(Eq. 14, isentropic) (E72); false: Eq. 14 alone
  double ig_tol = 1e-8;          // advance_lambda tolerance
};

// Everything one particle's state gives (pure; used by update() and the unit tests).
struct JwlTwoPhasePoint {
  EosResult r;
  explosive::EquilibriumState eq;
};

class JwlTwoPhaseEos final : public EosModel {
 public:
  explicit JwlTwoPhaseEos(const JwlTwoPhaseOptions& o);
  double reference_density() const override { return opt_.set.rho0; }
  // lambda = 0 (unreacted solid); used for initial conditions.
  EosResult eval(double rho, double e) const override { return point(0.0, rho, e, {}).r; }
  double energy_from_pressure(double rho, double p) const override;
  bool has_temperature() const override { return true; }
  std::vector<int> required_fields() const override;
  void update(ParticleStore& ps, std::size_t b, std::size_t e) const override;
  bool reactive() const override { return true; }
  void advance_reaction(ParticleStore& ps, std::size_t b, std::size_t e, double dt) const override;

  // The point-wise state at (lambda, rho, e) with a warm-start guess.
  JwlTwoPhasePoint point(double lambda, double rho, double e,
                         const explosive::EquilibriumGuess& g) const;
  const JwlTwoPhaseOptions& options() const { return opt_; }
  const explosive::TwoPhaseJwl& model() const { return model_; }

 private:
  JwlTwoPhaseOptions opt_;
  explosive::TwoPhaseJwl model_;
};

}  // namespace csph::eos
