// Hydro throughput benchmark (design.md section 7: benchmarks print throughput, they are not
// timed tests; the numbers go into docs/performance.md with machine and date).
//
// The problem: a periodic unit cube (1 mm) of ideal gas (gamma 1.4, rho 1 g/cm^3, p 0.1 GPa) on
// a cubic lattice of n^3 particles, with a kernel-weighted energy deposit in a central sphere of
// radius 0.15 mm. The deposit raises the central pressure about 20-fold, so a blast wave runs
// out: the Riemann solver sees real jumps and the neighbour list is rebuilt by its own criterion
// (not forced). h_factor 1.2 with the Wendland C2 kernel gives ~56 neighbours per particle.
// Everything is built through the public API (an embedded deck through csph::parse_deck, then
// csph::Simulation::initialize() and step()); nothing is written to disk.
//
//   bench_hydro [--particles N] [--steps S] [--threads T] [--reconstruction muscl|none]
//               [--riemann dukowicz|acoustic] [--energy J] [--skin S]
//               [--kernel-correction on|off]
//
// A plain main (no Google Benchmark harness): one fixed run, printed as "key: value" lines and a
// final "RESULT" line that is easy to collect into a table.
#include <fmt/format.h>
#include <malloc.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "csph/core/timer.hpp"
#include "csph/io/deck.hpp"
#include "csph/simulation/simulation.hpp"
#include "csph/version.hpp"

namespace {

struct Args {
  long particles = 1000000;
  long steps = 20;
  int threads = 0;  // 0: OpenMP default
  std::string reconstruction = "muscl";
  std::string riemann = "dukowicz";
  double energy = 0.005;          // J (mg mm^2/us^2) into the central sphere
  double skin = 0.1;              // run.neighbor_skin (the deck default)
  bool kernel_correction = true;  // run.kernel_correction (the deck default)
};

[[noreturn]] void usage(const char* prog, const std::string& why) {
  std::fprintf(stderr,
               "%s\nusage: %s [--particles N] [--steps S] [--threads T] "
               "[--reconstruction muscl|none] [--riemann dukowicz|acoustic] [--energy J] "
               "[--skin S] [--kernel-correction on|off]\n",
               why.c_str(), prog);
  std::exit(1);
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int k = 1; k < argc; ++k) {
    const std::string key = argv[k];
    if (key == "-h" || key == "--help") usage(argv[0], "bench_hydro: csph hydro throughput");
    if (k + 1 >= argc) usage(argv[0], "missing value after " + key);
    const std::string val = argv[++k];
    try {
      if (key == "--particles")
        a.particles = std::stol(val);
      else if (key == "--steps")
        a.steps = std::stol(val);
      else if (key == "--threads")
        a.threads = std::stoi(val);
      else if (key == "--reconstruction")
        a.reconstruction = val;
      else if (key == "--riemann")
        a.riemann = val;
      else if (key == "--energy")
        a.energy = std::stod(val);
      else if (key == "--skin")
        a.skin = std::stod(val);
      else if (key == "--kernel-correction") {
        if (val != "on" && val != "off") usage(argv[0], "--kernel-correction must be on or off");
        a.kernel_correction = val == "on";
      } else
        usage(argv[0], "unknown option " + key);
    } catch (const std::logic_error&) {
      usage(argv[0], "bad value '" + val + "' for " + key);
    }
  }
  if (a.particles < 1000) usage(argv[0], "--particles must be >= 1000");
  if (a.steps < 1) usage(argv[0], "--steps must be >= 1");
  if (a.threads < 0) usage(argv[0], "--threads must be >= 0");
  if (a.reconstruction != "muscl" && a.reconstruction != "none")
    usage(argv[0], "--reconstruction must be muscl or none");
  if (a.riemann != "dukowicz" && a.riemann != "acoustic")
    usage(argv[0], "--riemann must be dukowicz or acoustic");
  if (!(a.energy > 0)) usage(argv[0], "--energy must be > 0");
  if (!(a.skin >= 0 && a.skin <= 1)) usage(argv[0], "--skin must be in [0, 1]");
  return a;
}

