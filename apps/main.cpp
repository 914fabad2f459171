// The csph command (design.md section 4): run, check, pack, restart, materials, analyze, sweep.
// Exit status: 0 done; 1 bad input (nothing run); 2 runtime failure; 3 interrupted.
#include <fmt/format.h>
#include <malloc.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <new>

#include "csph/analysis/analyze_run.hpp"
#include "csph/core/interrupt.hpp"
#include "csph/io/deck.hpp"
#include "csph/io/hdf5_file.hpp"
#include "csph/materials/eos.hpp"
#include "csph/materials/library.hpp"
#include "csph/materials/strength.hpp"
#include "csph/parallel/comm.hpp"
#include "csph/setup/estimate.hpp"
#include "csph/simulation/packing_report.hpp"
#include "csph/simulation/run_dir.hpp"
#include "csph/simulation/simulation.hpp"
#include "csph/version.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using namespace csph;

namespace {

constexpr int kMaxThreads = 4096;

int status_code(RunStatus s) {
  switch (s) {
    case RunStatus::completed:
      return 0;
    case RunStatus::failed:
      return 2;
    case RunStatus::interrupted:
      return 3;
  }
  return 2;
}

void print_materials() {
  // One listing for every model family: name, description, reference, parameters.
  auto models = [](const char* title, const auto& registry) {
    fmt::print("{}:\n", title);
    for (const auto& e : registry) {
      fmt::print("  {:<16} {}  [{}]\n", e.name, e.description, e.reference);
      for (const auto& p : e.params)
        fmt::print(
            "      {:<14} {:<8} {}{}\n", p.name, p.unit, p.description,
            p.default_value ? fmt::format(" (default {})", *p.default_value) : " (required)");
    }
  };
  models("EOS models (materials.NAME.eos)", eos_registry());
  fmt::print("\n");
  models("Strength models (materials.NAME.strength; \"none\": a fluid)", strength_registry());
  fmt::print("\nParameters every material accepts (whatever its EOS):\n");
  for (const auto& p : common_param_specs())
    fmt::print("      {:<21} {:<4} {} (default {})\n", p.name, p.unit, p.description,
               p.default_value.value_or(0.0));
  fmt::print("\nLibrary sets (materials.NAME.library):\n");
  for (const auto& s : material_library()) {
    std::string ps;
    for (const auto& [k, v] : s.params) ps += fmt::format(" {}={}", k, v);
    const std::string st = library_default_strength(s.name);
    fmt::print("  {:<16} {} ({}):{}\n      strength: {}\n      source: {}\n", s.name, s.description,
               s.eos, ps,
               st.empty() ? std::string("none (a fluid unless the deck sets strength)")
                          : st + " with the set's strength parameters below (default; "
                                 "strength = \"none\" for a fluid)",
               s.source);
  }
  fmt::print(
      "\nLibrary strength sets (the set's strength when the deck names the set without "
      "`strength`, or sets strength = MODEL):\n");
  for (const auto& s : strength_library()) {
    std::string ps;
    for (const auto& [k, v] : s.params) ps += fmt::format(" {}={}", k, v);
    fmt::print("  {:<16} {}:{}\n      source: {}\n", s.set, s.model, ps, s.source);
  }
}

// Particle count of the deck's bodies as clipped, in floating point: a tiny spacing must not
// overflow.
double particle_estimate(const SimulationConfig& cfg) {
  double n = 0;
  for (const auto& b : cfg.bodies)
    n += body_volume(b, cfg.boundaries) / (b.spacing * b.spacing * b.spacing);
  return n;
}

// The model actually run: clipped points per body (relaxed from the cache, or relaxed now when
// `relax`), the deck errors found on them, and the packing metrics.
void report_model(const SimulationConfig& cfg, bool relax) {
  ModelOptions opt = model_options(cfg);
  opt.relax = relax;
  const Model m = build_model(cfg.bodies, cfg.boundaries, opt);
  for (const auto& l : packing_report(cfg, m)) fmt::print(stderr, "{}\n", l);
  if (m.any_relaxed && !m.relaxed_done)
    fmt::print(stderr,
               "packing: the relaxed bodies are not in the cache ({}): `csph pack {}` "
               "makes them (the run does it too)\n",
               m.cache_file.empty() ? "cache off" : m.cache_file, cfg.deck_path);
}

void check_memory(const SimulationConfig& cfg) {
  const double n = particle_estimate(cfg);
  const double need = n * 700.0;  // fields + neighbour list + per-thread buffers, measured ~500
  const double have = static_cast<double>(available_memory_bytes());
  if (!(n < 1e15) || (have > 0 && need > have))
    throw InputError(fmt::format(
        "{}: the bodies make about {:.3g} particles, needing about {:.3g} GiB; this machine has "
        "{:.1f} GiB available. Increase the spacing.",
        cfg.deck_path, n, need / 1073741824.0, have / 1073741824.0));
}

// The run directory must be creatable and writable before anything runs, so that bad input
// exits with status 1 and creates nothing: DIR itself if it exists, else its nearest existing
// ancestor, must be a writable directory.
void check_output_dir(const std::string& out) {
  if (out.empty()) throw InputError("the output directory (-o) is empty");
  std::error_code ec;
  const fs::path dir = fs::absolute(out, ec);
  if (ec) throw InputError(fmt::format("output directory '{}': {}", out, ec.message()));
  fs::path q = dir;
  while (!fs::exists(q, ec) && q.has_parent_path() && q.parent_path() != q) q = q.parent_path();
  if (!fs::is_directory(q, ec))
    throw InputError(fmt::format("output directory '{}' cannot be created: '{}' is not a directory",
                                 out, q.string()));
  if (access(q.c_str(), W_OK | X_OK) != 0)
    throw InputError(fmt::format("output directory '{}' cannot be {}: '{}': {}", out,
                                 q == dir ? "written" : "created", q.string(),
                                 std::strerror(errno)));
}

// Default run directory of a restart: the one whose checkpoints/ folder holds the file.
std::string restart_dir(const std::string& ckpt) {
  const fs::path parent = fs::absolute(ckpt).parent_path();
  if (parent.filename() != "checkpoints")
    throw InputError(fmt::format(
        "checkpoint '{}' is not in a run directory's checkpoints/ folder; give the run directory "
        "with -o",
        ckpt));
  return parent.parent_path().string();
}

// Before a long run: the outputs' size (E141) against the free space, a warning only (the
// estimate assumes every file holds every field of every particle).
void warn_free_space(const SimulationConfig& cfg, const Simulation& sim, const std::string& out) {
  const double need =
      estimate_output_bytes(cfg, static_cast<double>(sim.particles().n_owned()),
                            static_cast<double>(sim.particles().bytes_per_particle()));
  const double have = free_bytes(out);
  if (have >= 0 && need > have && par::Comm::world().root())
    fmt::print(stderr,
               "warning: the run's snapshots and checkpoints need about {:.3g} GB (E141), the file "
               "system of '{}' has {:.3g} GB free\n",
               need / 1e9, out, have / 1e9);
}

std::string out_of_memory(const char* phase, const SimulationConfig* cfg) {
  if (cfg == nullptr) return fmt::format("out of memory while {}", phase);
  const double n = particle_estimate(*cfg);
  rlimit as{};
  const bool limited = getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY;
  return fmt::format(
      "out of memory while {}: the bodies make about {:.3g} particles, needing about {:.3g} GiB "
      "(700 B/particle); {:.1f} GiB available{}. Increase the spacing or use a larger machine.",
      phase, n, n * 700.0 / 1073741824.0,
      static_cast<double>(available_memory_bytes()) / 1073741824.0,
      limited ? fmt::format(", address space limited to {:.3g} GiB (ulimit -v)",
                            static_cast<double>(as.rlim_cur) / 1073741824.0)
              : std::string());
}

// A fresh run or a restart into out: the directory's lock (held until the process ends), the
// earlier run's outputs cleared for a fresh run, the setup interruptible (exit 3 with log.txt and
// summary.json "interrupted").
int run_in_dir(Simulation& sim, const std::string& out, bool fresh, const char*& phase,
               const std::function<void()>& init);

int run_or_restart(Simulation& sim, const std::string& out, bool fresh,
                   const std::function<void()>& init) {
  const char* phase = "taking the run directory";
  try {
    return run_in_dir(sim, out, fresh, phase, init);
  } catch (const std::bad_alloc&) {
    throw RuntimeFailure(out_of_memory(phase, &sim.config()));
  }
}

int run_in_dir(Simulation& sim, const std::string& out, bool fresh, const char*& phase,
               const std::function<void()>& init) {
  std::error_code ec;
  const bool existed = fs::exists(out, ec);
  const RunDirLock lock = RunDirLock::acquire(out);
  phase = "setting up the particles";
  // The earlier run's outputs go once this run writes its own: bad input found in the setup
  // (exit 1) leaves the directory as it was, and one this command created is removed.
  try {
    init();
  } catch (const InputError&) {
    if (!existed && par::Comm::world().root()) fs::remove_all(out, ec);
    throw;
  } catch (const RuntimeFailure& e) {
    if (fresh) {
      clear_run_outputs(out);
      sim.record_failure_at_start(out, e.what());
    }
    throw;
  } catch (const Interrupted& e) {
    fmt::print(stderr, "{}\n", e.what());
    try {
      if (fresh) clear_run_outputs(out);
      sim.record_interrupt_at_start(out, e.what(), !fresh);
    } catch (const std::exception& w) {
      fmt::print(stderr, "error: {}\n", w.what());
      return 2;
    }
    return 3;
  }
  if (fresh) clear_run_outputs(out);
  warn_free_space(sim.config(), sim, out);
  phase = "running the steps";
  return status_code(sim.run(out));
}

}  // namespace

