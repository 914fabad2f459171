// REFERENCES: docs/equations.md E95-E98; docs/explosive.md "Programmed burn and initiation".
// Programmed burn and the detonators' lit radius: lighting times at initialisation, with the deck
// errors they find; the programmed fraction once per step; the detonator records of summary.json.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "csph/core/require.hpp"
#include "csph/core/timer.hpp"
#include "csph/physics/lighting.hpp"
#include "csph/simulation/simulation.hpp"

namespace csph {

double Simulation::local_spacing(std::size_t i) const {
  const auto m = ps_[F::mass];
  const auto mat = ps_[F::material];
  return std::cbrt(m[i] / materials_[static_cast<std::size_t>(mat[i])]->rho0());
}

// E98: r = max(radius, k * spacing of the nearest explosive particle).
std::pair<double, std::size_t> Simulation::detonator_radius(const DetonatorSpec& d) const {
  const auto x = ps_[F::position];
  const auto mat = ps_[F::material];
  std::size_t nearest = ps_.n_owned();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps_.n_owned(); ++i) {
    if (!materials_[static_cast<std::size_t>(mat[i])]->reactive()) continue;
    const double r = norm(x[i] - d.position);
    if (r < best) best = r, nearest = i;
  }
  if (nearest == ps_.n_owned()) return {d.radius, nearest};
  return {std::max(d.radius, d.min_radius_spacings * local_spacing(nearest)), nearest};
}

void Simulation::init_lighting() {
  det_records_.assign(cfg_.detonators.size(), {});
  bool programmed = false;
  for (const auto& m : cfg_.materials) programmed = programmed || m.burn == "programmed";
  if (!programmed && cfg_.detonators.empty()) return;
  const auto x = ps_[F::position];
  const auto mat = ps_[F::material];
  std::vector<std::size_t> idx;
  std::vector<Vec3> xe;
  std::vector<double> se, de;
  for (std::size_t i = 0; i < ps_.n_owned(); ++i) {
    const auto m = static_cast<std::size_t>(mat[i]);
    if (!materials_[m]->reactive()) continue;
    idx.push_back(i);
    xe.push_back(x[i]);
    se.push_back(local_spacing(i));
    de.push_back(burn_speed_[m]);
  }
  if (idx.empty()) return;
  std::vector<LightSource> src;
  for (const auto& d : cfg_.detonators)
    src.push_back({d.position, detonator_radius(d).first, d.time});
  // Without a programmed explosive only the boosters need times: stop the sweep past them.
  LightingOptions opt;
  if (!programmed) {
    opt.t_max = 0;
    const double d_min = *std::min_element(de.begin(), de.end());
    for (const auto& d : cfg_.detonators)
      opt.t_max = std::max(opt.t_max, d.time + 2.0 * d.booster_radius / d_min);
  }
  const double w0 = wall_seconds();
  const LightingResult res = lighting_times(xe, se, de, src, opt);
  const double w1 = wall_seconds();

  // A detonator whose connected explosive is only what it lights itself cannot start a wave.
  for (std::size_t k = 0; k < src.size(); ++k)
    if (res.component[k] <= res.lit[k] && res.component[k] < idx.size())
      throw InputError(fmt::format(
          "{}: detonators.{}: the detonator at {} mm lights {} explosive particles, which are "
          "cut off from the rest of the explosive ({} explosive particles in all): no path "
          "through the explosive (edges of {} spacings) leaves them",
          cfg_.detonators[k].where.empty() ? cfg_.deck_path : cfg_.detonators[k].where, k,
          fmt::format("[{:.6g}, {:.6g}, {:.6g}]", src[k].position.x, src[k].position.y,
                      src[k].position.z),
          res.lit[k], idx.size(), LightingOptions{}.neighbour_spacings));
  if (!ps_.enabled(F::lighting_time)) return;

  // Programmed materials everywhere; ignition and growth within each detonator's booster sphere.
  auto tl = ps_[F::lighting_time];
  std::fill(tl.begin(), tl.end(), -1.0);
  double t_max = 0;
  std::size_t n_lit = 0;
  for (std::size_t a = 0; a < idx.size(); ++a) {
    const auto m = static_cast<std::size_t>(mat[idx[a]]);
    const int k = res.source[a];
    if (k < 0) continue;
    const auto& d = cfg_.detonators[static_cast<std::size_t>(k)];
    const double path = (res.t[a] - d.time) * de[a] + src[static_cast<std::size_t>(k)].radius;
    if (!programmed_[m]) {
      if (!(path <= d.booster_radius)) continue;
      if (path > src[static_cast<std::size_t>(k)].radius)  // beyond the lit sphere
        ++det_records_[static_cast<std::size_t>(k)].booster_particles;
    }
    tl[idx[a]] = res.t[a];
    t_max = std::max(t_max, res.t[a]);
    ++n_lit;
  }
  for (std::size_t m = 0; m < cfg_.materials.size(); ++m) {
    if (!programmed_[m]) continue;
    std::size_t total = 0, missed = 0, first = 0;
    for (std::size_t a = 0; a < idx.size(); ++a) {
      if (static_cast<std::size_t>(mat[idx[a]]) != m) continue;
      ++total;
      if (std::isinf(res.t[a]) && missed++ == 0) first = idx[a];
    }
    if (missed > 0)
      throw InputError(fmt::format(
          "{}: burn = \"programmed\": {} of its {} particles are reached by no detonator through "
          "the explosive ({}; the first at [{:.6g}, {:.6g}, {:.6g}] mm)",
          cfg_.materials[m].where, missed, total,
          cfg_.detonators.empty() ? "the deck has no [[detonators]]"
                                  : fmt::format("{} detonators", cfg_.detonators.size()),
          x[first].x, x[first].y, x[first].z));
  }
  for (std::size_t k = 0; k < src.size(); ++k)
    if (det_records_[k].booster_particles > 0)
      log(
          fmt::format("detonator {}: booster, programmed burn of {} ignition-and-growth particles "
                      "within a path of {:.6g} mm (E98)",
                      k, det_records_[k].booster_particles, cfg_.detonators[k].booster_radius));
  log(
      fmt::format("programmed burn: lighting times of {} of {} explosive particles (shortest "
                  "paths through the explosive, E95-E96), latest {:.6g} us; solved in {:.3g} s",
                  n_lit, idx.size(), t_max, w1 - w0));
}

