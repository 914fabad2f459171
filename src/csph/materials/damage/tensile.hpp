#pragma once
// REFERENCES: shell-paper Sec. IV D (lead tensile strength fixed at 1 GPa); physics-notes.md
// section 10 ("fixes the Pb tensile strength at 1 GPa"); docs/strength.md (T1-T2).
// General tensile failure (cavitation / spall) rule for any material:
//   T1 (onset)  a particle whose pressure p < -P_cav (mean stress sigma_m = -p > P_cav) is marked
//               failed in tension, permanently (the flag is never cleared);
//   T2 (after)  a failed particle carries no tension: whenever its EOS pressure p <= 0 it is
//               stress-free (p = 0, S = 0); when recompressed (p > 0) it carries p and its S
//               unchanged (closed cracks transmit compression and shear).
// The step that triggers failure already applies T2. The rule acts on the mean stress only: a
// tensile principal stress under net compression (p > 0, large S) is not suppressed.
// Pure function of values; the caller stores the flag and the returned p and S.
#include <cmath>
#include <string>

#include "csph/core/vec3.hpp"

namespace csph::damage {

struct TensileParams {
  double p_cav = 1.0;  // cavitation (spall) pressure magnitude, GPa, > 0; lead: 1 GPa (Sec. IV D)
};

// Empty string if physical, else a message naming the parameter.
inline std::string validate(const TensileParams& t) {
  if (!(std::isfinite(t.p_cav) && t.p_cav > 0)) return "tensile: p_cav must be > 0";
  return {};
}

struct TensileResult {
  double p = 0;               // pressure to use, GPa
  SymTensor3 S;               // deviatoric stress to use, GPa
  bool failed = false;        // failed in tension (after this step)
  bool newly_failed = false;  // failure happened in this step
};

// Applies T1 and T2 to one particle's pressure p and deviator S, given its flag `failed`.
inline TensileResult apply_tensile_failure(const TensileParams& t, bool failed, double p,
                                           const SymTensor3& S) {
  TensileResult r{p, S, failed, false};
  if (!failed && p < -t.p_cav) r.failed = r.newly_failed = true;
  if (r.failed && !(p > 0)) {
    r.p = 0.0;
    r.S = SymTensor3{};
  }
  return r;
}

}  // namespace csph::damage
