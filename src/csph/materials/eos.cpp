#include "csph/materials/eos.hpp"

namespace csph {

void EosModel::update(ParticleStore& ps, std::size_t b, std::size_t e) const {
  auto rho = ps[F::density];
  auto u = ps[F::specific_energy];
  auto p = ps[F::pressure];
  auto c = ps[F::sound_speed];
  auto s = ps[F::hugoniot_slope];
  auto pf = ps[F::pressure_floor];
  const bool with_t = has_temperature() && ps.enabled(F::temperature);
  std::span<double> T = with_t ? ps[F::temperature] : std::span<double>{};
#pragma omp parallel for schedule(static)
  for (std::size_t i = b; i < e; ++i) {
    const EosResult r = eval(rho[i], u[i]);
    p[i] = r.p;
    c[i] = r.c;
    s[i] = r.s;
    pf[i] = r.p_floor;
    if (with_t) T[i] = r.T;
  }
}

}  // namespace csph
