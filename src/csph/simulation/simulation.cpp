#include "csph/simulation/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "csph/io/checkpoint.hpp"
#include "csph/materials/eos/jwl_two_phase.hpp"
#include "csph/materials/explosive/cj.hpp"
#include "csph/physics/ghosts.hpp"
#include "csph/physics/gradients.hpp"
#include "csph/physics/summation.hpp"
#include "csph/physics/volume_consistency.hpp"
#include "csph/setup/fill.hpp"
#include "csph/simulation/packing_report.hpp"

namespace csph {

// Beyond these a state is a runaway, whatever the problem: 10^6 km/s is three times the speed of
// light, 10^9 mm a kilometre (the cell grid of the next rebuild could not be allocated).
constexpr double kMaxSpeed2 = 1e12;   // (km/s)^2
constexpr double kMaxRadius2 = 1e18;  // mm^2

Simulation::Simulation(SimulationConfig cfg, par::Comm comm) : cfg_(std::move(cfg)), comm_(comm) {
  pair_opt_.kernel = kernels::kind_of(cfg_.run.kernel);
  pair_opt_.solver = cfg_.run.riemann == "acoustic" ? contact::SolverKind::acoustic
                                                    : contact::SolverKind::dukowicz;
  pair_opt_.reconstruct = cfg_.run.reconstruction == "muscl";
  pair_opt_.correct = cfg_.run.kernel_correction;
  pair_opt_.mean_continuity = cfg_.run.continuity == "mean";
  pair_opt_.own_continuity_gradient = cfg_.run.continuity_gradient == "own";
  summation_density_ = cfg_.run.continuity == "summation";  // E80
  int_opt_ = {cfg_.run.cfl, cfg_.run.h_factor, cfg_.run.dt_max, cfg_.run.dt_growth,
              cfg_.run.density_change};
  ph_nb_ = timer_.phase("neighbours");
  ph_int_ = timer_.phase("integrate");
  ph_mat_ = timer_.phase("materials");
  ph_halo_ = timer_.phase("halo");
  ph_grad_ = timer_.phase("gradients");
  ph_pair_ = timer_.phase("pair loop");
  if (comm_.is_mpi()) ph_mpi_ = timer_.phase("communication");
  build_materials();
}

void Simulation::build_materials() {
  materials_.clear();
  pair_opt_.shear_modulus.clear();
  has_strength_ = false;
  for (const auto& m : cfg_.materials) {
    materials_.push_back(std::make_unique<Material>(m.def));
    for (int f : materials_.back()->required_fields()) ps_.enable(f);
    pair_opt_.shear_modulus.push_back(materials_.back()->shear_modulus());
    has_strength_ = has_strength_ || materials_.back()->strength() != nullptr;
    has_reactive_ = has_reactive_ || materials_.back()->reactive();
    has_removal_ = has_removal_ || materials_.back()->removes();
  }
  has_removal_ = has_removal_ || cfg_.run.escape_radius > 0;
  if (cfg_.run.volume_consistency > 0) {  // E113
    ps_.enable(F::volume_reference.index);
    ps_.enable(F::support_measure.index);
  }
  if (cfg_.run.h_adapt == "shape") {  // E115-E116
    ps_.enable(F::smoothing_scale.index);
    ps_.enable(F::moment_shape.index);
  }
  if (has_reactive_) ph_he_ = timer_.phase("reaction");
  burn_speed_.assign(materials_.size(), 0.0);
  programmed_.assign(materials_.size(), 0);
  for (std::size_t m = 0; m < materials_.size(); ++m) {
    const auto* he = dynamic_cast<const eos::JwlTwoPhaseEos*>(&materials_[m]->eos());
    if (he) burn_speed_[m] = explosive::cj_state(he->model().gas).d;  // D_CJ of E95
    programmed_[m] = he && cfg_.materials[m].burn == "programmed";
    bool booster = false;
    for (const auto& d : cfg_.detonators) booster = booster || d.booster_radius > 0.0;
    if (programmed_[m] || (he && booster)) ps_.enable(F::lighting_time.index);
    if (he) ps_.enable(F::reaction_time.index);
  }
}

void Simulation::initialize() {
  std::vector<int> body_mat;
  for (const auto& b : cfg_.bodies) body_mat.push_back(cfg_.material_id(b.material));
  model_ = build_model(cfg_.bodies, cfg_.boundaries, model_options(cfg_));
  fill_bodies(cfg_.bodies, model_.points, model_.particle_volume, body_mat, materials_,
              cfg_.run.h_factor, ps_);
  model_.points.clear();
  model_.points.shrink_to_fit();
  for (const auto& l : packing_report(cfg_, model_)) pending_log_.push_back(l);
  for (const auto& src : cfg_.energy_sources) deposit_energy(src, ps_);
  init_lighting();  // E95-E96; deck errors (unreached, cut off) before the run
  if (ps_.enabled(F::reaction_time)) std::ranges::fill(ps_[F::reaction_time], -1.0);
  if (ps_.enabled(F::smoothing_scale)) std::ranges::fill(ps_[F::smoothing_scale], 1.0);  // E116
  fire_detonators(-1.0, 0.0);  // detonators at t = 0
  apply_programmed_burn(0.0);
  record_reaction_times(0.0);
  if (comm_.is_mpi()) {  // every rank built the full model; each keeps its part (parallel.md)
    init_probes();
    distribute();
  }
  // Run-wide running figures hold each rank's own part, summed where a file takes them
  // (run_wide.hpp, docs/parallel.md).
  particles_initial_ = ps_.n_owned();
  t_ = 0;
  step_ = 0;
  force_rebuild_ = true;
  rebuild();
  evaluate_rates();
  agreed([&] { check_state(); });
  sample_energy_health();
  vote_ = vote_time_step(ps_, int_opt_, -1);
  global_vote();
  dt_ = cfg_.run.dt_initial > 0 ? std::min(cfg_.run.dt_initial, vote_.dt) : vote_.dt;
  dt_vote_prev_ = dt_;
  initial_ = compute_totals(ps_);
  if (!comm_.is_mpi()) init_probes();
}

// Tracer probes from the deck: each follows the particle nearest its position now.
void Simulation::init_probes() {
  std::vector<ProbeDef> defs;
  for (const auto& p : cfg_.probes) {
    ProbeDef d;
    d.name = p.name, d.position = p.position, d.every = p.every, d.where = p.where;
    for (const auto& f : p.fields) d.fields.push_back(find_field(f));
    if (p.kind == "interface")
      d.interface = true, d.material = cfg_.material_id(p.material), d.normal = p.normal,
      d.radius = p.radius;
    defs.push_back(std::move(d));
  }
  probes_.init(std::move(defs), ps_);
}

// --- the step --------------------------------------------------------------------------------

void Simulation::step() {
  const Vec3 f_old = boundary_force();  // E106, with the a^n of the first half kick
  {
    PhaseTimer::Scope s(timer_, ph_int_);
    kick_drift_predict(ps_, dt_, int_opt_);
  }
  // After the drift: the list must cover the positions the pair loop sees.
  bool rebuild_now = needs_rebuild();
  if (comm_.is_mpi()) {
    PhaseTimer::Scope s(timer_, ph_mpi_);
    rebuild_now = comm_.any(rebuild_now);
  }
  if (rebuild_now) {
    PhaseTimer::Scope s(timer_, ph_nb_);
    if (has_removal_) remove_particles();  // expanded and escaped, booked at the half step
    rebuild(true);
  }
  evaluate_rates();  // phases: materials, (gradients), halo, pair loop
  wall_impulse_ += (0.5 * dt_) * (f_old + boundary_force());
  agreed([&] {
    {
      PhaseTimer::Scope s(timer_, ph_int_);
      // E80: rho^{n+1} is the kernel sum at x^{n+1}, from this step's evaluation.
      correct(ps_, dt_, int_opt_,
              summation_density_ ? std::span<const double>(rho_sum_) : std::span<const double>{});
    }
    if (has_strength_) {  // end-of-step yield return with history (E53)
      PhaseTimer::Scope s(timer_, ph_mat_);
      for (std::size_t m = 0; m < materials_.size(); ++m)
        if (ranges_[m].second > ranges_[m].first)
          materials_[m]->correct_state(ps_, ranges_[m].first, ranges_[m].second, dt_);
    }
  });
  if (ps_.enabled(F::smoothing_scale)) {  // E116b: s from the shape of this step's moment (E115)
    PhaseTimer::Scope s(timer_, ph_int_);
    update_smoothing_scale(ps_, cfg_.run.adapt);
  }
  if (cfg_.run.volume_consistency > 0) {  // E113: rho^{n+1} relaxed to the arrangement at x^{n+1}
    PhaseTimer::Scope s(timer_, ph_grad_);
    volume_consistency();
  }
  if (has_reactive_) {
    PhaseTimer::Scope s(timer_, ph_he_);
    advance_reactions(t_, dt_);  // Eq. 5 over the step, then detonators due in (t, t + dt]
  }
  t_ += dt_;
  ++step_;
  agreed([&] { check_state(); });
  sample_energy_health();
  // The growth limit compares with the previous vote, not with a step shortened to hit an
  // output time.
  vote_ = vote_time_step(ps_, int_opt_, dt_vote_prev_);
  global_vote();
  dt_ = vote_.dt;
  dt_vote_prev_ = dt_;
}

void Simulation::evaluate_rates() {
  if (summation_density_) {  // E80: density by kernel summation at the current positions
    PhaseTimer::Scope s(timer_, ph_grad_);
    apply_halo({F::position.index, F::smoothing_length.index});
    compute_summation_density(ps_, nl_, pair_opt_.kernel, rho_sum_);
    auto rho = ps_[F::density];
    for (std::size_t i = 0; i < ps_.n_owned(); ++i) rho[i] = rho_sum_[i];
  }
  agreed([&] {
    PhaseTimer::Scope s(timer_, ph_mat_);
    update_materials();
  });
  apply_halo();  // phases halo (and communication)
  if (pair_opt_.reconstruct || pair_opt_.correct || has_strength_) {
    agreed([&] {
      {
        PhaseTimer::Scope s(timer_, ph_grad_);
        compute_gradients(ps_, nl_, pair_opt_.kernel, pair_ws_, {image_source_, image_band_});
      }
      if (has_strength_) {  // dS/dt at the predicted state (E50)
        PhaseTimer::Scope s(timer_, ph_mat_);
        for (std::size_t m = 0; m < materials_.size(); ++m)
          if (ranges_[m].second > ranges_[m].first)
            materials_[m]->update_rates(ps_, ranges_[m].first, ranges_[m].second);
      }
    });
    apply_halo({F::pressure_gradient.index, F::strain_rate.index, F::kernel_correction.index,
                F::spin.index});
  }
  agreed([&] {
    PhaseTimer::Scope s(timer_, ph_pair_);
    pairs_total_ += compute_pair_rates(ps_, nl_, pair_opt_, pair_ws_, {image_source_, image_band_})
                        .interacting_pairs;
  });
}

// ----------------------------------------------------------------------------------------------

void Simulation::update_materials() {
  for (std::size_t m = 0; m < materials_.size(); ++m) {
    const auto [b, e] = ranges_[m];
    if (e > b) materials_[m]->update(ps_, b, e);
  }
}

// E113 on the owned particles of the materials without a strength model.
void Simulation::volume_consistency() {
  apply_halo(
      {F::position.index, F::smoothing_length.index, F::density.index, F::smoothing_scale.index});
  compute_kernel_sums(ps_, nl_, pair_opt_.kernel, vc_sum_);
  apply_halo({F::support_measure.index});
  mark_full_support(ps_, nl_, vc_full_);
  for (std::size_t m = 0; m < materials_.size(); ++m)
    if (materials_[m]->strength() != nullptr)
      std::fill(vc_full_.begin() + static_cast<std::ptrdiff_t>(ranges_[m].first),
                vc_full_.begin() + static_cast<std::ptrdiff_t>(ranges_[m].second), 0);
  relax_volume_consistency(ps_, vc_sum_, vc_full_, dt_, cfg_.run.volume_consistency);
  update_smoothing_length(ps_, int_opt_.h_factor);
}

bool Simulation::needs_rebuild() const {
  if (force_rebuild_) return true;
  const auto x = ps_[F::position];
  const auto h = ps_[F::smoothing_length];
  const auto xb = ps_[F::position_build];
  const auto hb = ps_[F::smoothing_length_build];
  const double skin = cfg_.run.neighbor_skin;
  int bad = 0;
#pragma omp parallel for reduction(| : bad) schedule(static)
  for (std::size_t i = 0; i < ps_.n_owned(); ++i)
    bad |= (norm(x[i] - xb[i]) + std::max(0.0, h[i] - hb[i]) > skin * hb[i]) ? 1 : 0;
  return bad != 0;
}

void Simulation::rebuild(bool in_step) {
  ++rebuilds_;
  force_rebuild_ = false;
  ps_.resize_ghosts(0);
  // A particle that crossed a symmetry plane comes back with its normal velocity reversed: that
  // momentum is the wall's too (E106). Within a step the end-of-step velocity is built on the
  // half-step velocity (E40), so its change is the one that counts.
  const auto momentum_of = [&](FieldRef<Vec3> f) {
    const auto v = ps_[f];
    const auto m = ps_[F::mass];
    Vec3 p{};
    for (std::size_t i = 0; i < ps_.n_owned(); ++i) p += m[i] * v[i];
    return p;
  };
  const FieldRef<Vec3> vf = in_step ? F::velocity_half : F::velocity;
  const Vec3 p_before = momentum_of(vf);
  wrap_into_domain(cfg_.boundaries, ps_);
  wall_impulse_ += momentum_of(vf) - p_before;
  balance_and_migrate();  // MPI only: rebalance, particles to their owners
  const std::size_t n = ps_.n_owned();
  // Sort owned particles by (material, cell): material ranges are contiguous, neighbours close.
  agreed([&] {
    const auto x = ps_[F::position];
    const auto h = ps_[F::smoothing_length];
    const auto mat = ps_[F::material];
    Vec3 lo = n ? x[0] : Vec3{};
    for (std::size_t i = 0; i < n; ++i) {
      // Drifted this step, not yet checked: a runaway must stop here, before the cell grid.
      if (!(norm2(x[i]) < kMaxRadius2)) fail_particle(i, "position out of range");
      lo = {std::min(lo.x, x[i].x), std::min(lo.y, x[i].y), std::min(lo.z, x[i].z)};
    }
    // The list's grid radius (h_max unless a few h are outliers), so that one expanding particle
    // does not coarsen the sort of all.
    const double hg = grid_radius(h.subspan(0, n));
    const double cell = std::max(2.0 * (1.0 + cfg_.run.neighbor_skin) * hg, 1e-300);
    std::vector<std::uint64_t> key(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) key[i] = cell_key(x[i], lo, cell);
    std::vector<std::int32_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::stable_sort(perm.begin(), perm.end(), [&](std::int32_t a, std::int32_t b) {
      return mat[a] != mat[b] ? mat[a] < mat[b] : key[a] < key[b];
    });
    ps_.permute_owned(perm);
  });
  build_list();
  sample_pair_health();  // E105
  auto xb = ps_[F::position_build];
  auto hb = ps_[F::smoothing_length_build];
  const auto x = ps_[F::position];
  const auto hh = ps_[F::smoothing_length];
  for (std::size_t i = 0; i < n; ++i) xb[i] = x[i], hb[i] = hh[i];
}

// The contiguous owned range of each material (particles are sorted by material at a rebuild;
// compaction and checkpoints keep that order).
void Simulation::find_ranges() {
  const std::size_t n = ps_.n_owned();
  ranges_.assign(materials_.size(), {0, 0});
  const auto mat = ps_[F::material];
  for (std::size_t i = 0, j = 0; i < n; i = j) {
    while (j < n && mat[j] == mat[i]) ++j;
    ranges_[static_cast<std::size_t>(mat[i])] = {i, j};
  }
}

// Material ranges, ghosts and the neighbour list for the owned particles in their present order.
void Simulation::build_list() {
  const std::size_t n = ps_.n_owned();
  find_ranges();
  // Ghosts for boundaries, then the neighbour list over owned + ghosts.
  const auto h = ps_[F::smoothing_length];
  double hmax = 0;
  for (std::size_t i = 0; i < n; ++i) hmax = std::max(hmax, h[i]);
  if (comm_.is_mpi()) hmax = comm_.max(hmax);  // the same margin as one rank would take
  const double margin = 2.0 * (1.0 + cfg_.run.neighbor_skin) * hmax;
  std::vector<Vec3> xo(ps_[F::position].begin(), ps_[F::position].begin() + static_cast<long>(n));
  build_boundary_ghosts(cfg_.boundaries, xo, margin, halo_);
  image_source_ = periodic_image_sources(halo_);  // periodic pairs once (performance.md 8)
  build_remote_halo();  // MPI ghosts after the boundary ghosts; never pairs-once (-1)
  image_source_.resize(halo_.size() + remote_.size(), -1);
  apply_halo();
  const auto hh = ps_[F::smoothing_length];
  std::vector<double> radius(ps_.size());
  for (std::size_t i = 0; i < ps_.size(); ++i) radius[i] = (1.0 + cfg_.run.neighbor_skin) * hh[i];
  build_neighbor_list(ps_[F::position], radius, n, nl_);
  image_band_ = list_band(nl_, n);  // periodic pairs once only within it (thread_range.hpp)
}

// After a restart: the list of the last rebuild, rebuilt from the stored build positions and
// smoothing lengths (the particles are in the order of that rebuild), so that the continuation
// sees the same ghosts and pairs as the uninterrupted run and needs no forced rebuild. Returns
// false (nothing done) if the checkpoint held no build state (h_build = 0).
bool Simulation::restore_list() {
  const std::size_t n = ps_.n_owned();
  auto x = ps_[F::position];
  auto h = ps_[F::smoothing_length];
  auto xb = ps_[F::position_build];
  auto hb = ps_[F::smoothing_length_build];
  for (std::size_t i = 0; i < n; ++i)
    if (!(hb[i] > 0)) return false;
  for (std::size_t i = 0; i < n; ++i) std::swap(x[i], xb[i]), std::swap(h[i], hb[i]);
  ps_.resize_ghosts(0);
  build_list();
  x = ps_[F::position];  // the store may have grown by the ghosts
  h = ps_[F::smoothing_length];
  xb = ps_[F::position_build];
  hb = ps_[F::smoothing_length_build];
  for (std::size_t i = 0; i < n; ++i) std::swap(x[i], xb[i]), std::swap(h[i], hb[i]);
  return true;
}

void Simulation::check_state() const {
  const auto x = ps_[F::position];
  const auto v = ps_[F::velocity];
  const auto rho = ps_[F::density];
  const auto e = ps_[F::specific_energy];
  const auto p = ps_[F::pressure];
  const auto mat = ps_[F::material];
  const auto mass = ps_[F::mass];
  // Where the EOS needs e >= 0 (an ideal gas), a negative energy beyond round-off (relative to the
  // specific kinetic energy and c^2: a cold gas in motion rounds to -1e-24) is a failure.
  const auto c = ps_[F::sound_speed];
  std::vector<char> e_nonneg(materials_.size());
  for (std::size_t k = 0; k < materials_.size(); ++k)
    e_nonneg[k] = materials_[k]->eos().energy_nonnegative() ? 1 : 0;
  std::size_t bad = ps_.n_owned();
#pragma omp parallel for reduction(min : bad) schedule(static)
  for (std::size_t i = 0; i < ps_.n_owned(); ++i) {
    const bool ok = mass[i] > 0 && std::isfinite(mass[i]) && rho[i] > 0 && std::isfinite(rho[i]) &&
                    std::isfinite(e[i]) && std::isfinite(p[i]) && norm2(v[i]) < kMaxSpeed2 &&
                    norm2(x[i]) < kMaxRadius2 &&
                    !(e_nonneg[static_cast<std::size_t>(mat[i])] &&
                      e[i] < -1e-12 * (0.5 * norm2(v[i]) + c[i] * c[i]));
    if (!ok) bad = std::min(bad, i);
  }
  if (bad < ps_.n_owned()) fail_particle(bad, "non-physical state");
}

void Simulation::fail_particle(std::size_t i, const std::string& what) const {
  const auto x = ps_[F::position];
  const auto v = ps_[F::velocity];
  const auto rho = ps_[F::density];
  const auto e = ps_[F::specific_energy];
  const auto p = ps_[F::pressure];
  const int m = ps_[F::material][i];
  throw RuntimeFailure(fmt::format(
      "{} at t = {:.6g} us, step {}: particle id {} (material '{}') at "
      "[{:.6g}, {:.6g}, {:.6g}] mm: density {:.6g} g/cm^3, specific energy {:.6g} MJ/kg, "
      "pressure {:.6g} GPa, velocity [{:.6g}, {:.6g}, {:.6g}] km/s",
      what, t_, step_, ps_[F::id][i], cfg_.materials[static_cast<std::size_t>(m)].def.name, x[i].x,
      x[i].y, x[i].z, rho[i], e[i], p[i], v[i].x, v[i].y, v[i].z));
}

}  // namespace csph