// E97: lambda = max(lambda, F) where a lighting time is set (programmed-burn materials, boosters).
void Simulation::apply_programmed_burn(double t) {
  if (!ps_.enabled(F::lighting_time)) return;
  const auto tl = ps_[F::lighting_time];
  const auto mass = ps_[F::mass];
  const auto mat = ps_[F::material];
  auto lam = ps_[F::reaction_progress];
  for (std::size_t i = 0; i < ps_.n_owned(); ++i) {
    const auto m = static_cast<std::size_t>(mat[i]);
    if (lam[i] >= 1.0 || !(tl[i] >= 0.0) || !(burn_speed_[m] > 0.0)) continue;
    const double width = cfg_.materials[m].burn_width * std::cbrt(mass[i] / materials_[m]->rho0());
    const double f = programmed_fraction(t, tl[i], burn_speed_[m], width);
    if (f > lam[i]) lam[i] = f;
  }
}

std::string Simulation::detonator_state() const {
  std::string s;
  for (const auto& r : det_records_)
    s += fmt::format("{:.17g} {:.17g} {} {} {}\n", r.radius_used, r.spacing, r.particles,
                     r.fired ? 1 : 0, r.booster_particles);
  return s;
}

// One line per detonator of the deck: radius used, spacing, particles lit, fired (0/1) and the
// booster's particle count (absent before boosters existed: 0).
void Simulation::load_detonator_state(const std::string& s) {
  det_records_.assign(cfg_.detonators.size(), {});
  std::istringstream in(s);
  std::string line;
  for (std::size_t k = 0; k < det_records_.size(); ++k) {
    auto& r = det_records_[k];
    if (!std::getline(in, line))
      throw InputError(
          fmt::format("{} lines for the deck's {} detonators", k, det_records_.size()));
    std::istringstream l(line);
    int f = -1;
    bool ok = static_cast<bool>(l >> r.radius_used >> r.spacing >> r.particles >> f);
    if (ok && !(l >> std::ws).eof())
      ok = static_cast<bool>(l >> r.booster_particles) && (l >> std::ws).eof();
    if (!ok) throw InputError(fmt::format("detonator {}: '{}' is not 4 or 5 numbers", k, line));
    if (!std::isfinite(r.radius_used) || r.radius_used < 0 || !std::isfinite(r.spacing) ||
        r.spacing < 0 || r.particles < 0 || r.booster_particles < 0 || (f != 0 && f != 1))
      throw InputError(fmt::format("detonator {}: '{}' is out of range", k, line));
    r.fired = f == 1;
  }
  if (!(in >> std::ws).eof())
    throw InputError(fmt::format("more lines than the deck's {} detonators", det_records_.size()));
}

}  // namespace csph
