// The run driver: output schedule, checkpoints, signals, progress line, log and summary.
#include <fmt/format.h>
#include <omp.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csph/core/interrupt.hpp"
#include "csph/io/checkpoint.hpp"
#include "csph/io/hdf5_file.hpp"
#include "csph/io/snapshot.hpp"
#include "csph/parallel/comm.hpp"
#include "csph/simulation/run_dir.hpp"
#include "csph/simulation/run_wide.hpp"
#include "csph/simulation/simulation.hpp"
#include "csph/version.hpp"

namespace fs = std::filesystem;

namespace csph {

namespace {
SnapshotMeta make_meta(const Simulation& s) {
  SnapshotMeta m;
  m.time = s.time();
  m.step = s.steps();
  for (const auto& mat : s.config().materials) m.material_names.push_back(mat.def.name);
  m.deck_toml = s.config().resolved_toml;
  return m;
}

// Thread count a checkpoint was written with (0 if unknown).
int checkpoint_threads(const std::string& path) {
  try {
    const h5::File f = h5::File::open_read(path);
    const h5::Id state = f.open_group(f.root(), "state");
    const h5::Id integers = f.open_group(state, "integers");
    return static_cast<int>(f.read_attr_i64(integers, "threads"));
  } catch (const std::exception&) {
    return 0;
  }
}
}  // namespace

void Simulation::log(const std::string& line) {
  if (!comm_.root()) return;  // the root writes the log (its lines are run-wide)
  if (log_.is_open()) {
    log_ << line << '\n' << std::flush;
    if (!log_ && !log_failed_) {
      log_failed_ = true;
      fmt::print(stderr, "error: cannot write {}/log.txt ({})\n", out_dir_, std::strerror(errno));
    }
  } else
    pending_log_.push_back(line);  // before run() opens the log (e.g. detonators at t = 0)
}

void Simulation::open_run_dir(const std::string& dir, bool restarting) {
  out_dir_ = dir;
  const par::Comm& comm = par::Comm::world();
  const auto counts = comm.allgather(static_cast<std::int64_t>(ps_.n_owned()));
  if (!comm.is_mpi()) return open_run_dir_files(dir, restarting, counts);
  // The root alone writes the run directory's files; its failure is every rank's.
  std::exception_ptr mine;
  std::string err;
  if (comm.root()) {
    try {
      open_run_dir_files(dir, restarting, counts);
    } catch (const std::exception& e) {
      mine = std::current_exception();
      err = e.what();
    }
  }
  const std::string first = comm.agree_failure(err);
  if (mine) std::rethrow_exception(mine);
  if (!first.empty()) throw InputError(first);
}

void Simulation::open_run_dir_files(const std::string& dir, bool restarting,
                                    const std::vector<std::int64_t>& counts) {
  std::error_code ec;
  for (const char* sub : {"snapshots", "checkpoints"})
    if (!ec) fs::create_directories(fs::path(dir) / sub, ec);
  const fs::path probe = fs::path(dir) / ".csph_write_test";
  {
    std::ofstream t(probe);
    if (ec || !t)
      throw InputError(fmt::format("output directory '{}' cannot be created or written{}", dir,
                                   ec ? " (" + ec.message() + ")" : std::string()));
  }
  fs::remove(probe, ec);
  // The existing series first: a broken one is bad input, found before any file is touched.
  xdmf_ = std::make_unique<XdmfSeries>((fs::path(dir) / "snapshots.xdmf").string());
  if (restarting) xdmf_->load_existing(t_);
  log_.open(fs::path(dir) / "log.txt", restarting ? std::ios::app : std::ios::trunc);
  if (!log_) throw RuntimeFailure(fmt::format("cannot open {}/log.txt for writing", dir));
  write_text_file(fs::path(dir) / "used_deck.toml", cfg_.resolved_toml);
  const fs::path pcsv = fs::path(dir) / "probes.csv";
  if (restarting && !probes_.empty() &&
      cut_probes_csv(pcsv.string(), probes_csv_bytes_, probes_.header())) {
    probes_csv_.open(pcsv, std::ios::app);  // exactly the rows up to the checkpoint
  } else if (restarting) {
    // Keep the header and the rows up to the checkpoint time; later ones are recomputed. Rows
    // carry the time rounded to 9 digits, so compare with t rounded the same way.
    const double t_row = std::strtod(fmt::format("{:.9g}", t_).c_str(), nullptr);
    std::vector<std::string> keep;
    std::ifstream in(pcsv);
    for (std::string l; std::getline(in, l);)
      if (keep.empty() || std::strtod(l.c_str(), nullptr) <= t_row) keep.push_back(l);
    in.close();
    if (!probes_.empty()) {
      probes_csv_.open(pcsv, std::ios::trunc);
      if (keep.empty() || keep.front() != probes_.header()) keep.assign(1, probes_.header());
      for (const auto& l : keep) probes_csv_ << l << '\n';
    }
  } else if (!probes_.empty()) {
    probes_csv_.open(pcsv, std::ios::trunc);
    probes_csv_ << probes_.header() << '\n';
  }
  log(fmt::format("csph {} (git {}), build: {}", build::version, build::git, build::flags));
  log(fmt::format("deck: {}  title: {}", cfg_.deck_path, cfg_.meta.title));
  std::int64_t n_all = 0;
  std::string per_rank;
  for (const auto n : counts) n_all += n, per_rank += fmt::format(" {}", n);
  log(fmt::format("threads: {}  ranks: {}  particles: {}  bytes/particle (fields): {}",
                  omp_get_max_threads(), counts.size(), n_all, ps_.bytes_per_particle()));
  if (counts.size() > 1) log("particles per rank:" + per_rank);
  for (std::size_t m = 0; m < cfg_.materials.size(); ++m)
    log(fmt::format("material {} '{}': eos {} ({})", m, cfg_.materials[m].def.name,
                    cfg_.materials[m].def.eos, cfg_.materials[m].def.source));
  if (!restarting) {
    log("fresh start");
    for (const auto& l : pending_log_) log(l);
    pending_log_.clear();
    return;
  }
  log(fmt::format("restart from {} at t = {} us, step {}", last_checkpoint_, t_, step_));
  for (const auto& l : pending_log_) log(l);
  pending_log_.clear();
  const int ck_threads = checkpoint_threads(last_checkpoint_);  // the root's serial read
  if (ck_threads > 0 && ck_threads != omp_get_max_threads()) {
    const std::string note = fmt::format(
        "note: the checkpoint was written with {} threads, this run has {}: the continuation is "
        "not bitwise identical to the uninterrupted run (use --threads {})",
        ck_threads, omp_get_max_threads(), ck_threads);
    log(note);
    fmt::print(stderr, "{}\n", note);
  }
}

void Simulation::write_snapshot_now() {
  const int ph = timer_.phase("output");  // per Simulation (not static: a second one has its own)
  PhaseTimer::Scope s(timer_, ph);
  update_materials();  // p, c, T consistent with the corrected state
  const std::string rel = fmt::format("snapshots/snap_{:06}.h5", snapshot_index_);
  const par::Comm& comm = par::Comm::world();
  write_snapshot((fs::path(out_dir_) / rel).string(), ps_, make_meta(*this), comm);
  const auto n_all = static_cast<std::size_t>(comm.sum(static_cast<std::int64_t>(ps_.n_owned())));
  std::string err;
  if (comm.root()) {  // the XDMF series is the root's (open_run_dir_files)
    try {
      xdmf_->add(rel, t_, n_all, ps_);
      xdmf_->write();
    } catch (const std::exception& e) {
      err = e.what();
    }
  }
  if (const std::string first = comm.agree_failure(err); !first.empty())
    throw RuntimeFailure(first);
  ++snapshot_index_;
  log(fmt::format("snapshot {} at t = {:.6g} us (step {})", rel, t_, step_));
}

void Simulation::write_checkpoint_file(const std::string& path) {
  // Run-wide values (run_wide.hpp): sums of the ranks' parts, minima of the health figures.
  const par::Comm& comm = par::Comm::world();
  const Totals initial = sum_over(comm, initial_);
  const RemovedLedger removed = sum_over(comm, removed_);
  const Vec3 wall = sum_over(comm, wall_impulse_);
  std::vector<double> min_energy = min_energy_;
  comm.min_in_place(min_energy);
  CheckpointState st;
  st.scalars = {{"time", t_},
                {"dt", dt_},
                {"dt_vote_prev", dt_vote_prev_},
                {"next_every", next_every_},
                {"next_ckpt_time", next_ckpt_time_},
                {"initial_mass", initial.mass},
                {"initial_px", initial.momentum.x},
                {"initial_py", initial.momentum.y},
                {"initial_pz", initial.momentum.z},
                {"initial_kinetic", initial.kinetic},
                {"initial_internal", initial.internal},
                {"removed_mass", removed.removed.mass},
                {"removed_px", removed.removed.momentum.x},
                {"removed_py", removed.removed.momentum.y},
                {"removed_pz", removed.removed.momentum.z},
                {"removed_kinetic", removed.removed.kinetic},
                {"removed_internal", removed.removed.internal},
                {"wall_ix", wall.x},
                {"wall_iy", wall.y},
                {"wall_iz", wall.z},
                {"min_pair_ratio", comm.min(min_pair_ratio_)}};
  for (std::size_t k = 0; k < min_energy_.size(); ++k)
    st.scalars[fmt::format("min_energy_{}", k)] = min_energy[k];
  st.integers = {{"step", step_},
                 {"snapshot_index", static_cast<std::int64_t>(snapshot_index_)},
                 {"next_time_index", static_cast<std::int64_t>(next_time_index_)},
                 {"particles_initial", comm.sum(static_cast<std::int64_t>(particles_initial_))},
                 {"removed_count", removed.count},
                 {"removed_escaped", removed.escaped},
                 {"pairs_total", comm.sum(pairs_total_)},
                 {"threads", omp_get_max_threads()}};
  // The length probes.csv is cut to on restart; none where the run writes no probes.csv.
  if (const std::int64_t b = probes_csv_bytes_now(comm); b >= 0)
    st.integers["probes_csv_bytes"] = b;
  if (comm.is_mpi()) st.integers["ranks"] = comm.size();
  // Replicated state, the same on every rank (probes and detonators are chosen over all ranks,
  // the vote's limiter broadcast); the file takes rank 0's.
  st.strings = {{"probes", probes_.save_state()},
                {"vote_limiter", vote_.limiter},
                {"detonators", detonator_state()}};
  // The checkpoint holds the list's build state (position_build, smoothing_length_build), from
  // which the restarted run rebuilds the same list (restore_list): no forced rebuild here.
  write_checkpoint(path, ps_, make_meta(*this), st, comm);
  last_checkpoint_ = path;
}

void Simulation::initialize_from_checkpoint(const std::string& path) {
  // Under MPI each rank reads a slab of the rows: its own when the writer had as many ranks, else
  // an even split that the decomposition migrates to the owners.
  const par::Comm& comm = par::Comm::world();
  // A signal stops the setup between its phases (exit 3, the run directory untouched but for
  // log.txt and summary.json); decided together, so that no rank waits in a collective.
  auto stop_if_interrupted = [&](const char* where) {
    if (const auto sig = comm.max(std::int64_t{interrupt_signal()}); sig != 0)
      throw Interrupted(static_cast<int>(sig), where);
  };
  stop_if_interrupted("the restart setup (reading the deck)");
  LoadedCheckpoint ck = read_checkpoint(path, ps_, comm);
  stop_if_interrupted("the restart setup (reading the checkpoint)");
  // Every rank checks its own rows; a refusal on one is the refusal of all.
  std::string bad;
  try {
    std::vector<std::string> names;
    for (const auto& m : cfg_.materials) names.push_back(m.def.name);
    validate_checkpoint(path, ps_, ck, names, cfg_.run.t_end);
  } catch (const InputError& e) {
    bad = e.what();
  }
  if (const std::string first = comm.agree_failure(bad); !first.empty()) throw InputError(first);
  stop_if_interrupted("the restart setup (validating the checkpoint)");
  for (int k : ck.defaulted) {
    const std::string_view name = kFieldTable[k].name;
    // Without lighting times a programmed burn would never burn: no default for it.
    for (std::size_t m = 0; m < programmed_.size(); ++m)
      if (programmed_[m] && k == F::lighting_time.index)
        throw InputError(fmt::format(
            "{}: checkpoint lacks dataset /particles/{}, which the programmed burn of material "
            "'{}' needs",
            path, name, cfg_.materials[m].def.name));
    const std::string note = fmt::format(
        "note: {} lacks /particles/{} (an older checkpoint): every particle starts "
        "with {} (docs/architecture.md section 8)",
        path, name, *io_detail::checkpoint_default(k));
    fmt::print(stderr, "{}\n", note);
    log(note);
  }
  // The state strings are parsed strictly; their errors name the file and the entry.
  auto parse = [&](const char* key, const auto& load) {
    const auto it = ck.state.strings.find(key);
    if (it == ck.state.strings.end()) return;
    try {
      load(it->second);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: /state/strings/{}: {}", path, key, e.what()));
    }
  };
  const auto& s = ck.state.scalars;
  const auto& n = ck.state.integers;
  auto S = [&](const char* k) {
    auto it = s.find(k);
    if (it == s.end()) throw InputError(fmt::format("{}: checkpoint lacks state '{}'", path, k));
    return it->second;
  };
  auto I = [&](const char* k) {
    auto it = n.find(k);
    if (it == n.end()) throw InputError(fmt::format("{}: checkpoint lacks state '{}'", path, k));
    return it->second;
  };
  t_ = S("time");
  dt_ = S("dt");
  dt_vote_prev_ = S("dt_vote_prev");
  next_every_ = S("next_every");
  next_ckpt_time_ = S("next_ckpt_time");
  initial_ = {S("initial_mass"),
              {S("initial_px"), S("initial_py"), S("initial_pz")},
              S("initial_kinetic"),
              S("initial_internal")};
  removed_.removed = {S("removed_mass"),
                      {S("removed_px"), S("removed_py"), S("removed_pz")},
                      S("removed_kinetic"),
                      S("removed_internal")};
  // Health figures (absent in older checkpoints: they restart from here).
  auto opt = [&](const std::string& k, double d) {
    auto it = s.find(k);
    return it == s.end() ? d : it->second;
  };
  wall_impulse_ = {opt("wall_ix", 0), opt("wall_iy", 0), opt("wall_iz", 0)};
  min_pair_ratio_ = opt("min_pair_ratio", 1e300);
  min_energy_.assign(materials_.size(), 1e300);
  for (std::size_t k = 0; k < min_energy_.size(); ++k)
    min_energy_[k] = opt(fmt::format("min_energy_{}", k), 1e300);
  step_ = I("step");
  snapshot_index_ = static_cast<std::size_t>(I("snapshot_index"));
  next_time_index_ = static_cast<std::size_t>(I("next_time_index"));
  particles_initial_ = static_cast<std::size_t>(I("particles_initial"));
  removed_.count = I("removed_count");
  // Checkpoints written before run.escape_radius existed hold no escaped count: none escaped.
  if (auto it = n.find("removed_escaped"); it != n.end()) removed_.escaped = it->second;
  pairs_total_ = I("pairs_total");
  if (!comm.root()) {  // the root holds the run-wide sums (run_wide.hpp)
    initial_ = {};
    removed_ = {};
    wall_impulse_ = {};
    particles_initial_ = 0;
    pairs_total_ = 0;
  }
  I("threads");  // required; open_run_dir compares it with this run's thread count
  if (auto it = n.find("probes_csv_bytes"); it != n.end()) probes_csv_bytes_ = it->second;
  for (const auto& m : materials_)
    for (int f : m->required_fields()) ps_.enable(f);
  init_probes();
  parse("probes", [&](const std::string& s) { probes_.load_state(s); });
  vote_.dt = dt_;
  det_records_.assign(cfg_.detonators.size(), {});
  parse("detonators", [&](const std::string& s) { load_detonator_state(s); });
  if (auto it = ck.state.strings.find("vote_limiter"); it != ck.state.strings.end())
    vote_.limiter = it->second;
  if (comm.is_mpi()) {
    // The rows to their owners under a fresh decomposition (any writer's rank count), then a
    // rebuild at the checkpoint's positions: the continuation differs from the uninterrupted run
    // by round-off (the order of sums) and by the rebuild schedule (docs/parallel.md, I/O).
    distribute_restart();
    rebuild();
  } else {
    // Same list as the writing run; a checkpoint without build state forces a rebuild.
    force_rebuild_ = !restore_list();
    if (force_rebuild_) find_ranges();  // valid for the steps before that rebuild (removal)
  }
  last_checkpoint_ = path;  // named by a failure before this run writes its own
  stop_if_interrupted("the restart setup (rebuilding the neighbour list)");
}

double Simulation::next_output_time() const {
  double t = cfg_.run.t_end;
  const auto& o = cfg_.output;
  if (next_time_index_ < o.snapshot_times.size())
    t = std::min(t, o.snapshot_times[next_time_index_]);
  if (o.snapshot_every > 0) t = std::min(t, next_every_);
  if (o.checkpoint_every > 0) t = std::min(t, next_ckpt_time_);
  return t;
}

std::int64_t Simulation::probes_csv_bytes_now(const par::Comm& comm) {
  // The root's file; a failure to sync it is every rank's.
  std::int64_t n = -1;
  std::string err;
  try {
    n = sync_probes_csv();
  } catch (const RuntimeFailure& e) {
    err = e.what();
  }
  if (const std::string first = comm.agree_failure(err); !first.empty())
    throw RuntimeFailure(first);
  return comm.max(n);
}

std::int64_t Simulation::sync_probes_csv() {
  if (!probes_csv_.is_open()) return -1;
  const fs::path p = fs::path(out_dir_) / "probes.csv";
  probes_csv_.flush();
  if (!probes_csv_ || !fsync_path(p.string()))
    throw RuntimeFailure(fmt::format("cannot write {} ({})", p.string(), std::strerror(errno)));
  std::error_code ec;
  const auto n = fs::file_size(p, ec);
  return ec ? -1 : static_cast<std::int64_t>(n);
}

std::string read_deck_from_file(const std::string& h5_path) {
  const h5::File f = h5::File::open_read(h5_path);
  if (!f.has_attr(f.root(), "deck"))
    throw InputError(
        fmt::format("{}: not a csph snapshot or checkpoint (no deck attribute)", h5_path));
  return f.read_attr_string(f.root(), "deck");
}

}  // namespace csph