int cli_main(int argc, char** argv) {
  // Large blocks (the neighbour rebuild's temporaries) get their own mappings and go back to the
  // OS when freed, rather than staying on the heap: resident 779 -> 670 B/particle at 10^6
  // (docs/performance.md section 3.0). The default threshold is dynamic and grows to 32 MB.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  CLI::App app{fmt::format("csph {}: 3-D contact-SPH shock physics", build::version)};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("csph {} (git {})", build::version, build::git));

  std::string deck, out, ckpt;
  std::vector<std::string> sets;
  int threads = 0;

  auto* run = app.add_subcommand("run", "run a deck");
  run->add_option("deck", deck, "deck file (TOML)")->required();
  auto* run_out = run->add_option("-o,--output", out, "run directory (default: runs/<deck name>)");
  run->add_option("--set", sets, "override a deck key: key.path=value")->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: all)");

  auto* check = app.add_subcommand("check", "parse and validate a deck, print the resolved deck");
  check->add_option("deck", deck, "deck file (TOML)")->required();
  check->add_option("--set", sets, "override a deck key: key.path=value")->take_all();

  auto* pack = app.add_subcommand(
      "pack", "relax the bodies with packing = \"relaxed\", cache the packing, print metrics");
  pack->add_option("deck", deck, "deck file (TOML)")->required();
  pack->add_option("--set", sets, "override a deck key: key.path=value")->take_all();
  pack->add_option("--threads", threads, "OpenMP threads (default: all)");

  auto* restart = app.add_subcommand("restart", "continue a run from a checkpoint");
  restart->add_option("checkpoint", ckpt, "checkpoint file (DIR/checkpoints/ckpt_NNNNNN.h5)")
      ->required();
  auto* restart_out =
      restart->add_option("-o,--output", out, "run directory (default: the checkpoint's)");
  restart->add_option("--set", sets, "override a deck key: key.path=value")->take_all();
  restart->add_option("--threads", threads, "OpenMP threads (default: all)");

  app.add_subcommand("materials", "list models and library parameter sets, with sources");

  sweep::Options sw;
  auto* sweep_cmd = app.add_subcommand("sweep", "run a deck once per value of one or more keys");
  sweep_cmd->add_option("deck", sw.deck, "deck file (TOML)")->required();
  sweep_cmd->add_option("--vary", sw.vary, "key.path=V1,V2,... (repeat for a product)")
      ->required()
      ->take_all();
  sweep_cmd->add_option("-j,--jobs", sw.jobs, "runs at a time (default 1)");
  sweep_cmd->add_option("-o,--output", sw.out, "parent directory (default: runs/<deck>_sweep)");
  sweep_cmd->add_option("--set", sw.sets, "override a deck key in every run")->take_all();
  sweep_cmd->add_option("--threads", sw.threads, "threads per run (default: cores / jobs)");

  analysis::AnalyzeOptions an;
  auto* analyze = app.add_subcommand(
      "analyze", "slices, angular profiles, boundaries, radiographs of a run (docs/analysis.md)");
  analyze->add_option("run_dir", an.run_dir, "run directory (holding snapshots/)")->required();
  analyze->add_option("--compare", an.compare, "further run directories: Fig. 5 side by side")
      ->take_all();
  analyze->add_option("-o,--output", an.out_dir, "output directory (default: RUN_DIR)");
  analyze->add_option("--width", an.slice_width, "meridian slice width, mm (default 5)");
  analyze->add_option("--cell", an.cell, "map cell size, mm (default 0.5)");
  bool no_plot = false;
  analyze->add_flag("--no-plot", no_plot, "write the data only, no figures");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }

  const char* phase = "reading the deck";
  try {
    if (app.got_subcommand("materials")) {
      print_materials();
      return 0;
    }
    if (app.got_subcommand("analyze")) {
      an.plot = !no_plot;
      analysis::analyze(an);
      return 0;
    }
    if ((run_out->count() > 0 || restart_out->count() > 0) && out.empty())
      throw InputError("the output directory (-o) is empty");
    // OpenMP itself crashes at ~10^5 threads; nothing here uses more than a few hundred.
    if (threads < 0 || threads > kMaxThreads)
      throw InputError(fmt::format("--threads {}: must be in [0, {}]", threads, kMaxThreads));
    if (threads > 0) omp_set_num_threads(threads);
    if (app.got_subcommand("sweep")) {
      std::error_code ec;
      sw.exe = fs::read_symlink("/proc/self/exe", ec).string();
      if (ec) sw.exe = argv[0];
      return sweep::run(sw);
    }
    if (app.got_subcommand("check")) {
      const SimulationConfig cfg = load_deck(deck, sets);
      check_memory(cfg);
      report_model(cfg, false);
      fmt::print("{}", cfg.resolved_toml);
      fmt::print(stderr, "{}: ok\n", deck);
      return 0;
    }
    if (app.got_subcommand("pack")) {
      const InterruptGuard interrupts;  // a signal from here on: exit 3 (check, analyze: default)
      SimulationConfig cfg = load_deck(deck, sets);
      if (cfg.run.threads > 0 && threads == 0) omp_set_num_threads(cfg.run.threads);
      check_memory(cfg);
      report_model(cfg, true);
      return 0;
    }
    if (app.got_subcommand("run")) {
      const InterruptGuard interrupts;  // a signal from here on: exit 3 (check, analyze: default)
      SimulationConfig cfg = load_deck(deck, sets);
      if (cfg.run.threads > 0 && threads == 0) omp_set_num_threads(cfg.run.threads);
      check_memory(cfg);
      if (out.empty()) out = (fs::path("runs") / fs::path(deck).stem()).string();
      check_output_dir(out);
      Simulation sim(std::move(cfg));
      return run_or_restart(sim, out, true, [&] { sim.initialize(); });
    }
    if (app.got_subcommand("restart")) {
      const InterruptGuard interrupts;  // a signal from here on: exit 3 (check, analyze: default)
      if (!fs::is_regular_file(ckpt))
        throw InputError(fmt::format("checkpoint '{}' does not exist or is not a file", ckpt));
      for (const auto& s : sets) check_restart_set(s);
      const std::string deck_text = read_deck_from_file(ckpt);
      SimulationConfig cfg = parse_deck(deck_text, ckpt + ":deck", sets);
      if (cfg.run.threads > 0 && threads == 0) omp_set_num_threads(cfg.run.threads);
      if (out.empty()) out = restart_dir(ckpt);
      check_output_dir(out);
      Simulation sim(std::move(cfg));
      return run_or_restart(sim, out, false, [&] { sim.initialize_from_checkpoint(ckpt); });
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const RuntimeFailure& e) {
    fmt::print(stderr, "runtime failure: {}\n", e.what());
    return 2;
  } catch (const Interrupted& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "runtime failure: {}\n", out_of_memory(phase, nullptr));
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 2;
  }
  return 0;
}

int main(int argc, char** argv) {
  // HDF5 is closed below, not by its exit handler (hdf5_file.hpp: after a failed write it would
  // crash). A file-size limit (ulimit -f) then fails a write with EFBIG, reported as a runtime
  // failure with exit 2, instead of killing the process with SIGXFSZ.
  h5::library_init();
  std::signal(SIGXFSZ, SIG_IGN);
  // MPI only under a launcher (parallel/comm.hpp): `csph` alone makes no MPI call.
  par::Comm::init(&argc, &argv);
  const int rc = cli_main(argc, argv);
  h5::library_close();
  par::Comm::finalize();
  return rc;
}
