#include "csph/analysis/conservation.hpp"

namespace csph {

Totals compute_totals(const ParticleStore& ps) {
  const auto m = ps[F::mass];
  const auto v = ps[F::velocity];
  const auto e = ps[F::specific_energy];
  Totals t;
  // Serial, fixed order: the totals are compared bitwise between restarts.
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    t.mass += m[i];
    t.momentum += m[i] * v[i];
    t.kinetic += 0.5 * m[i] * norm2(v[i]);
    t.internal += m[i] * e[i];
  }
  return t;
}

}  // namespace csph
