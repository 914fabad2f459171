// Simulation::run: the loop over steps with output, checkpoints, progress and signals.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>

#include "csph/core/interrupt.hpp"
#include "csph/parallel/comm.hpp"
#include "csph/simulation/packing_report.hpp"
#include "csph/simulation/run_wide.hpp"
#include "csph/simulation/simulation.hpp"
#include "csph/version.hpp"

namespace fs = std::filesystem;

namespace csph {

namespace {
std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  // lround of more than 2^63 s gave -9223372036854775808 s (dt = 1e-30).
  if (s >= 1e7) return fmt::format("{:.3g} h", s / 3600);
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

std::size_t peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<std::size_t>(ru.ru_maxrss) * 1024;
}

// The first multiple of `every` later than t + eps. Output times are multiples of their
// interval, not a running sum: no drift, and an interval far below eps cannot stall the loop.
double next_multiple(double t, double every, double eps) {
  const double n = (std::floor((t + eps) / every) + 1.0) * every;
  if (n > t + eps) return n;
  const double n2 = n + every;
  return n2 > t + eps ? n2 : std::nextafter(t + eps, std::numeric_limits<double>::infinity());
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::completed:
      return "completed";
    case RunStatus::interrupted:
      return "interrupted";
    case RunStatus::failed:
      return "failed";
  }
  return "failed";
}
}  // namespace

