// Simulation::run: the loop over steps with output, checkpoints, progress and signals.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "csph/simulation/packing_report.hpp"
#include "csph/simulation/simulation.hpp"
#include "csph/version.hpp"

namespace fs = std::filesystem;

namespace csph {

namespace {
std::atomic<int> g_signal{0};
extern "C" void csph_on_signal(int sig) {
  g_signal.store(sig);
}

// SIGINT and SIGTERM set g_signal while run() is active; the loop then writes a checkpoint and
// stops. The handler is one-shot (SA_RESETHAND): a second signal of the same kind takes the
// default action, so a user can always stop the process at once.
class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = csph_on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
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
  g_signal.store(0);
  const SignalGuard signals;
  const auto& o = cfg_.output;
  const double t_end = cfg_.run.t_end;
  const double eps_t = 1e-12 * std::max(1.0, t_end);
  const double t_start = t_;
  wall_start_ = wall_seconds();
  double last_progress = wall_start_, last_ckpt_wall = wall_start_;
  const bool tty = isatty(2);
  RunStatus status = RunStatus::completed;
  std::string message;
  auto checkpoint = [&]() {
    static const int ph = timer_.phase("output");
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
      if (probes_csv_.is_open() || comm_.is_mpi())
        probes_.sample(t_, ps_, probes_csv_, true, comm_);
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
      const double t_next = next_output_time();
      if (t_ + dt_ > t_next - eps_t) {
        dt_ = t_next - t_;
        vote_.limiter = "output";
      }
      step();
      particle_steps_ += particles_global();  // over all ranks (cached at the last rebuild)
      if (probes_csv_.is_open() || comm_.is_mpi())
        probes_.sample(t_, ps_, probes_csv_, false, comm_);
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
      if (o.checkpoint_every_minutes > 0 &&
          now - last_ckpt_wall > 60.0 * o.checkpoint_every_minutes)
        ckpt = true;
      bool interrupted = g_signal.load() != 0 && !done;
      if (comm_.is_mpi()) {  // the same decision on every rank, at the same step
        std::vector<double> f{ckpt ? 1.0 : 0.0, interrupted ? 1.0 : 0.0};
        comm_.max_in_place(f);
        ckpt = f[0] > 0, interrupted = f[1] > 0;
      }
      if (ckpt && !done && !interrupted) checkpoint();
      if (now - last_progress >= o.progress_every_seconds || done || interrupted) {
        last_progress = now;
        const double el = now - wall_start_;
        const double rate = el > 0 ? static_cast<double>(particle_steps_) / el : 0;
        const double eta = t_ > t_start ? el * (t_end - t_) / (t_ - t_start) : -1.0;
        const std::string line = fmt::format(
            "step {:>8}  t {:.4g}/{:.4g} us  dt {:.3e} ({})  N {}  ETA {}  {:.3g} particle-steps/s",
            step_, t_, t_end, dt_, vote_.limiter, particles_global(), hms(eta), rate);
        if (!comm_.root()) {
        } else if (tty)
          fmt::print(stderr, "\r{}   ", line);
        else
          fmt::print(stderr, "{}\n", line);
        log(line);
      }
      if (interrupted) {
        checkpoint();
        status = RunStatus::interrupted;
        message = fmt::format("interrupted by signal {} at t = {:.6g} us (step {}); checkpoint {}",
                              g_signal.load(), t_, step_, last_checkpoint_);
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
    message = dynamic_cast<const RuntimeFailure*>(&e) != nullptr
                  ? std::string(e.what())
                  : fmt::format("internal error: {}", e.what());
    message += last_checkpoint_.empty() ? std::string(" (no checkpoint written)")
                                        : fmt::format(" (last checkpoint: {})", last_checkpoint_);
  }
  if (tty) fmt::print(stderr, "\n");
  wall_run_ = wall_seconds() - wall_start_;
  if (!message.empty()) {
    log(message);
    if (comm_.root())
      fmt::print(stderr, "{}{}\n", status == RunStatus::failed ? "runtime failure: " : "", message);
  }
  log(fmt::format("finished: status {}, t = {:.6g} us, {} steps, {:.3g} s wall",
                  status_name(status), t_, step_, wall_run_));
  report_ = report();  // collective
  write_summary(status, message);
  return status;
}

void Simulation::record_failure_at_start(const std::string& out_dir, const std::string& message) {
  if (initial_.mass == 0) initial_ = totals();
  report_ = report();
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
  if (!comm_.root()) return;
  const Report& rp = report_;  // sums and minima over the ranks
  const Totals now = rp.now;
  const Totals& r = rp.removed.removed;
  const double m0 = initial_.mass;
  const double e0 = initial_.energy();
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
  j["particles_initial"] = particles_initial_;
  j["particles_final"] = rp.particles;
  j["particles_removed"] = rp.removed.count;  // expanded (E75, E91) and escaped (E92)
  j["particles_removed_escaped"] = rp.removed.escaped;
  j["threads"] = omp_get_max_threads();
  j["ranks"] = comm_.size();
  if (comm_.is_mpi()) {  // docs/parallel.md
    j["parallel"] = {{"decomposition", cfg_.parallel.policy},
                     {"load", cfg_.parallel.load},
                     {"rank_particles", rank_particles_},
                     {"rank_halo", rank_halo_},
                     {"imbalance", imbalance()},
                     {"imbalance_history", imbalance_},
                     {"count_imbalance_history", count_imbalance_}};
  }
  j["wall_seconds"] = wall_run_;
  j["particle_steps_per_second"] =
      wall_run_ > 0 ? static_cast<double>(rp.particle_steps) / wall_run_ : 0.0;
  j["neighbour_rebuilds"] = rebuilds_;
  j["interacting_pairs_total"] = rp.pairs_total;
  json ph = json::object();
  for (std::size_t k = 0; k < timer_.names().size(); ++k)
    ph[timer_.names()[k]] = timer_.seconds()[k];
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
  for (const Vec3& e : basis) j_wall += dot(rp.wall_impulse, e) * e;
  c["momentum_abs_change"] = norm(now.momentum + r.momentum - initial_.momentum - j_wall);
  c["boundary_impulse"] = {rp.wall_impulse.x, rp.wall_impulse.y, rp.wall_impulse.z};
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
  hl["closest_pair_over_spacing"] = rp.min_pair_ratio < 1e300 ? rp.min_pair_ratio : 0.0;  // E105
  json me = json::object();
  for (std::size_t k = 0; k < rp.min_energy.size() && k < cfg_.materials.size(); ++k)
    me[cfg_.materials[k].def.name] = rp.min_energy[k];
  hl["min_specific_energy"] = me;
  j["health"] = hl;
  j["memory_peak_bytes"] = peak_rss_bytes();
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