// Particles per axis n (N = n^3 rounded to the nearest cube), lattice spacing 1/n.
std::string make_deck(const Args& a, long n) {
  const double L = 1.0, dx = L / static_cast<double>(n);
  std::string d = fmt::format(
      "[meta]\n"
      "title = \"bench_hydro: periodic ideal-gas cube with a central blast\"\n"
      "[run]\n"
      "t_end = 1e6\n"
      "cfl = 0.3\n"
      "kernel = \"wendland_c2\"\n"
      "riemann = \"{}\"\n"
      "reconstruction = \"{}\"\n"
      "h_factor = 1.2\n"
      "neighbor_skin = {}\n"
      "kernel_correction = {}\n"
      "[output]\n"
      "checkpoint_every_minutes = 0\n"
      "final_snapshot = false\n"
      "[materials.gas]\n"
      "library = \"ideal_gas_1.4\"\n"
      "[[bodies]]\n"
      "material = \"gas\"\n"
      "shape = {{ box = {{ lo = [0.0, 0.0, 0.0], hi = [{L}, {L}, {L}] }} }}\n"
      "spacing = {dx:.17g}\n"
      "density = 1.0\n"
      "pressure = 0.1\n"
      "[[energy_sources]]\n"
      "position = [{c}, {c}, {c}]\n"
      "radius = {r}\n"
      "energy = {e:.17g}\n",
      a.riemann, a.reconstruction, a.skin, a.kernel_correction, fmt::arg("L", L),
      fmt::arg("dx", dx), fmt::arg("c", 0.5 * L), fmt::arg("r", 0.15 * L), fmt::arg("e", a.energy));
  for (const char* axis : {"x", "y", "z"})
    d += fmt::format("[[boundaries]]\nkind = \"periodic\"\naxis = \"{}\"\nlo = 0.0\nhi = {}\n",
                     axis, L);
  return d;
}

double peak_rss_bytes() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) * 1024.0;  // Linux: kilobytes
}

