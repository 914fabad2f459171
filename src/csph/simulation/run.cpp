// The run driver: output schedule, checkpoints, signals, progress line, log and summary.
#include <fmt/format.h>
#include <omp.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csph/io/checkpoint.hpp"
#include "csph/io/hdf5_file.hpp"
#include "csph/io/snapshot.hpp"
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
  if (!comm_.root()) return;  // the log is the root's
  if (log_.is_open())
    log_ << line << '\n' << std::flush;
  else
    pending_log_.push_back(line);  // before run() opens the log (e.g. detonators at t = 0)
}

void Simulation::open_run_dir(const std::string& dir, bool restarting) {
  out_dir_ = dir;
  if (!comm_.root())
    return;  // files of a distributed run: the root's (parallel I/O: docs/parallel.md)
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
  { std::ofstream(fs::path(dir) / "used_deck.toml") << cfg_.resolved_toml; }
  const fs::path pcsv = fs::path(dir) / "probes.csv";
  if (restarting) {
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
  log(fmt::format("threads: {}  ranks: {}  particles: {}  bytes/particle (fields): {}",
                  omp_get_max_threads(), comm_.size(), particles_global(),
                  ps_.bytes_per_particle()));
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
  const int ck_threads = checkpoint_threads(last_checkpoint_);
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
  static const int ph = timer_.phase("output");
  PhaseTimer::Scope s(timer_, ph);
  update_materials();   // p, c, T consistent with the corrected state
  if (!comm_.root()) {  // until parallel HDF5 output: the root's particles only
    ++snapshot_index_;
    return;
  }
  const std::string rel = fmt::format("snapshots/snap_{:06}.h5", snapshot_index_);
  write_snapshot((fs::path(out_dir_) / rel).string(), ps_, make_meta(*this));
  xdmf_->add(rel, t_, ps_.n_owned(), ps_);
  xdmf_->write();
  ++snapshot_index_;
  log(fmt::format("snapshot {} at t = {:.6g} us (step {})", rel, t_, step_));
}

void Simulation::write_checkpoint_file(const std::string& path) {
  CheckpointState st;
  st.scalars = {{"time", t_},
                {"dt", dt_},
                {"dt_vote_prev", dt_vote_prev_},
                {"next_every", next_every_},
                {"next_ckpt_time", next_ckpt_time_},
                {"initial_mass", initial_.mass},
                {"initial_px", initial_.momentum.x},
                {"initial_py", initial_.momentum.y},
                {"initial_pz", initial_.momentum.z},
                {"initial_kinetic", initial_.kinetic},
                {"initial_internal", initial_.internal},
                {"removed_mass", removed_.removed.mass},
                {"removed_px", removed_.removed.momentum.x},
                {"removed_py", removed_.removed.momentum.y},
                {"removed_pz", removed_.removed.momentum.z},
                {"removed_kinetic", removed_.removed.kinetic},
                {"removed_internal", removed_.removed.internal},
                {"wall_ix", wall_impulse_.x},
                {"wall_iy", wall_impulse_.y},
                {"wall_iz", wall_impulse_.z},
                {"min_pair_ratio", min_pair_ratio_}};
  for (std::size_t k = 0; k < min_energy_.size(); ++k)
    st.scalars[fmt::format("min_energy_{}", k)] = min_energy_[k];
  st.integers = {{"step", step_},
                 {"snapshot_index", static_cast<std::int64_t>(snapshot_index_)},
                 {"next_time_index", static_cast<std::int64_t>(next_time_index_)},
                 {"particles_initial", static_cast<std::int64_t>(particles_initial_)},
                 {"removed_count", removed_.count},
                 {"removed_escaped", removed_.escaped},
                 {"pairs_total", pairs_total_},
                 {"threads", omp_get_max_threads()}};
  st.strings = {{"probes", probes_.save_state()},
                {"vote_limiter", vote_.limiter},
                {"detonators", detonator_state()}};
  // The checkpoint holds the list's build state (position_build, smoothing_length_build), from
  // which the restarted run rebuilds the same list (restore_list): no forced rebuild here.
  if (comm_.root()) write_checkpoint(path, ps_, make_meta(*this), st);  // until parallel HDF5
  last_checkpoint_ = path;
}

void Simulation::initialize_from_checkpoint(const std::string& path) {
  LoadedCheckpoint ck = read_checkpoint(path, ps_);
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
  I("threads");  // required; open_run_dir compares it with this run's thread count
  for (const auto& m : materials_)
    for (int f : m->required_fields()) ps_.enable(f);
  init_probes();
  if (auto it = ck.state.strings.find("probes"); it != ck.state.strings.end())
    probes_.load_state(it->second);
  vote_.dt = dt_;
  det_records_.assign(cfg_.detonators.size(), {});
  if (auto it = ck.state.strings.find("detonators"); it != ck.state.strings.end())
    load_detonator_state(it->second);
  if (auto it = ck.state.strings.find("vote_limiter"); it != ck.state.strings.end())
    vote_.limiter = it->second;
  // Same list as the writing run; a checkpoint without build state forces a rebuild.
  force_rebuild_ = !restore_list();
  if (force_rebuild_) find_ranges();  // valid for the steps before that rebuild (removal)
  last_checkpoint_ = path;            // named by a failure before this run writes its own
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

std::string read_deck_from_file(const std::string& h5_path) {
  const h5::File f = h5::File::open_read(h5_path);
  if (!f.has_attr(f.root(), "deck"))
    throw InputError(
        fmt::format("{}: not a csph snapshot or checkpoint (no deck attribute)", h5_path));
  return f.read_attr_string(f.root(), "deck");
}

}  // namespace csph
