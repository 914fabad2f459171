// REFERENCES: shell-paper Sec. III D (expanded HE gas and plexiglass removed below 1 GPa);
// docs/equations.md (E75, E91 removal of expanded material, E92 escape radius).
// Particles leave the simulation at a rebuild: expanded material of any material with a
// removal_pressure, and particles beyond run.escape_radius. Their mass, momentum and energy go
// to the removed ledger (summary.json conservation, log). Called in the step after the first
// half kick and drift: a particle is booked at its half-step state (v_1/2, e_1/2), the state its
// neighbours have exchanged with so far, less the O(dt^2) kinetic part of that half kick (E91).
#include <fmt/format.h>

#include "csph/simulation/simulation.hpp"

namespace csph {

void Simulation::remove_particles() {
  const std::size_t n = ps_.n_owned();
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t m = 0; m < materials_.size(); ++m) {
    const auto [b, e] = ranges_[m];
    if (e > b && materials_[m]->removes()) materials_[m]->mark_removable(ps_, b, e, keep);
  }
  std::int64_t escaped = 0;
  if (cfg_.run.escape_radius > 0) {  // E92, after E91: a particle both expanded and out is expanded
    const auto x = ps_[F::position];
    const double r2 = cfg_.run.escape_radius * cfg_.run.escape_radius;
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i] && norm2(x[i] - cfg_.run.escape_center) > r2) keep[i] = 0, ++escaped;
  }
  const auto mass = ps_[F::mass];
  const auto vh = ps_[F::velocity_half];
  const auto vp = ps_[F::velocity];  // predicted: v_1/2 + dt/2 a^n
  const auto u = ps_[F::energy_half];
  Totals gone;
  std::int64_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) continue;
    ++count;
    gone.mass += mass[i];
    gone.momentum += mass[i] * vh[i];
    // E91: the half step's kinetic energy less (dt/2)^2 |a^n|^2 / 2, which the kicks of the
    // compatible update (E45) return in the second half: then the ledger closes to round-off.
    gone.kinetic += 0.5 * mass[i] * (norm2(vh[i]) - norm2(vp[i] - vh[i]));
    gone.internal += mass[i] * u[i];
  }
  if (count > 0) {
    ps_.compact_owned(keep);
    removed_.count += count;
    removed_.escaped += escaped;
    removed_.removed.mass += gone.mass;
    removed_.removed.momentum += gone.momentum;
    removed_.removed.kinetic += gone.kinetic;
    removed_.removed.internal += gone.internal;
  }
  // The log line counts all ranks (every rank is here at the same rebuild).
  std::vector<double> all{static_cast<double>(count),
                          static_cast<double>(escaped),
                          gone.mass,
                          gone.kinetic + gone.internal,
                          static_cast<double>(removed_.count),
                          static_cast<double>(removed_.escaped)};
  if (comm_.is_mpi()) comm_.sum_in_place(all);
  if (all[0] == 0) return;
  log(fmt::format(
      "t = {:.6g} us, step {}: removed {} expanded and {} escaped particles (mass {:.6g} mg, "
      "energy {:.6g} J); {} removed so far ({} escaped)",
      t_, step_, all[0] - all[1], all[1], all[2], all[3], all[4], all[5]));
}

}  // namespace csph
