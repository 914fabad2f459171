#include "csph/integrate/integrator.hpp"

#include <cmath>
#include <limits>

namespace csph {

void update_smoothing_length(ParticleStore& ps, double h_factor) {
  const auto m = ps[F::mass];
  const auto rho = ps[F::density];
  auto h = ps[F::smoothing_length];
  const auto sc =  // E116a
      ps.enabled(F::smoothing_scale) ? ps[F::smoothing_scale] : std::span<const double>{};
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ps.n_owned(); ++i)
    h[i] = h_factor * (sc.empty() ? 1.0 : sc[i]) * std::cbrt(m[i] / rho[i]);
}

void update_smoothing_scale(ParticleStore& ps, const AdaptiveH& a) {
  auto sc = ps[F::smoothing_scale];
  const auto q = ps[F::moment_shape];
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ps.n_owned(); ++i) sc[i] = adapt_scale(sc[i], q[i], a);
}

void kick_drift_predict(ParticleStore& ps, double dt, const IntegratorOptions& opt) {
  auto x = ps[F::position];
  auto v = ps[F::velocity];
  auto rho = ps[F::density];
  auto e = ps[F::specific_energy];
  const auto a = ps[F::acceleration];
  const auto drho = ps[F::density_rate];
  const auto de = ps[F::energy_rate];
  auto vh = ps[F::velocity_half];
  auto rh = ps[F::density_half];
  auto eh = ps[F::energy_half];
  const double hdt = 0.5 * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    vh[i] = v[i] + hdt * a[i];
    rh[i] = pade_density(rho[i], drho[i], hdt);
    eh[i] = e[i] + hdt * de[i];
    x[i] += dt * vh[i];
    v[i] = vh[i] + hdt * a[i];
    rho[i] = pade_density(rh[i], drho[i], hdt);
    e[i] = eh[i] + hdt * de[i];
  }
  if (ps.enabled(F::deviatoric_stress)) {  // S like e (E52); the yield return is the model's
    auto S = ps[F::deviatoric_stress];
    auto Sh = ps[F::stress_half];
    const auto dS = ps[F::deviatoric_stress_rate];
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < ps.n_owned(); ++i) {
      Sh[i] = S[i] + hdt * dS[i];
      S[i] = Sh[i] + hdt * dS[i];
    }
  }
  update_smoothing_length(ps, opt.h_factor);
}

void correct(ParticleStore& ps, double dt, const IntegratorOptions& opt,
             std::span<const double> rho_end) {
  auto v = ps[F::velocity];
  auto rho = ps[F::density];
  auto e = ps[F::specific_energy];
  const auto a = ps[F::acceleration];
  const auto drho = ps[F::density_rate];
  auto de = ps[F::energy_rate];
  const auto vh = ps[F::velocity_half];
  const auto rh = ps[F::density_half];
  const auto eh = ps[F::energy_half];
  const double hdt = 0.5 * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    const Vec3 kick_n = v[i] - vh[i];  // dt/2 a^n (v is still the predicted velocity)
    const Vec3 kick_n1 = hdt * a[i];   // dt/2 a^{n+1}
    v[i] = vh[i] + kick_n1;
    rho[i] = rho_end.empty() ? pade_density(rh[i], drho[i], hdt) : rho_end[i];
    // Compatible energy (E45): the rates were evaluated at the predicted velocity; re-centred on
    // the velocities the kicks actually used, kinetic + internal energy is conserved exactly.
    const Vec3 dk = kick_n1 - kick_n;
    e[i] = eh[i] + hdt * de[i] - 0.5 * norm2(dk);
    de[i] -= dot(dk, a[i]);  // the rate re-expressed at v^{n+1}, for the next kick (E46)
  }
  if (ps.enabled(F::deviatoric_stress)) {
    auto S = ps[F::deviatoric_stress];
    const auto Sh = ps[F::stress_half];
    const auto dS = ps[F::deviatoric_stress_rate];
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < ps.n_owned(); ++i) S[i] = Sh[i] + hdt * dS[i];
  }
  update_smoothing_length(ps, opt.h_factor);
}

DtVote vote_time_step(const ParticleStore& ps, const IntegratorOptions& opt, double dt_prev) {
  const auto h = ps[F::smoothing_length];
  const auto vs = ps[F::signal_speed];
  const auto rho = ps[F::density];
  const auto drho = ps[F::density_rate];
  const auto id = ps[F::id];
  // E116a: the vote takes the unscaled h, so that a grown support does not lengthen the step.
  const auto sc =
      ps.enabled(F::smoothing_scale) ? ps[F::smoothing_scale] : std::span<const double>{};
  const double inf = std::numeric_limits<double>::infinity();
  double best_cfl = inf, best_rho = inf;
  std::size_t i_cfl = 0, i_rho = 0;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    if (vs[i] > 0) {
      const double t = opt.cfl * (sc.empty() ? h[i] : h[i] / sc[i]) / vs[i];
      if (t < best_cfl) best_cfl = t, i_cfl = i;
    }
    if (drho[i] != 0) {
      const double t = opt.density_change * rho[i] / std::abs(drho[i]);
      if (t < best_rho) best_rho = t, i_rho = i;
    }
  }
  DtVote v{opt.dt_max, "dt_max", -1};
  if (best_cfl < v.dt) v = {best_cfl, "cfl", id.empty() ? -1 : id[i_cfl]};
  if (best_rho < v.dt) v = {best_rho, "density", id.empty() ? -1 : id[i_rho]};
  if (dt_prev > 0 && opt.dt_growth * dt_prev < v.dt) v = {opt.dt_growth * dt_prev, "growth", -1};
  return v;
}

}  // namespace csph
