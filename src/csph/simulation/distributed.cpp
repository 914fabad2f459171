// REFERENCES: physics-notes section 9 (VD3); docs/parallel.md; docs/equations.md E120-E124.
// The distributed run: start-up partition, balancing and migration at rebuilds, the MPI halo,
// and the global decisions (failure agreement, time-step vote, report sums). Serial runs (no
// MPI) pass through every function here unchanged.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <numeric>

#include "csph/simulation/simulation.hpp"

namespace csph {

void Simulation::agreed(const std::function<void()>& f) {
  if (!comm_.is_mpi()) return f();
  std::string mine;
  try {
    f();
  } catch (const RuntimeFailure& e) {
    mine = std::string("R") + e.what();
  } catch (const InputError& e) {
    mine = std::string("I") + e.what();
  } catch (const std::exception& e) {
    mine = std::string("E") + e.what();
  }
  std::string all;
  {
    PhaseTimer::Scope s(timer_, ph_mpi_);
    all = comm_.agree_failure(mine);
  }
  if (all.empty()) return;
  failure_agreed_ = true;
  const std::string msg = all.substr(1);
  if (all[0] == 'R') throw RuntimeFailure(msg);
  if (all[0] == 'I') throw InputError(msg);
  throw std::runtime_error(msg);
}

Totals Simulation::totals() const {
  Totals t = compute_totals(ps_);
  if (!comm_.is_mpi()) return t;
  std::vector<double> v{t.mass, t.momentum.x, t.momentum.y, t.momentum.z, t.kinetic, t.internal};
  comm_.sum_in_place(v);
  return {v[0], {v[1], v[2], v[3]}, v[4], v[5]};
}

std::int64_t Simulation::particles_global() const {
  if (!comm_.is_mpi() || rank_particles_.empty()) return static_cast<std::int64_t>(ps_.n_owned());
  return std::accumulate(rank_particles_.begin(), rank_particles_.end(), std::int64_t{0});
}

// The start-up decomposition of `all` (every particle's position, the same on every rank: the
// same partition without communication) and each rank's count; a rank left with none is an
// input error on every rank.
std::vector<std::int64_t> Simulation::decompose(std::span<const Vec3> all, double h_max,
                                                const char* retry) {
  decomp_ = par::make_decomposition(cfg_.parallel, comm_.size());
  decomp_->initialize(all, 2.0 * (1.0 + cfg_.run.neighbor_skin) * h_max);
  std::vector<std::int64_t> count(static_cast<std::size_t>(comm_.size()), 0);
  for (const Vec3& p : all) ++count[static_cast<std::size_t>(decomp_->owner(p))];
  for (std::size_t r = 0; r < count.size(); ++r)
    if (count[r] == 0)
      throw InputError(fmt::format(
          "{}: [parallel]: rank {} of {} would own no particles ({} particles, decomposition "
          "'{}'): {} with fewer ranks",
          cfg_.deck_path, r, comm_.size(), all.size(), decomp_->name(), retry));
  load_mark_ = 0;
  return count;
}

void Simulation::distribute() {
  const std::size_t n = ps_.n_owned();
  const auto x = ps_[F::position];
  const auto h = ps_[F::smoothing_length];
  const double h_max = n ? *std::max_element(h.begin(), h.begin() + static_cast<long>(n)) : 0.0;
  rank_particles_ = decompose(x.subspan(0, n), h_max, "run");
  std::vector<std::uint8_t> keep(n, 0);
  for (std::size_t i = 0; i < n; ++i) keep[i] = decomp_->owner(x[i]) == comm_.rank() ? 1 : 0;
  ps_.compact_owned(keep);
  pending_log_.push_back(fmt::format(
      "parallel: {} ranks, decomposition {}, {} prebalancing iterations; owned particles per "
      "rank at start: {}",
      comm_.size(), decomp_->name(),
      decomp_->name() == "vd3" ? cfg_.parallel.prebalance_iterations : 0,
      fmt::join(rank_particles_, " ")));
}

// A restart under MPI: each rank holds a slab of the checkpoint's rows (E131). The start-up
// decomposition of all the positions (gathered on every rank, as a fresh start holds them), then
// every row to its owner.
void Simulation::distribute_restart() {
  const std::size_t n = ps_.n_owned();
  const auto x = ps_[F::position];
  const auto h = ps_[F::smoothing_length];
  std::vector<double> mine(3 * n);
  double h_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mine[3 * i] = x[i].x, mine[3 * i + 1] = x[i].y, mine[3 * i + 2] = x[i].z;
    h_max = std::max(h_max, h[i]);
  }
  const std::vector<double> all = comm_.allgatherv(mine);
  std::vector<Vec3> xa(all.size() / 3);
  for (std::size_t i = 0; i < xa.size(); ++i) xa[i] = {all[3 * i], all[3 * i + 1], all[3 * i + 2]};
  decompose(xa, comm_.max(h_max), "restart");
  std::vector<int> dest(n);
  for (std::size_t i = 0; i < n; ++i) dest[i] = decomp_->owner(x[i]);
  par::migrate(comm_, ps_, dest);
  rank_particles_ = comm_.allgather(static_cast<std::int64_t>(ps_.n_owned()));
}