RunStatus Simulation::run(const std::string& out_dir) {
  const bool restarting = step_ > 0 || t_ > 0;
  open_run_dir(out_dir, restarting);
  const InterruptGuard signals;
  const auto& o = cfg_.output;
  const double t_end = cfg_.run.t_end;
  const double eps_t = 1e-12 * std::max(1.0, t_end);
  const double t_start = t_;
  const par::Comm& comm = par::Comm::world();
  // Every rank samples the probes collectively (their state stays the same everywhere; values
  // come from the rank that owns each probe's particle); the root's rows go to probes.csv.
  std::ostream discard(nullptr);
  std::ostream& probe_rows = probes_csv_.is_open() ? probes_csv_ : discard;
  wall_start_ = wall_seconds();
  double last_progress = wall_start_, last_ckpt_wall = wall_start_;
  const bool tty = comm.root() && isatty(2);
  RunStatus status = RunStatus::completed;
  std::string message;
  auto checkpoint = [&]() {
    const int ph = timer_.phase("output");
    PhaseTimer::Scope s(timer_, ph);
    const std::string p =
        (fs::path(out_dir_) / "checkpoints" / fmt::format("ckpt_{:06}.h5", step_)).string();
    write_checkpoint_file(p);
    log(fmt::format("checkpoint {} at t = {:.6g} us (step {})", p, t_, step_));
    last_ckpt_wall = wall_seconds();
  };
  try {
    if (!restarting) {
      next_every_ = o.snapshot_every > 0 ? next_multiple(0.0, o.snapshot_every, eps_t) : 0.0;
      next_ckpt_time_ =
          o.checkpoint_every > 0 ? next_multiple(0.0, o.checkpoint_every, eps_t) : 0.0;
      while (next_time_index_ < o.snapshot_times.size() &&
             o.snapshot_times[next_time_index_] <= eps_t)
        ++next_time_index_;
      write_snapshot_now();  // initial state
      if (!probes_.empty()) probes_.sample(t_, ps_, probe_rows, true, comm_);
    }
    while (t_ < t_end - eps_t) {
      // max_steps counts from the start of the run, not of this process, so that a restarted
      // run stops where the uninterrupted one does; the stop is resumable.
      if (cfg_.run.max_steps > 0 && step_ >= cfg_.run.max_steps) {
        checkpoint();
        message = fmt::format("stopped at max_steps = {} (t = {:.6g} us); checkpoint {}",
                              cfg_.run.max_steps, t_, last_checkpoint_);
        break;
      }
      check_time_step();
      const double t_next = next_output_time();
      if (t_ + dt_ > t_next - eps_t) {
        dt_ = t_next - t_;
        vote_.limiter = "output";
      }
      step();
      particle_steps_ += static_cast<std::int64_t>(ps_.n_owned());
      if (!probes_.empty()) probes_.sample(t_, ps_, probe_rows, false, comm_);
      bool snap = false;
      while (next_time_index_ < o.snapshot_times.size() &&
             o.snapshot_times[next_time_index_] <= t_ + eps_t) {
        ++next_time_index_;
        snap = true;
      }
      if (o.snapshot_every > 0 && t_ >= next_every_ - eps_t) {
        snap = true;
        next_every_ = next_multiple(t_, o.snapshot_every, eps_t);
      }
      const bool done = t_ >= t_end - eps_t;
      if (o.final_snapshot && done) snap = true;
      if (snap) write_snapshot_now();
      const double now = wall_seconds();
      bool ckpt = false;
      if (o.checkpoint_every > 0 && t_ >= next_ckpt_time_ - eps_t) {
        ckpt = true;
        next_ckpt_time_ = next_multiple(t_, o.checkpoint_every, eps_t);
      }
      // The wall clock, a signal and the progress line are each rank's own; what they trigger
      // (a collective checkpoint, a run-wide count) is decided together, by any rank.
      std::vector<std::int64_t> flags = {
          o.checkpoint_every_minutes > 0 &&
              now - last_ckpt_wall > 60.0 * o.checkpoint_every_minutes,
          interrupt_signal() != 0, now - last_progress >= o.progress_every_seconds};
      comm.sum_in_place(flags);
      if (flags[0] > 0) ckpt = true;
      const bool interrupted = flags[1] > 0 && !done;
      if (ckpt && !done && !interrupted) checkpoint();
      if (flags[2] > 0 || done || interrupted) {
        last_progress = now;
        const double el = now - wall_start_;
        const double steps_all = static_cast<double>(comm.sum(particle_steps_));
        const auto n_all = comm.sum(static_cast<std::int64_t>(ps_.n_owned()));
        const double rate = el > 0 ? steps_all / el : 0;
        const double eta = t_ > t_start ? el * (t_end - t_) / (t_ - t_start) : -1.0;
        const std::string line = fmt::format(
            "step {:>8}  t {:.4g}/{:.4g} us  dt {:.3e} ({})  N {}  ETA {}  {:.3g} particle-steps/s",
            step_, t_, t_end, dt_, vote_.limiter, n_all, hms(eta), rate);
        if (tty)
          fmt::print(stderr, "\r{}   ", line);
        else if (comm.root())
          fmt::print(stderr, "{}\n", line);
        log(line);
      }
      if (interrupted) {
        checkpoint();
        status = RunStatus::interrupted;
        const auto sig = comm.max(std::int64_t{interrupt_signal()});
        message = fmt::format("interrupted by signal {} at t = {:.6g} us (step {}); checkpoint {}",
                              sig, t_, step_, last_checkpoint_);
        break;
      }
    }
  } catch (const std::exception& e) {
    // A failure not agreed by all ranks (outside the agreed phases) leaves the others waiting
    // in a collective: end them all now, with this rank's message.
    if (comm_.is_mpi() && !failure_agreed_) {
      fmt::print(stderr, "runtime failure on rank {}: {}\n", comm_.rank(), e.what());
      comm_.abort(2);
    }
    status = RunStatus::failed;
    if (dynamic_cast<const std::bad_alloc*>(&e) != nullptr)
      message = fmt::format(
          "out of memory in step {} (t = {:.6g} us): {} particles, about {:.3g} GiB at 700 "
          "B/particle, peak resident {:.3g} GiB",
          step_ + 1, t_, ps_.n_owned(), static_cast<double>(ps_.n_owned()) * 700.0 / 1073741824.0,
          static_cast<double>(peak_rss_bytes()) / 1073741824.0);
    else
      message = dynamic_cast<const RuntimeFailure*>(&e) != nullptr
                    ? std::string(e.what())
                    : fmt::format("internal error: {}", e.what());
    if (interrupt_signal() != 0)  // the failure was the interrupt's checkpoint
      message += fmt::format(" (after signal {})", interrupt_signal());
    message += last_checkpoint_.empty() ? std::string(" (no checkpoint written)")
                                        : fmt::format(" (last checkpoint: {})", last_checkpoint_);
  }
  if (tty) fmt::print(stderr, "\n");
  wall_run_ = wall_seconds() - wall_start_;
  if (!message.empty()) {
    log(message);
    if (comm.root())
      fmt::print(stderr, "{}{}\n", status == RunStatus::failed ? "runtime failure: " : "", message);
  }
  if (log_failed_ && status != RunStatus::failed) {
    status = RunStatus::failed;  // a run without its log is not a completed run
    message = fmt::format("{}/log.txt could not be written{}", out_dir_,
                          message.empty() ? std::string() : "; " + message);
    fmt::print(stderr, "runtime failure: {}\n", message);
  }
  log(fmt::format("finished: status {}, t = {:.6g} us, {} steps, {:.3g} s wall",
                  status_name(status), t_, step_, wall_run_));
  write_summary(status, message);
  return status;
}

