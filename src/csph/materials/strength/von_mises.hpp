#pragma once
// REFERENCES: physics-notes.md section 3 (Jaumann rate, radial return); docs/strength.md (S1-S5,
// "von Mises").
// Elastic-perfectly-plastic solid: constant shear modulus G and yield stress Y,
//   S_trial = advance_deviatoric(S, grad v, G, dt),  S = radial_return(S_trial, Y).
// Pressure comes from the material's EOS and is not touched here.
#include <cmath>
#include <string>

#include "csph/materials/strength/hypoelastic.hpp"

namespace csph::strength {

struct VonMisesParams {
  double G = 1.0;  // shear modulus, GPa
  double Y = 0.0;  // yield stress (equivalent, uniaxial), GPa; 0: no strength
};

// Empty string if the parameters are physical, else a message naming the parameter.
inline std::string validate(const VonMisesParams& p) {
  if (!(std::isfinite(p.G) && p.G > 0)) return "von_mises: shear modulus G must be > 0";
  if (!(std::isfinite(p.Y) && p.Y >= 0)) return "von_mises: yield stress Y must be >= 0";
  return {};
}

struct VonMisesStep {
  double dep = 0;  // equivalent plastic strain increment
  double dw = 0;   // plastic work per unit mass, MJ/kg (informative, see plastic_work_per_mass)
  bool plastic = false;
};

// One step for one particle: S (deviatoric stress, GPa) is advanced in place by dt (us) with the
// velocity gradient L (1/us) and returned to the yield surface; rho (g/cm^3) is for dw only.
inline VonMisesStep von_mises_update(const VonMisesParams& p, const Tensor3& L, double dt,
                                     double rho, SymTensor3& S) {
  S = advance_deviatoric(S, L, p.G, dt);
  const ReturnResult r = radial_return(S, p.Y, p.G);
  return {r.dep, plastic_work_per_mass(p.Y, r.dep, rho), r.plastic};
}

}  // namespace csph::strength