// This rank's compute seconds since the last call: the phases of the step that scale with its
// particles, without MPI calls (communication) and output.
double Simulation::measured_load() {
  if (cfg_.parallel.load == "count") return static_cast<double>(ps_.n_owned());
  double s = 0;
  for (const int ph : {ph_int_, ph_mat_, ph_halo_, ph_grad_, ph_pair_, ph_he_})
    if (ph >= 0) s += timer_.seconds()[static_cast<std::size_t>(ph)];
  const double d = s - load_mark_;
  load_mark_ = s;
  return d;
}

void Simulation::balance_and_migrate() {
  if (!comm_.is_mpi() || !decomp_) return;
  PhaseTimer::Scope sc(timer_, ph_mpi_);
  const double h_max = comm_.max([&] {
    double m = 0;
    const auto h = ps_[F::smoothing_length];
    for (std::size_t i = 0; i < ps_.n_owned(); ++i) m = std::max(m, h[i]);
    return m;
  }());
  const double rs = 2.0 * (1.0 + cfg_.run.neighbor_skin) * h_max;
  // The first rebuild follows the prebalancing: its load is the count.
  const double load = rebuilds_ > 1 ? measured_load() : static_cast<double>(ps_.n_owned());
  const std::vector<double> loads = comm_.allgather(load);
  const double lsum = std::accumulate(loads.begin(), loads.end(), 0.0);
  imbalance_.push_back(
      lsum > 0 ? *std::max_element(loads.begin(), loads.end()) * loads.size() / lsum : 1.0);
  const int iters = rebuilds_ > 1 ? cfg_.parallel.balance_iterations : 0;
  for (int it = 0; it <= iters; ++it) {
    if (it > 0) {
      const auto x = ps_[F::position];
      decomp_->rebalance(comm_, x.subspan(0, ps_.n_owned()),
                         it == 1 ? load : static_cast<double>(ps_.n_owned()), rs);
    }
    const auto x = ps_[F::position];
    std::vector<int> dest(ps_.n_owned());
    for (std::size_t i = 0; i < dest.size(); ++i) dest[i] = decomp_->owner(x[i]);
    par::migrate(comm_, ps_, dest);
  }
  rank_particles_ = comm_.allgather(static_cast<std::int64_t>(ps_.n_owned()));
  const double nsum = static_cast<double>(particles_global());
  const double nmax =
      static_cast<double>(*std::max_element(rank_particles_.begin(), rank_particles_.end()));
  count_imbalance_.push_back(nsum > 0 ? nmax * static_cast<double>(comm_.size()) / nsum : 1.0);
}

void Simulation::build_remote_halo() {
  if (!comm_.is_mpi()) return;
  PhaseTimer::Scope sc(timer_, ph_mpi_);
  remote_.build(comm_, ps_, halo_, cfg_.run.neighbor_skin, decomp_.get());
  rank_halo_ = comm_.allgather(static_cast<std::int64_t>(remote_.size()));
}

void Simulation::apply_halo() {
  {
    PhaseTimer::Scope s(timer_, ph_halo_);
    const std::size_t ng = halo_.size() + remote_.size();
    if (ps_.n_ghost() != ng) ps_.resize_ghosts(ng);
    ps_.fill_ghosts(halo_.source, halo_.transforms, halo_.transform_index);
  }
  if (!comm_.is_mpi()) return;
  PhaseTimer::Scope s(timer_, ph_mpi_);
  remote_.exchange(comm_, ps_, ps_.halo_fields(), ps_.n_owned() + halo_.size());
}

void Simulation::apply_halo(std::initializer_list<int> fields) {
  {
    PhaseTimer::Scope s(timer_, ph_halo_);
    halo_.apply(ps_, fields);
  }
  if (!comm_.is_mpi()) return;
  PhaseTimer::Scope s(timer_, ph_mpi_);
  std::vector<int> f;
  for (const int k : fields)
    if (ps_.enabled(k)) f.push_back(k);
  remote_.exchange(comm_, ps_, f, ps_.n_owned() + halo_.size());
}

void Simulation::global_vote() {
  if (!comm_.is_mpi()) return;
  PhaseTimer::Scope s(timer_, ph_mpi_);
  const auto [dt, r] = comm_.argmin(vote_.dt);
  vote_.dt = dt;
  vote_.limiter = comm_.broadcast(vote_.limiter, r);
  vote_.particle = comm_.sum(comm_.rank() == r ? vote_.particle : std::int64_t{0});
}

}  // namespace csph
