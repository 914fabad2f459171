// Explosives in the step: ignition and growth once per step (its own timed phase "reaction") and
// detonators (docs/explosive.md, docs/equations.md E73-E76). Removal of reacted gas: removal.cpp.
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "csph/simulation/simulation.hpp"

namespace csph {

void Simulation::advance_reactions(double t_old, double dt) {
  agreed([&] {
    for (std::size_t m = 0; m < materials_.size(); ++m) {
      const auto [b, e] = ranges_[m];
      if (e > b && materials_[m]->reactive()) materials_[m]->eos().advance_reaction(ps_, b, e, dt);
    }
    apply_programmed_burn(t_old + dt);  // E97: lambda = max(programmed, Eq. 5)
  });
  fire_detonators(t_old, t_old + dt);
  record_reaction_times(t_old + dt);
}

// The arrival of the reaction at each explosive particle, to the step: csph analyze reads it
// (the detonation arrival against polar angle) instead of interpolating between snapshots.
void Simulation::record_reaction_times(double t) {
  if (!ps_.enabled(F::reaction_time)) return;
  const auto lam = ps_[F::reaction_progress];
  auto rt = ps_[F::reaction_time];
  for (std::size_t i = 0; i < ps_.n_owned(); ++i)
    if (rt[i] < 0 && lam[i] >= 0.5) rt[i] = t;
}

// E76: lambda = 1 at the particles' current (rho, e); the EOS then gives the products' state.
// E98: the lit radius is at least min_radius_spacings local spacings.
void Simulation::fire_detonators(double t_lo, double t_hi) {
  if (cfg_.detonators.empty()) return;
  if (det_records_.size() != cfg_.detonators.size())
    det_records_.assign(cfg_.detonators.size(), {});
  const auto x = ps_[F::position];
  const auto mat = ps_[F::material];
  for (std::size_t k = 0; k < cfg_.detonators.size(); ++k) {
    const DetonatorSpec& d = cfg_.detonators[k];
    if (!(d.time > t_lo && d.time <= t_hi)) continue;
    auto [radius, nearest] = detonator_radius(d);
    // Distributed (after start-up): the nearest explosive particle over all ranks decides the
    // lit radius, and the point detonator lights it on its rank only.
    int near_rank = comm_.rank();
    double dx_near = nearest < ps_.n_owned() ? local_spacing(nearest) : 0.0;
    if (comm_.is_mpi() && decomp_) {
      const double mine = nearest < ps_.n_owned() ? norm(x[nearest] - d.position) : 1e300;
      near_rank = comm_.argmin(mine).second;
      dx_near = comm_.sum(comm_.rank() == near_rank ? dx_near : 0.0);
      const bool any = comm_.any(nearest < ps_.n_owned());
      radius = any ? std::max(d.radius, d.min_radius_spacings * dx_near) : d.radius;
      if (comm_.rank() != near_rank) nearest = ps_.n_owned();
    }
    auto lam = ps_[F::reaction_progress];
    std::int64_t n = 0;
    for (std::size_t i = 0; i < ps_.n_owned(); ++i) {
      if (!materials_[static_cast<std::size_t>(mat[i])]->reactive()) continue;
      if (norm(x[i] - d.position) <= radius) {
        lam[i] = 1.0;
        ++n;
      }
    }
    if (comm_.is_mpi() && decomp_) n = comm_.sum(n);
    if (n == 0 && nearest < ps_.n_owned()) {  // point detonator: the nearest explosive particle
      lam[nearest] = 1.0;
      n = 1;
    }
    if (comm_.is_mpi() && decomp_) n = std::max<std::int64_t>(n, comm_.any(n > 0) ? 1 : 0);
    const double dx = dx_near;
    DetonatorRecord& rec = det_records_[k];
    rec.radius_used = radius, rec.spacing = dx, rec.particles = n, rec.fired = true;
    log(fmt::format(
        "detonator {} at [{:.6g}, {:.6g}, {:.6g}] mm fired at t = {:.6g} us: lit radius {:.6g} mm "
        "(deck radius {:.6g} mm, at least {:.6g} spacings of {:.6g} mm{}), {} particles set to "
        "products",
        k, d.position.x, d.position.y, d.position.z, d.time, radius, d.radius,
        d.min_radius_spacings, dx, radius > d.radius ? ": more than the deck radius" : "", n));
  }
}

}  // namespace csph