double current_rss_bytes() {
  std::ifstream f("/proc/self/statm");
  long pages_total = 0, pages_rss = 0;
  if (!(f >> pages_total >> pages_rss)) return 0;
  return static_cast<double>(pages_rss) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// One fixed run: build, step, print.
int run(const Args& a) {
  if (a.threads > 0) omp_set_num_threads(a.threads);
  const int threads = omp_get_max_threads();
  const long n_side = std::max(10L, std::lround(std::cbrt(static_cast<double>(a.particles))));
  const double rss_start = current_rss_bytes();

  csph::SimulationConfig cfg = csph::parse_deck(make_deck(a, n_side), "bench_hydro.toml");
  csph::Simulation sim(std::move(cfg));
  const double t0 = csph::wall_seconds();
  sim.initialize();
  const double t_init = csph::wall_seconds() - t0;

  // Counters after initialize() (which rebuilds once and evaluates the rates once).
  const std::vector<double> ph0 = sim.timer().seconds();
  const std::int64_t pairs0 = sim.interacting_pairs();
  const std::int64_t rebuilds0 = sim.rebuilds();
  const std::size_t n = sim.particles().n_owned();

  // The machine may be shared: keep each step's wall time (median and minimum are less
  // sensitive to other load than the mean) and the CPU time the process actually got.
  std::vector<double> step_wall;
  const double cpu1 = bench::cpu_seconds();
  const double t1 = csph::wall_seconds();
  for (long s = 0; s < a.steps; ++s) {
    const double ts = csph::wall_seconds();
    sim.step();
    step_wall.push_back(csph::wall_seconds() - ts);
  }
  const double wall = csph::wall_seconds() - t1;
  const double cpu = bench::cpu_seconds() - cpu1;
  std::vector<double> sorted = step_wall;
  std::sort(sorted.begin(), sorted.end());
  const double step_median = sorted[sorted.size() / 2], step_min = sorted.front();

  const std::int64_t pairs = sim.interacting_pairs() - pairs0;
  const std::int64_t rebuilds = sim.rebuilds() - rebuilds0;
  const double steps = static_cast<double>(a.steps);
  const double nd = static_cast<double>(n);
  const double ps_rate = nd * steps / wall;
  const double pair_rate = static_cast<double>(pairs) / wall;

  fmt::print("bench_hydro (csph {} git {}, build: {})\n", csph::build::version, csph::build::git,
             csph::build::flags);
  fmt::print(
      "problem: periodic ideal-gas cube {}^3 cubic lattice, central blast {} J, "
      "wendland_c2, h_factor 1.2, skin {}, riemann {}, reconstruction {}, kernel correction {}\n",
      n_side, a.energy, a.skin, a.riemann, a.reconstruction, a.kernel_correction ? "on" : "off");
  fmt::print("particles: {}\n", n);
  fmt::print("ghosts: {} ({:.1f}% of owned)\n", sim.particles().n_ghost(),
             100.0 * static_cast<double>(sim.particles().n_ghost()) / nd);
  fmt::print("threads: {}\n", threads);
  fmt::print("steps: {}\n", a.steps);
  fmt::print("simulated time: {:.6g} us (last dt {:.4g} us, limited by {})\n", sim.time(), sim.dt(),
             sim.last_vote().limiter);
  fmt::print(
      "state hash (position, velocity, density, energy and, with strength, S bits): {:016x}\n",
      bench::state_hash(sim.particles()));
  fmt::print("initialize (not in the rates below): {:.3f} s\n", t_init);
  fmt::print("wall time: {:.3f} s ({:.4f} s/step)\n", wall, wall / steps);
  fmt::print("step wall time: median {:.4f} s, min {:.4f} s, max {:.4f} s\n", step_median, step_min,
             sorted.back());
  fmt::print("cpu time (user+sys, all threads): {:.3f} s ({:.2f} cores busy on average)\n", cpu,
             cpu / wall);
  fmt::print("particle-steps/s: {:.4g}\n", ps_rate);
  fmt::print(
      "particle-steps/s per core: {:.4g} (from the median step: {:.4g}; per cpu-second: "
      "{:.4g})\n",
      ps_rate / threads, nd / step_median / threads, nd * steps / cpu);
  fmt::print("interacting pairs/step: {:.4g} (neighbours per particle {:.2f})\n",
             static_cast<double>(pairs) / steps, 2.0 * static_cast<double>(pairs) / steps / nd);
  fmt::print("listed pairs (last build): {} ({:.2f} per particle incl. skin, half list)\n",
             sim.neighbor_pairs(), static_cast<double>(sim.neighbor_pairs()) / nd);
  fmt::print("pair interactions/s: {:.4g} (per core {:.4g})\n", pair_rate, pair_rate / threads);
  fmt::print("neighbour rebuilds: {} ({:.3f} per step)\n", rebuilds,
             static_cast<double>(rebuilds) / steps);

  fmt::print("phases (steps only):\n");
  const auto& names = sim.timer().names();
  const auto& secs = sim.timer().seconds();
  double timed = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double s = secs[k] - (k < ph0.size() ? ph0[k] : 0.0);
    timed += s;
    fmt::print("  {:<12} {:9.3f} s {:6.1f} %\n", names[k], s, 100.0 * s / wall);
  }
  fmt::print("  {:<12} {:9.3f} s {:6.1f} %  (untimed: rebuild check, state check, dt vote)\n",
             "other", wall - timed, 100.0 * (wall - timed) / wall);

  const double field_b = static_cast<double>(sim.particles().bytes_per_particle());
  const double store_b = static_cast<double>(sim.particles().capacity_bytes()) / nd;
  const double nl_b = (static_cast<double>(sim.neighbor_pairs()) * 4.0 + (nd + 1) * 8.0) / nd;
  const double rss_peak = peak_rss_bytes(), rss_now = current_rss_bytes();
  fmt::print("memory per owned particle:\n");
  fmt::print("  fields (ParticleStore::bytes_per_particle): {:.0f} B per slot\n", field_b);
  fmt::print("  store capacity incl. ghosts (capacity_bytes / N): {:.0f} B\n", store_b);
  fmt::print("  neighbour list (pairs*4 + offsets*8): {:.0f} B\n", nl_b);
  fmt::print("  fields + neighbour list: {:.0f} B\n", field_b + nl_b);
  // PairWorkspace is private to the simulation. Since 5ff6211 a thread accumulates its own block in
  // the output columns and buffers only the slab beyond it (6 or 18 doubles per slab particle).
  const int ws_b = (a.reconstruction == "muscl" || a.kernel_correction) ? 144 : 48;
  fmt::print(
      "  accumulation buffers (not measured): none at 1 thread; per further thread {} B per "
      "particle of its slab (about two cell layers)\n",
      ws_b);
  fmt::print(
      "  RSS now / N: {:.0f} B; peak RSS / N: {:.0f} B; (peak RSS - RSS at start) / N: "
      "{:.0f} B\n",
      rss_now / nd, rss_peak / nd, (rss_peak - rss_start) / nd);

  fmt::print(
      "RESULT particles={} threads={} steps={} recon={} kc={} wall_s={:.3f} "
      "psteps_per_s={:.4g} psteps_per_s_core={:.4g} pairs_per_s={:.4g} "
      "psteps_per_s_core_median={:.4g} psteps_per_cpu_s={:.4g} rebuilds_per_step={:.3f} "
      "bytes_fields_nl={:.0f} bytes_peak_rss={:.0f}\n",
      n, threads, a.steps, a.reconstruction, a.kernel_correction ? "on" : "off", wall, ps_rate,
      ps_rate / threads, pair_rate, nd / step_median / threads, nd * steps / cpu,
      static_cast<double>(rebuilds) / steps, field_b + nl_b, rss_peak / nd);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Large blocks (the neighbour rebuild's temporaries) get their own mappings and go back to the
  // OS when freed, rather than staying on the heap: resident 779 -> 670 B/particle at 10^6
  // (docs/performance.md section 3.0). The default threshold is dynamic and grows to 32 MB.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  const Args a = parse_args(argc, argv);
  try {
    return run(a);
  } catch (const std::exception& ex) {  // a deck the parser rejects, or a non-physical state
    std::fprintf(stderr, "bench_hydro: %s\n", ex.what());
    return 2;
  }
}
