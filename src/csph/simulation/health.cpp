// REFERENCES: docs/architecture.md (summary.json health figures); docs/strength.md section 13;
// docs/equations.md E105-E106.
// Run-health figures beside conservation:
//   closest pair (E105): min over rebuilds and listed pairs (owned-owned and owned-ghost, so a
//     symmetry plane's mirror counts) of r_ij / s_ij, s_ij = ((m_i/rho_i)^(1/3) +
//     (m_j/rho_j)^(1/3))/2 the local spacing (the lattice spacing at the initial density);
//   lowest specific energy per material, sampled after every step;
//   boundary impulse (E106): J = sum over steps of dt/2 (F^n + F^{n+1}), F = sum_i m_i a_i over
//     owned particles. Pair terms between owned particles (and periodic images, whose mirrored
//     terms go to the source) cancel in F, so F is the force of the symmetry-plane ghosts and
//     J the momentum the walls delivered with the step's own trapezoidal kick.
//   time-step floor (E140): a vote below run.dt_min stops the run with the limiting particle.
#include <fmt/format.h>

#include <cmath>

#include "csph/simulation/simulation.hpp"

namespace csph {

void Simulation::sample_pair_health() {
  const std::size_t n = ps_.n_owned();
  const auto x = ps_[F::position];
  const auto m = ps_[F::mass];
  const auto rho = ps_[F::density];
  double best = min_pair_ratio_;
#pragma omp parallel for reduction(min : best) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double si = std::cbrt(m[i] / rho[i]);
    for (auto k = nl_.offsets[i]; k < nl_.offsets[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl_.index[static_cast<std::size_t>(k)]);
      const double s = 0.5 * (si + std::cbrt(m[j] / rho[j]));
      const double r = norm(x[j] - x[i]);
      if (r > 0 && s > 0) best = std::min(best, r / s);
    }
  }
  min_pair_ratio_ = best;
}

void Simulation::sample_energy_health() {
  const std::size_t n = ps_.n_owned();
  const auto e = ps_[F::specific_energy];
  const auto mat = ps_[F::material];
  min_energy_.resize(materials_.size(), 1e300);
  for (std::size_t i = 0; i < n; ++i) {
    double& me = min_energy_[static_cast<std::size_t>(mat[i])];
    me = std::min(me, e[i]);
  }
}

void Simulation::check_time_step() const {
  if (vote_.dt >= cfg_.run.dt_min) return;  // also false for NaN
  const std::string what =
      fmt::format("time step {:.6g} us below run.dt_min = {:.6g} us (limiter {}, E140)", vote_.dt,
                  cfg_.run.dt_min, vote_.limiter);
  const auto id = ps_[F::id];
  for (std::size_t i = 0; i < ps_.n_owned(); ++i)
    if (static_cast<std::int64_t>(id[i]) == vote_.particle) fail_particle(i, what);
  throw RuntimeFailure(fmt::format("{} at t = {:.6g} us, step {}", what, t_, step_));
}

Vec3 Simulation::boundary_force() const {
  const std::size_t n = ps_.n_owned();
  const auto a = ps_[F::acceleration];
  const auto m = ps_[F::mass];
  Vec3 f{};
  for (std::size_t i = 0; i < n; ++i) f += m[i] * a[i];
  return f;
}

}  // namespace csph