void Simulation::record_interrupt_at_start(const std::string& out_dir, const std::string& message,
                                           bool restart) {
  if (restart) {
    // The directory stays as the checkpoint's run left it (probes.csv, snapshots.xdmf,
    // used_deck.toml), so that the same restart can be run again: log.txt is only appended to.
    out_dir_ = out_dir;
    if (comm_.root()) log_.open(fs::path(out_dir) / "log.txt", std::ios::app);
  } else {
    open_run_dir(out_dir, false);
  }
  log(message + " (before the first step: no checkpoint written)");
  write_summary(RunStatus::interrupted, message);
}

void Simulation::record_failure_at_start(const std::string& out_dir, const std::string& message) {
  if (initial_.mass == 0) initial_ = compute_totals(ps_);  // this rank's part
  open_run_dir(out_dir, false);
  try {
    write_snapshot_now();
  } catch (const std::exception& e) {
    log(fmt::format("initial snapshot not written: {}", e.what()));
  }
  log("runtime failure at start: " + message);
  write_summary(RunStatus::failed, message);
}

void Simulation::write_summary(RunStatus st, const std::string& message) const {
  using nlohmann::json;
  // Run-wide values first, on every rank (run_wide.hpp); then the root writes the file.
  const par::Comm& comm = par::Comm::world();
  const Totals now = sum_over(comm, compute_totals(ps_));
  const RemovedLedger removed = sum_over(comm, removed_);
  const Totals initial = sum_over(comm, initial_);
  const Vec3 wall_impulse = sum_over(comm, wall_impulse_);
  const auto rank_particles = comm.allgather(static_cast<std::int64_t>(ps_.n_owned()));
  const auto rank_ghosts = comm.allgather(static_cast<std::int64_t>(ps_.size() - ps_.n_owned()));
  const std::int64_t particles_final = comm.sum(static_cast<std::int64_t>(ps_.n_owned()));
  const std::int64_t particles_initial = comm.sum(static_cast<std::int64_t>(particles_initial_));
  const std::int64_t pairs_total = comm.sum(pairs_total_);
  const double particle_steps = static_cast<double>(comm.sum(particle_steps_));
  const double wall_run = comm.max(wall_run_);
  const double min_pair_ratio = comm.min(min_pair_ratio_);
  std::vector<double> min_energy = min_energy_;
  comm.min_in_place(min_energy);
  // Per phase, the slowest rank's seconds (every rank times the same phases in the same order).
  std::vector<double> phase_seconds = timer_.seconds();
  const bool same_phases =
      comm.min(double(phase_seconds.size())) == comm.max(double(phase_seconds.size()));
  if (same_phases) comm.max_in_place(phase_seconds);
  const auto peak = comm.allgather(static_cast<std::int64_t>(peak_rss_bytes()));
  if (!comm.root()) return;
  const Totals& r = removed.removed;
  const double m0 = initial.mass;
  const double e0 = initial.energy();
  // A run that starts with E0 = 0 (an explosive at rest, e = 0) is measured against the kinetic
  // energy it produced.
  const double escale = std::max({std::abs(e0), now.kinetic + r.kinetic, 1e-300});
  json j;
  j["csph_version"] = build::version;
  j["git"] = build::git;
  j["deck"] = cfg_.deck_path;
  j["title"] = cfg_.meta.title;
  j["status"] = status_name(st);
  if (!message.empty()) j["message"] = message;
  j["t"] = t_;
  j["t_end"] = cfg_.run.t_end;
  j["steps"] = step_;
  j["particles_initial"] = particles_initial;
  j["particles_final"] = particles_final;
  j["particles_removed"] = removed.count;  // expanded (E75, E91) and escaped (E92)
  j["particles_removed_escaped"] = removed.escaped;
  j["threads"] = omp_get_max_threads();
  j["ranks"] = comm.size();
  if (comm.size() > 1) {
    // E132: the particle imbalance max_r N_r / mean_r N_r; the measured-load imbalance and the
    // MPI halo sizes in "parallel" (docs/parallel.md).
    const auto n_max = *std::max_element(rank_particles.begin(), rank_particles.end());
    j["rank_particles"] = rank_particles;
    j["rank_ghosts"] = rank_ghosts;  // every ghost: symmetry and periodic images and MPI halo
    j["particle_imbalance"] =
        particles_final > 0 ? double(n_max) * comm.size() / double(particles_final) : 1.0;
    j["parallel"] = {{"decomposition", cfg_.parallel.policy},
                     {"load", cfg_.parallel.load},
                     {"rank_particles", rank_particles},
                     {"rank_halo", rank_halo_},
                     {"imbalance", imbalance()},
                     {"imbalance_history", imbalance_},
                     {"count_imbalance_history", count_imbalance_}};
  }
  j["wall_seconds"] = wall_run;
  j["particle_steps_per_second"] = wall_run > 0 ? particle_steps / wall_run : 0.0;
  j["neighbour_rebuilds"] = rebuilds_;
  j["interacting_pairs_total"] = pairs_total;
  json ph = json::object();
  for (std::size_t k = 0; k < timer_.names().size(); ++k) ph[timer_.names()[k]] = phase_seconds[k];
  j["phase_seconds"] = ph;
  json c;
  c["mass_relative_error"] = std::abs(now.mass + r.mass - m0) / m0;
  // Beside the walls' impulse (E106): the change not delivered by symmetry planes.
  // E106: only the impulse along the symmetry planes' normals is the walls'. F = sum m a also
  // holds whatever an unbalanced pair term would give, so subtracting all of J would make the
  // check true by construction; its part along the planes (none without planes) is checked.
  std::vector<Vec3> basis;  // orthonormal basis of the span of the plane normals
  for (const auto& b : cfg_.boundaries) {
    if (b.kind != BoundarySpec::Kind::symmetry) continue;
    Vec3 u = b.normal;
    for (const Vec3& e : basis) u -= dot(u, e) * e;
    if (norm(u) > 1e-9) basis.push_back((1.0 / norm(u)) * u);
  }
  Vec3 j_wall{};
  for (const Vec3& e : basis) j_wall += dot(wall_impulse, e) * e;
  c["momentum_abs_change"] = norm(now.momentum + r.momentum - initial.momentum - j_wall);
  c["boundary_impulse"] = {wall_impulse.x, wall_impulse.y, wall_impulse.z};
  c["energy_relative_error"] = std::abs(now.energy() + r.energy() - e0) / escale;
  c["energy_initial"] = e0;
  c["energy_final"] = now.energy();
  c["energy_removed"] = r.energy();
  j["conservation"] = c;
  if (!cfg_.detonators.empty()) {  // E98: what each detonator lit
    json dets = json::array();
    for (std::size_t k = 0; k < cfg_.detonators.size(); ++k) {
      const DetonatorSpec& d = cfg_.detonators[k];
      const DetonatorRecord r = k < det_records_.size() ? det_records_[k] : DetonatorRecord{};
      dets.push_back({{"position", {d.position.x, d.position.y, d.position.z}},
                      {"time", d.time},
                      {"radius", d.radius},
                      {"min_radius_spacings", d.min_radius_spacings},
                      {"fired", r.fired},
                      {"spacing", r.spacing},
                      {"radius_used", r.radius_used},
                      {"particles_lit", r.particles},
                      {"booster_radius", d.booster_radius},
                      {"booster_particles", r.booster_particles},
                      {"lit_more_than_radius", r.fired && r.radius_used > d.radius}});
    }
    j["detonators"] = dets;
  }
  if (!model_.metrics.empty()) j["packing"] = packing_json(cfg_, model_);
  json hl;
  hl["closest_pair_over_spacing"] = min_pair_ratio < 1e300 ? min_pair_ratio : 0.0;  // E105
  json me = json::object();
  for (std::size_t k = 0; k < min_energy.size() && k < cfg_.materials.size(); ++k)
    me[cfg_.materials[k].def.name] = min_energy[k];
  hl["min_specific_energy"] = me;
  j["health"] = hl;
  // The run's memory: the sum over ranks of each one's peak.
  j["memory_peak_bytes"] = std::accumulate(peak.begin(), peak.end(), std::int64_t{0});
  j["bytes_per_particle_fields"] = ps_.bytes_per_particle();
  // Written atomically, so that a reader never sees half a file; invalid UTF-8 (a deck path
  // from argv) is replaced rather than thrown on. Non-finite numbers (a failed run) are null.
  const fs::path path = fs::path(out_dir_) / "summary.json";
  const fs::path tmp = fs::path(out_dir_) / "summary.json.tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2, ' ', false, json::error_handler_t::replace) << '\n';
    if (!out) fmt::print(stderr, "warning: cannot write {}\n", tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fmt::print(stderr, "warning: cannot write {}: {}\n", path.string(), ec.message());
}

}  // namespace csph
