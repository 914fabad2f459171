#pragma once
// The simulation owns every part of a run. step() is the recipe of one time step, as named,
// timed phases; run() drives steps, output, checkpoints, progress and signals.
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "csph/analysis/conservation.hpp"
#include "csph/analysis/probes.hpp"
#include "csph/core/timer.hpp"
#include "csph/integrate/integrator.hpp"
#include "csph/io/config.hpp"
#include "csph/io/xdmf.hpp"
#include "csph/neighbors/neighbor_list.hpp"
#include "csph/parallel/comm.hpp"
#include "csph/parallel/decomposition.hpp"
#include "csph/parallel/exchange.hpp"
#include "csph/particles/halo.hpp"
#include "csph/physics/pair_loop.hpp"
#include "csph/setup/packing.hpp"

namespace csph {

enum class RunStatus { completed, interrupted, failed };

class Simulation {
 public:
  // `comm`: the process group the run is distributed over (docs/parallel.md); a serial group
  // runs as one process.
  explicit Simulation(SimulationConfig cfg, par::Comm comm = par::Comm::world());

  // Fresh start from the deck (particles, energy sources, initial rates).
  void initialize();
  // Continue from a checkpoint written by a run of the same deck.
  void initialize_from_checkpoint(const std::string& path);

  // Runs to t_end writing into out_dir; returns the status (never throws for runtime failures:
  // they are reported in log/summary and give RunStatus::failed).
  RunStatus run(const std::string& out_dir);
  // A runtime failure before the first step (a non-physical initial state): writes the run
  // directory with log.txt, used_deck.toml and a summary.json of status "failed", and an
  // initial snapshot so the offending state can be looked at.
  void record_failure_at_start(const std::string& out_dir, const std::string& message);
  // A signal during the setup: log.txt and a summary.json of status "interrupted". A restart's
  // directory is otherwise left as it was (log.txt appended to).
  void record_interrupt_at_start(const std::string& out_dir, const std::string& message,
                                 bool restart);

  void step();  // one time step of length dt() (set_dt() shortens it to land on an output time)
  double dt() const { return dt_; }
  void set_dt(double dt) { dt_ = dt; }
  const DtVote& last_vote() const { return vote_; }

  double time() const { return t_; }
  std::int64_t steps() const { return step_; }
  const ParticleStore& particles() const { return ps_; }
  ParticleStore& particles() { return ps_; }
  const SimulationConfig& config() const { return cfg_; }
  Totals totals() const;  // over all ranks
  // distributed.cpp: the decomposition's figures (log, summary.json; docs/parallel.md).
  const par::Comm& comm() const { return comm_; }
  int ranks() const { return comm_.size(); }
  std::int64_t particles_global() const;  // owned particles over all ranks
  const std::vector<std::int64_t>& rank_particles() const { return rank_particles_; }
  const std::vector<std::int64_t>& rank_halo() const { return rank_halo_; }  // MPI ghosts per rank
  // max/mean over the ranks of the measured load of the last balancing interval (1 if serial),
  // and of the owned counts after it; one entry per rebuild.
  double imbalance() const { return imbalance_.empty() ? 1.0 : imbalance_.back(); }
  const std::vector<double>& imbalance_history() const { return imbalance_; }
  const std::vector<double>& count_imbalance_history() const { return count_imbalance_; }
  const RemovedLedger& removed() const { return removed_; }
  const PhaseTimer& timer() const { return timer_; }
  // Writes a checkpoint now (used by run() and by tests).
  void write_checkpoint_file(const std::string& path);
  std::size_t neighbor_pairs() const { return nl_.pairs(); }
  std::int64_t interacting_pairs() const { return pairs_total_; }
  std::int64_t rebuilds() const { return rebuilds_; }
  // The packing of the fresh start: metrics per body, cache use (points released after filling).
  const Model& model() const { return model_; }

