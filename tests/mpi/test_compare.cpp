// A distributed run equals the serial run to round-off (docs/parallel.md): the deck runs
// in-process at the launcher's rank count and, on rank 0, as one serial process; after
// kSteps steps the owned states, gathered by id, agree to
//   max_i |rho_N - rho_1| / rho_1 <= 1e-10 and max_i |v_N - v_1| / max_k |v_1,k| <= 1e-10.
// CSPH_COMPARE_STEPS=N continues both to N steps and prints the difference there (not checked).
// Also: a non-physical state on one rank stops every rank with the same message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "csph/io/deck.hpp"
#include "csph/simulation/simulation.hpp"

namespace csph {
namespace {

constexpr int kSteps = 50;

const par::Comm& world() {
  return par::Comm::world();
}

struct State {
  std::vector<double> rho, vx, vy, vz;
};

// The owned states of all ranks by id (sum: each id is one rank's), on every rank.
State gather(const Simulation& s, std::size_t n) {
  const ParticleStore& ps = s.particles();
  std::vector<double> v(4 * n, 0.0);
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    const auto k = static_cast<std::size_t>(ps[F::id][i]);
    v[4 * k] = ps[F::density][i];
    v[4 * k + 1] = ps[F::velocity][i].x, v[4 * k + 2] = ps[F::velocity][i].y;
    v[4 * k + 3] = ps[F::velocity][i].z;
  }
  if (s.comm().is_mpi()) s.comm().sum_in_place(v);
  State st;
  for (std::size_t k = 0; k < n; ++k)
    st.rho.push_back(v[4 * k]), st.vx.push_back(v[4 * k + 1]), st.vy.push_back(v[4 * k + 2]),
        st.vz.push_back(v[4 * k + 3]);
  return st;
}

std::pair<double, double> difference(const State& a, const State& b) {
  double drho = 0, dv = 0, vmax = 0;
  for (std::size_t k = 0; k < b.rho.size(); ++k) {
    drho = std::max(drho, std::abs(a.rho[k] - b.rho[k]) / b.rho[k]);
    const double d = std::hypot(a.vx[k] - b.vx[k], a.vy[k] - b.vy[k], a.vz[k] - b.vz[k]);
    dv = std::max(dv, d);
    vmax = std::max(vmax, std::hypot(b.vx[k], b.vy[k], b.vz[k]));
  }
  return {drho, vmax > 0 ? dv / vmax : dv};
}

SimulationConfig deck(const char* name, const std::vector<std::string>& sets = {}) {
  SimulationConfig c = load_deck(std::string(CSPH_SOURCE_DIR) + "/decks/" + name, sets);
  c.parallel.load = "count";  // reproducible partitions (the measured time is not)
  return c;
}

void compare(const char* name, const std::vector<std::string>& sets = {}) {
  const int extra =
      std::getenv("CSPH_COMPARE_STEPS") ? std::atoi(std::getenv("CSPH_COMPARE_STEPS")) : 0;
  const int total = std::max(kSteps, extra);
  Simulation dist(deck(name, sets), world());
  dist.initialize();
  const auto n = static_cast<std::size_t>(dist.particles_global());
  std::vector<State> d_states;
  for (int k = 1; k <= total; ++k) {
    dist.step();
    if (k == kSteps || k == total) d_states.push_back(gather(dist, n));
  }
  std::pair<double, double> at50{0, 0}, at_end{0, 0};
  if (world().root()) {
    Simulation one(deck(name, sets), par::Comm());
    one.initialize();
    ASSERT_EQ(static_cast<std::size_t>(one.particles_global()), n);
    for (int k = 1; k <= total; ++k) {
      one.step();
      if (k == kSteps) at50 = difference(d_states.front(), gather(one, n));
      if (k == total) at_end = difference(d_states.back(), gather(one, n));
    }
    std::printf(
        "[ %s ] %d ranks vs 1: after %d steps rho %.3e, v %.3e; after %d steps (t = %.4g "
        "us) rho %.3e, v %.3e; imbalance %.3f, MPI ghosts on rank 0: %lld\n",
        name, world().size(), kSteps, at50.first, at50.second, total, one.time(), at_end.first,
        at_end.second, dist.imbalance(),
        dist.rank_halo().empty() ? 0LL : static_cast<long long>(dist.rank_halo()[0]));
  }
  world().barrier();
  EXPECT_LE(at50.first, 1e-10) << name;
  EXPECT_LE(at50.second, 1e-10) << name;
}

TEST(Compare, Sedov) {
  compare("sedov.toml");
}
// E113 with its halos of x, h, rho and of G: the distributed run keeps the serial one.
TEST(Compare, SedovVolumeConsistency) {
  compare("sedov.toml", {"run.volume_consistency=1"});
}
// E116 with the scale migrated with its particles and h to the ghosts (the band set so that it
// acts within the 50 steps).
TEST(Compare, SedovAdaptiveSmoothing) {
  compare("sedov.toml", {"run.h_adapt=\"shape\"", "run.h_adapt_band=[0.75, 0.9]"});
}
TEST(Compare, PlateImpactB4C) {
  compare("plate_impact_b4c_b.toml");
}
// The coarse shell (20884 particles; about a minute at 4 ranks here): run with
// --gtest_also_run_disabled_tests --gtest_filter='Compare.DISABLED_ShellCoarse'.
TEST(Compare, DISABLED_ShellCoarse) {
  compare("shell.toml", {"model.spacing=2.0"});
}

TEST(Failure, NonPhysicalStateOnOneRankStopsAll) {
  SimulationConfig c = deck("sedov.toml");
  Simulation s(std::move(c), world());
  s.initialize();
  if (world().rank() == world().size() - 1 && s.particles().n_owned() > 0)
    s.particles()[F::density][0] = std::nan("");
  std::string msg;
  try {
    s.step();
  } catch (const RuntimeFailure& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("non-physical state"), std::string::npos) << msg;
  EXPECT_EQ(world().broadcast(msg, 0), msg);  // the same message on every rank
}

}  // namespace
}  // namespace csph
