// Plate-impact throughput benchmark with the ceramic model (design.md section 7: benchmarks print
// throughput, they are not timed tests). The problem is a plate-impact deck of the
// decks/plate_impact_b4c_*.toml family (Cu flyer, B4C target with the johnson_holmquist strength
// model, LiF window, periodic slab), loaded from its file with optional --set overrides, then
// initialised and stepped S times through the public API; nothing is written to disk.
//
//   bench_plate_impact DECK [--steps S] [--threads T] [--set key=value ...]
//
// Prints particle-steps/s (wall, per core, from the median step, per CPU-second), neighbours per
// particle, the phase split, and a final RESULT line.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "csph/core/timer.hpp"
#include "csph/io/deck.hpp"
#include "csph/simulation/simulation.hpp"

namespace {

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_plate_impact DECK [--steps S] [--threads T] [--set k=v]\n");
    return 2;
  }
  const std::string deck = argv[1];
  long steps = 200;
  int threads = 0;
  std::vector<std::string> sets = {"output.checkpoint_every_minutes=0"};
  for (int k = 2; k + 1 < argc; k += 2) {
    const std::string o = argv[k], v = argv[k + 1];
    if (o == "--steps")
      steps = std::atol(v.c_str());
    else if (o == "--threads")
      threads = std::atoi(v.c_str());
    else if (o == "--set")
      sets.push_back(v);
    else {
      std::fprintf(stderr, "bench_plate_impact: unknown option %s\n", o.c_str());
      return 2;
    }
  }
  if (threads > 0) omp_set_num_threads(threads);
  threads = omp_get_max_threads();
  csph::SimulationConfig cfg = csph::load_deck(deck, sets);
  csph::Simulation sim(cfg);
  const double t0 = csph::wall_seconds();
  sim.initialize();
  const double t_init = csph::wall_seconds() - t0;
  const auto ph0 = sim.timer().seconds();
  const std::int64_t pairs0 = sim.interacting_pairs();
  std::vector<double> step_wall;
  const double cpu1 = bench::cpu_seconds(), t1 = csph::wall_seconds();
  for (long s = 0; s < steps; ++s) {
    const double ts = csph::wall_seconds();
    sim.step();
    step_wall.push_back(csph::wall_seconds() - ts);
  }
  const double wall = csph::wall_seconds() - t1, cpu = bench::cpu_seconds() - cpu1;
  std::sort(step_wall.begin(), step_wall.end());
  const double nd = static_cast<double>(sim.particles().n_owned()), sd = static_cast<double>(steps);
  const double med = step_wall[step_wall.size() / 2];
  const double ngb = 2.0 * static_cast<double>(sim.interacting_pairs() - pairs0) / sd / nd;
  fmt::print("deck: {}\nparticles: {}\nthreads: {}\nsteps: {} (t = {:.4g} us)\n", deck,
             sim.particles().n_owned(), threads, steps, sim.time());
  fmt::print("initialize: {:.3f} s\nwall: {:.3f} s, cpu: {:.3f} s ({:.2f} cores busy)\n", t_init,
             wall, cpu, cpu / wall);
  fmt::print(
      "particle-steps/s: {:.4g}; per core {:.4g}; per core from the median step {:.4g}; "
      "per cpu-second {:.4g}\n",
      nd * sd / wall, nd * sd / wall / threads, nd / med / threads, nd * sd / cpu);
  fmt::print("neighbours per particle (interacting): {:.2f}\n", ngb);
  const auto& names = sim.timer().names();
  const auto& secs = sim.timer().seconds();
  for (std::size_t k = 0; k < names.size(); ++k)
    fmt::print("  {:<12} {:8.3f} s\n", names[k], secs[k] - (k < ph0.size() ? ph0[k] : 0.0));
  fmt::print("state hash (position, velocity, density, energy, S bits): {:016x}\n",
             bench::state_hash(sim.particles()));
  fmt::print(
      "RESULT particles={} threads={} steps={} wall_s={:.3f} psteps_per_s_core={:.4g} "
      "psteps_per_s_core_median={:.4g} psteps_per_cpu_s={:.4g} neighbours={:.2f}\n",
      sim.particles().n_owned(), threads, steps, wall, nd * sd / wall / threads, nd / med / threads,
      nd * sd / cpu, ngb);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_plate_impact: %s\n", ex.what());
    return 2;
  }
}