 private:
  void build_materials();
  void init_probes();
  void rebuild(bool in_step = false);  // wrap, sort, ghosts, neighbour list
  void build_list();                   // material ranges, ghosts, neighbour list (no wrap, no sort)
  bool restore_list();  // restart: the last rebuild's list from the stored build state
  bool needs_rebuild() const;
  void find_ranges();         // ranges_ from the material order of the owned particles
  void volume_consistency();  // E113 at the end of the step
  void update_materials();    // EOS (and later strength) per material range
  void evaluate_rates();      // materials + halo + pair loop at the current state
  void check_state() const;
  // distributed.cpp. Runs f; under MPI every rank then learns the first rank's RuntimeFailure (or
  // other exception) and all throw it, so that no rank waits in a collective for a failed one.
  void agreed(const std::function<void()>& f);
  // The start-up partition of all positions and the per-rank counts.
  std::vector<std::int64_t> decompose(std::span<const Vec3> all, double h_max, const char* retry);
  void distribute_restart();   // restart under MPI: the read slabs to their owners
  void distribute();           // start-up: partition the full model, keep the owned particles
  void balance_and_migrate();  // at a rebuild: rebalance, send particles to their owners
  void apply_halo();           // boundary ghosts, then MPI ghosts (every halo field)
  void apply_halo(std::initializer_list<int> fields);
  void build_remote_halo();  // MPI ghosts of the present owned set
  void global_vote();        // dt: the minimum over ranks, limiter and particle of its rank
  double measured_load();    // this rank's compute seconds since the last call (or count)
  // health.cpp: run-health figures of summary.json (docs/architecture.md, summary.json).
  void sample_pair_health();     // closest listed pair over the local spacing, at a rebuild
  void sample_energy_health();   // lowest specific energy per material, after a step
  Vec3 boundary_force() const;   // sum m a over owned particles: the force of the symmetry ghosts
  void check_time_step() const;  // E140: throws RuntimeFailure when the vote is below run.dt_min
  // Throws RuntimeFailure "WHAT at t = ..., particle id ..." with the particle's state.
  [[noreturn]] void fail_particle(std::size_t i, const std::string& what)
      const;  // throws RuntimeFailure with the particle's state
  double next_output_time() const;
  // explosive.cpp: ignition and growth (once per step), detonators, removal of expanded gas.
  void advance_reactions(double t_old, double dt);
  void fire_detonators(double t_lo, double t_hi);  // those with t_lo < time <= t_hi
  // removal.cpp: expanded material (E75, E91) and escaped particles (E92), at a rebuild.
  void remove_particles();  // booked in removed_
  // burn.cpp: programmed burn (E95-E97) and the detonators' lit radius (E98).
  void init_lighting();                       // lighting times; deck errors before the run
  void apply_programmed_burn(double t);       // lambda = max(lambda, F(t, t_l))
  void record_reaction_times(double t);       // reaction_time = t where lambda first >= 1/2
  double local_spacing(std::size_t i) const;  // (m / rho0)^(1/3) of particle i
  // The detonator's lit radius and the nearest explosive particle (n_owned() if none).
  std::pair<double, std::size_t> detonator_radius(const DetonatorSpec& d) const;
  struct DetonatorRecord {
    double radius_used = 0, spacing = 0;
    std::int64_t particles = 0, booster_particles = 0;
    bool fired = false;
  };
  std::vector<DetonatorRecord> det_records_;  // summary.json "detonators"
  std::string detonator_state() const;        // checkpoint string of det_records_
  void load_detonator_state(const std::string& s);
  std::vector<double> burn_speed_;        // per material: D_CJ of an explosive, else 0
  std::vector<std::uint8_t> programmed_;  // per material: burn = "programmed"
  bool has_reactive_ = false;
  bool has_removal_ = false;              // some material removes, or run.escape_radius > 0
  std::vector<std::string> pending_log_;  // lines logged before the log file is open
  int ph_he_ = -1;

  SimulationConfig cfg_;
  par::Comm comm_;
  std::unique_ptr<par::Decomposition> decomp_;
  par::RemoteHalo remote_;
  int ph_mpi_ = -1;              // phase "communication" (MPI runs only)
  double load_mark_ = 0;         // compute seconds at the last balance
  bool failure_agreed_ = false;  // the failure in flight was agreed by all ranks
  std::vector<std::int64_t> rank_particles_, rank_halo_;
  std::vector<double> imbalance_, count_imbalance_;
  std::vector<std::unique_ptr<Material>> materials_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges_;  // per material id, owned [b, e)
  ParticleStore ps_;
  NeighborList nl_;
  HaloPlan halo_;
  std::vector<std::int32_t> image_source_;  // per ghost: source of a periodic image, else -1
  std::size_t image_band_ = 0;              // index band of the owned pairs (thread_range.hpp)
  PairOptions pair_opt_;
  PairWorkspace pair_ws_;
  IntegratorOptions int_opt_;
  PhaseTimer timer_;
  int ph_nb_ = 0, ph_int_ = 0, ph_mat_ = 0, ph_halo_ = 0, ph_grad_ = 0, ph_pair_ = 0;
  RemovedLedger removed_;
  ProbeSet probes_;

  double t_ = 0, dt_ = 0, dt_vote_prev_ = 0;
  DtVote vote_;
  std::int64_t step_ = 0, rebuilds_ = 0, pairs_total_ = 0;
  bool force_rebuild_ = true;
  bool summation_density_ = false;     // run.continuity = "summation" (E80)
  std::vector<double> rho_sum_;        // its density at the last evaluation, owned order
  std::vector<double> vc_sum_;         // E113: S_i of the last relaxation
  std::vector<std::uint8_t> vc_full_;  // E113: full support
  bool has_strength_ = false;          // some material has a strength model (gradients, S, c_L)
  std::size_t snapshot_index_ = 0;     // snapshots written so far
  std::size_t next_time_index_ = 0;    // into cfg_.output.snapshot_times
  double next_every_ = 0;              // next snapshot_every time
  double next_ckpt_time_ = 0;          // next checkpoint_every time
  Totals initial_;
  std::size_t particles_initial_ = 0;
  Model model_;
  Vec3 wall_impulse_{};             // time integral of boundary_force(), mg km/s
  double min_pair_ratio_ = 1e300;   // min over rebuilds of r_ij / spacing_ij
  std::vector<double> min_energy_;  // per material id, MJ/kg

  // run.cpp
  void open_run_dir(const std::string& dir, bool restarting);  // every rank; the root's files
  void open_run_dir_files(const std::string& dir, bool restarting,
                          const std::vector<std::int64_t>& rank_particles);
  void write_snapshot_now();
  void write_summary(RunStatus st, const std::string& message) const;
  void log(const std::string& line);
  std::string out_dir_;
  std::ofstream log_, probes_csv_;
  bool log_failed_ = false;             // a write to log.txt failed: the run ends "failed"
  std::int64_t probes_csv_bytes_ = -1;  // probes.csv length at the restart's checkpoint
  std::int64_t probes_csv_bytes_now(const par::Comm& comm);  // sync_probes_csv, agreed
  std::int64_t sync_probes_csv();  // flush + fsync; the file's length (-1: no file)
  std::unique_ptr<XdmfSeries> xdmf_;
  double wall_start_ = 0, wall_run_ = 0;
  std::int64_t particle_steps_ = 0;
  std::string last_checkpoint_;
};

// The resolved deck stored in a snapshot or checkpoint (root attribute "deck").
std::string read_deck_from_file(const std::string& h5_path);

}  // namespace csph
