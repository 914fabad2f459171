#pragma once
// REFERENCES: shell-paper Sec. III A ("T -> 0 when failed"); Johnson & Holmquist, AIP Conf. Proc.
// 309 (1994) (JH-2 polynomial EOS and bulking); physics-notes.md sections 7.2 and 7.4;
// docs/strength.md (J5, J6, J8, R1-R2); docs/equations.md (E60-E62).
//   P = K1 mu + K2 mu^2 + K3 mu^3 (mu > 0), K1 mu (mu <= 0), mu = rho/rho0 - 1            (E60)
//   p = max(P + dP_bulk, -T(D)),  T(D) = T_i - D (T_i - T_f),  p_floor = -T(D)            (E61)
//   c = c_B = sqrt((dP/dmu)/rho0);  s = Us-up fit of P(mu) over (0, p_fit_max], >= s_min  (E62)
// D (damage) and dP_bulk (bulking pressure) are history fields evolved by the B4C strength model;
// without it they stay 0 and this is the intact polynomial EOS with cutoff -T_i.
#include <algorithm>
#include <string>

#include "csph/materials/eos.hpp"
#include "csph/materials/strength/riemann_params.hpp"

namespace csph::eos {

struct B4cPolynomial {
  strength::JhParams jh;  // rho0, K1, K2, K3, intact.T = T_i, failed.T = T_f are used
  double s = 0.317;       // Us-up slope for the Dukowicz solver (E62)

  double pressure(double rho, double D, double dP) const {
    const double P = strength::eos_pressure(jh, strength::eos_mu(jh, rho)) + dP;
    return std::max(P, -strength::tensile_limit(jh, D));
  }
  EosResult eval_state(double rho, double D, double dP) const {
    return {pressure(rho, D, dP), strength::bulk_sound_speed(jh, rho), s, 0.0,
            -strength::tensile_limit(jh, D)};
  }
};

// JhParams from a material ParamSet: the EOS keys always, the strength keys where present
// (defaults otherwise). Names as in the validator's messages (docs/strength.md section 2).
strength::JhParams jh_params_from(const ParamSet& p);

// Registry constructor ("b4c_polynomial").
std::unique_ptr<EosModel> make_b4c_polynomial(const ParamSet& p);

// Cross-parameter checks of the B4C EOS keys; "" or "parameter 'K2' = ... why".
std::string validate_b4c_eos(const ParamSet& p);

}  // namespace csph::eos
