#pragma once
// REFERENCES: shell-paper Sec. III B, Table II (PBX-9404 parameters), Eq. 5 constants, Eqs. 14-16
// (Riemann parameters c_s = 2319 m/s, s_s = 1.447, c_g = c_CJ, s_g = (omega_g + 2)/2);
// physics-notes.md section 8 (Table II "c_CJ 6502 km/s" is m/s; C_k = rho_s0 c_v,k). Internal
// units (core/units.hpp): g/cm^3, GPa, MJ/kg, MJ/(kg K), km/s, 1/us.
#include "csph/materials/explosive/cj.hpp"
#include "csph/materials/explosive/ignition_growth.hpp"
#include "csph/materials/explosive/jwl.hpp"
#include "csph/materials/explosive/two_phase.hpp"

namespace csph::explosive {

struct Pbx9404 {
  // Table II.
  double rho0 = 1.842;  // solid reference density, g/cm^3 (1842 kg/m^3)
  double Q = 5.39;      // heat of reaction, MJ/kg
  JwlCoeffs solid{6969.0, -172.7, 7.8, 3.9, 0.8578, 1.360e-3};  // GPa, GPa, -, -, -, MJ/(kg K)
  JwlCoeffs gas{852.4, 18.02, 4.6, 1.3, 0.38, 0.571e-3};
  // Table II Chapman-Jouguet values (for checks; cj_state() computes them from the gas JWL).
  double p_cj = 36.78;  // GPa
  double d_cj = 8.78;   // km/s
  double c_cj = 6.502;  // km/s
  // Eq. 5 ignition and growth (defaults of IgnitionGrowthParams are the paper's).
  IgnitionGrowthParams rate{};
  // Eqs. 14-15 Riemann parameters as printed (Sec. III B after Eq. 16).
  UsUp riemann_solid{2.319, 1.447};             // c_s km/s, s_s
  UsUp riemann_gas{6.502, 0.5 * (0.38 + 2.0)};  // c_g = c_CJ, s_g = (omega_g + 2)/2 = 1.19

  JwlPhase solid_phase() const { return JwlPhase::solid(solid, rho0); }
  JwlPhase gas_phase() const { return JwlPhase::products(gas, rho0, Q); }
  TwoPhaseJwl two_phase() const { return {solid_phase(), gas_phase()}; }
};

}  // namespace csph::explosive
