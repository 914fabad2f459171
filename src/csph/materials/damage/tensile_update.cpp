// REFERENCES: shell-paper Sec. IV D (lead tensile strength 1 GPa); docs/strength.md (T1-T2);
// docs/equations.md (E63). The per-range loop of the tensile-failure rule of damage/tensile.hpp.
#include "csph/materials/damage/tensile.hpp"
#include "csph/materials/material.hpp"

namespace csph {

void apply_tensile_failure_range(double p_cav, ParticleStore& ps, std::size_t b, std::size_t e) {
  auto p = ps[F::pressure];
  auto pf = ps[F::pressure_floor];
  auto failed = ps[F::tensile_failed];
  const bool with_s = ps.enabled(F::deviatoric_stress);
  std::span<SymTensor3> S = with_s ? ps[F::deviatoric_stress] : std::span<SymTensor3>{};
  const damage::TensileParams tp{p_cav};
#pragma omp parallel for schedule(static)
  for (std::size_t i = b; i < e; ++i) {
    const damage::TensileResult r =
        damage::apply_tensile_failure(tp, failed[i] != 0, p[i], with_s ? S[i] : SymTensor3{});
    failed[i] = r.failed ? 1 : 0;
    p[i] = r.p;
    if (with_s) S[i] = r.S;
    // Contact floor (E33): an intact particle carries at most p_cav of tension, a failed none.
    pf[i] = r.failed ? std::max(pf[i], 0.0) : std::max(pf[i], -p_cav);
  }
}

}  // namespace csph
