// The run directory under MPI (docs/parallel.md, I/O), at 1, 2 and 4 ranks: the root writes the
// text outputs with run-wide values, every rank's rows go into one snapshot per output, a restart
// from a checkpoint continues the run, and a run directory that cannot be made stops every rank.
// Without a decomposition every rank runs the whole problem; the assertions (counts and sums over
// the ranks, the state by particle id) hold as well with one.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "csph/io/deck.hpp"
#include "csph/io/snapshot.hpp"
#include "csph/parallel/comm.hpp"
#include "csph/simulation/simulation.hpp"

using namespace csph;
using csph::par::Comm;
namespace fs = std::filesystem;

namespace {

// A small Sod tube (about 250 particles), a checkpoint halfway.
constexpr const char* kDeck = R"(
[meta]
title = "parallel run directory"
[run]
t_end = 0.04
cfl = 0.3
threads = 1
[output]
snapshot_times = [0.02]
checkpoint_every = 0.02
checkpoint_every_minutes = 0
progress_every_seconds = 100.0
[materials.gas]
library = "ideal_gas_1.4"
[[bodies]]
material = "gas"
shape = { box = { lo = [0.0, 0.0, 0.0], hi = [0.5, 0.12, 0.12] } }
spacing = 0.03
density = 1.0
pressure = 1.0
[[bodies]]
material = "gas"
shape = { box = { lo = [0.5, 0.0, 0.0], hi = [1.0, 0.12, 0.12] } }
spacing = 0.06
density = 0.125
pressure = 0.1
[[boundaries]]
kind = "symmetry"
normal = [1.0, 0.0, 0.0]
offset = 0.0
[[boundaries]]
kind = "symmetry"
normal = [-1.0, 0.0, 0.0]
offset = -1.0
[[boundaries]]
kind = "periodic"
axis = "y"
lo = 0.0
hi = 0.12
[[boundaries]]
kind = "periodic"
axis = "z"
lo = 0.0
hi = 0.12
[[probes]]
name = "mid"
position = [0.5, 0.06, 0.06]
fields = ["density"]
)";

std::string shared_dir() {
  std::string p;
  if (Comm::world().root()) {
    p = (fs::temp_directory_path() / ("csph_test_runio_" + std::to_string(::getpid()))).string();
    fs::remove_all(p);
  }
  return Comm::world().broadcast(p, 0);
}

// id -> (density, velocity) of a snapshot, read serially; `rows`: its row count.
std::map<std::int64_t, std::array<double, 4>> by_id(const std::string& path, std::size_t& rows) {
  ParticleStore ps;
  read_snapshot(path, ps);
  rows = ps.n_owned();
  std::map<std::int64_t, std::array<double, 4>> out;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    const Vec3 v = ps[F::velocity][i];
    out[ps[F::id][i]] = {ps[F::density][i], v.x, v.y, v.z};
  }
  return out;
}

}  // namespace

TEST(RunOutputs, RootWritesRunWideValuesAndARestartContinuesTheRun) {
  const Comm& world = Comm::world();
  const std::string dir = shared_dir();
  const SimulationConfig cfg = parse_deck(kDeck, "parallel.toml");
  Simulation sim(cfg);
  sim.initialize();
  EXPECT_EQ(sim.run(dir), RunStatus::completed);
  const std::int64_t n_all = world.sum(static_cast<std::int64_t>(sim.particles().n_owned()));
  const std::string last_snap = dir + "/snapshots/snap_000002.h5";
  std::map<std::int64_t, std::array<double, 4>> uninterrupted;
  std::string ck_path;
  if (world.root()) {
    std::ifstream in(dir + "/summary.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["ranks"], world.size());
    EXPECT_EQ(j["particles_final"], n_all);
    EXPECT_EQ(j["particles_initial"], n_all);
    if (world.size() > 1) {
      std::int64_t s = 0;
      for (const auto& n : j["rank_particles"]) s += n.get<std::int64_t>();
      EXPECT_EQ(s, n_all);
      EXPECT_GE(j["particle_imbalance"].get<double>(), 1.0);
    }
    EXPECT_LT(j["conservation"]["mass_relative_error"].get<double>(), 1e-12);
    EXPECT_LT(j["conservation"]["energy_relative_error"].get<double>(), 1e-6);
    std::ifstream log(dir + "/log.txt");
    const std::string text((std::istreambuf_iterator<char>(log)), {});
    EXPECT_NE(text.find(fmt::format("ranks: {}  particles: {}", world.size(), n_all)),
              std::string::npos);
    std::size_t rows = 0;
    uninterrupted = by_id(last_snap, rows);
    EXPECT_EQ(std::int64_t(rows), n_all);
    for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) ck_path = e.path().string();
    EXPECT_FALSE(ck_path.empty());
  }
  ck_path = world.broadcast(ck_path, 0);

  // Restart from the checkpoint at t = 0.02 on the same ranks: the same end state.
  Simulation again(cfg);
  again.initialize_from_checkpoint(ck_path);
  EXPECT_EQ(world.sum(static_cast<std::int64_t>(again.particles().n_owned())), n_all);
  EXPECT_EQ(again.run(dir), RunStatus::completed);
  if (world.root()) {
    std::size_t rows = 0;
    const auto restarted = by_id(last_snap, rows);
    EXPECT_EQ(std::int64_t(rows), n_all);
    ASSERT_EQ(restarted.size(), uninterrupted.size());
    // Serially the restart is bitwise; distributed, the rows go to their owners under a fresh
    // decomposition and the list is rebuilt, so sums run in another order: issue 11's 1e-10,
    // relative to the largest density and the largest velocity component.
    double rho_max = 0, v_max = 0, d_rho = 0, d_v = 0;
    for (const auto& [id, v] : uninterrupted) {
      ASSERT_TRUE(restarted.count(id)) << id;
      const auto& w = restarted.at(id);
      rho_max = std::max(rho_max, std::abs(v[0]));
      d_rho = std::max(d_rho, std::abs(w[0] - v[0]));
      for (int k = 1; k < 4; ++k) {
        v_max = std::max(v_max, std::abs(v[k]));
        d_v = std::max(d_v, std::abs(w[k] - v[k]));
      }
      if (world.size() == 1) {
        EXPECT_EQ(w, v) << "particle " << id;
      }
    }
    EXPECT_LE(d_rho, 1e-10 * rho_max);
    EXPECT_LE(d_v, 1e-10 * v_max);
  }
  world.barrier();
  std::error_code ec;
  if (world.root() && !std::getenv("CSPH_KEEP_TMP")) fs::remove_all(dir, ec);
}

TEST(RunOutputs, UnwritableRunDirectoryStopsEveryRank) {
  const Comm& world = Comm::world();
  Simulation sim(parse_deck(kDeck, "parallel.toml"));
  sim.initialize();
  std::string msg;
  try {
    sim.run("/dev/null/run");
    ADD_FAILURE() << "no exception on rank " << world.rank();
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("/dev/null/run"), std::string::npos) << msg;
  EXPECT_EQ(world.broadcast(msg, 0), msg);
}
