// Tests of the continuity variant (E47) and of the compatible energy update (E45-E46).
#include <gtest/gtest.h>

#include <random>

#include "cloud_testing.hpp"
#include "csph/core/require.hpp"
#include "csph/integrate/integrator.hpp"
#include "csph/io/deck.hpp"
#include "csph/physics/gradients.hpp"
#include "csph/physics/pair_loop.hpp"
#include "csph/simulation/simulation.hpp"

using namespace csph;

namespace {
struct PairSetup {
  ParticleStore ps;
  NeighborList nl;
  PairWorkspace ws;
  explicit PairSetup(unsigned seed) {
    cloudtest::random_state(ps, 1500, seed);
    cloudtest::list_within_h(ps, nl);
  }
  void rates(bool mean, bool correct) {
    if (correct) compute_gradients(ps, nl, kernels::KernelKind::wendland_c2, ws);
    PairOptions opt;
    opt.correct = correct;
    opt.mean_continuity = mean;
    compute_pair_rates(ps, nl, opt, ws);
  }
  // Total volume rate sum_i (m_i/rho_i^2) drho_i/dt.
  double volume_rate() const {
    double s = 0;
    for (std::size_t i = 0; i < ps.n_owned(); ++i)
      s += ps[F::mass][i] / (ps[F::density][i] * ps[F::density][i]) * ps[F::density_rate][i];
    return s;
  }
};
}  // namespace

// The contact velocity only redistributes the volume change between the two particles of a pair:
// the total volume rate is the same with u* (E30/E37) and with the pair mean (E47), while the
// particles' own rates differ. Momentum and energy rates do not depend on the choice.
TEST(Hydro, MeanContinuityKeepsTotalVolumeRateAndForces) {
  for (bool correct : {false, true}) {
    PairSetup a(3), b(3);
    a.rates(false, correct);
    b.rates(true, correct);
    const double va = a.volume_rate(), vb = b.volume_rate();
    EXPECT_NEAR(va, vb, 1e-12 * (std::abs(va) + 1.0)) << "correct " << correct;
    double diff = 0, scale = 0;
    for (std::size_t i = 0; i < a.ps.n_owned(); ++i) {
      diff += std::abs(a.ps[F::density_rate][i] - b.ps[F::density_rate][i]);
      scale += std::abs(a.ps[F::density_rate][i]);
      EXPECT_EQ(a.ps[F::energy_rate][i], b.ps[F::energy_rate][i]);
      EXPECT_EQ(a.ps[F::acceleration][i].x, b.ps[F::acceleration][i].x);
    }
    EXPECT_GT(diff, 1e-3 * scale) << "the per-particle rates must differ (pressure terms in u*)";
  }
}

// E45-E46: a few KDK-PEC steps of the pair loop on random particles (no boundaries) keep the
// total kinetic + internal energy to round-off although the rates change from step to step.
TEST(Hydro, CompatibleEnergyUpdateConservesTotalEnergy) {
  PairSetup s(7);
  auto& ps = s.ps;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) ps[F::velocity][i] = 0.3 * ps[F::velocity][i];
  auto total = [&]() {
    double E = 0;
    for (std::size_t i = 0; i < ps.n_owned(); ++i)
      E += ps[F::mass][i] * (0.5 * norm2(ps[F::velocity][i]) + ps[F::specific_energy][i]);
    return E;
  };
  auto eos = [&]() {  // ideal gas gamma = 1.4 on the predicted state
    for (std::size_t i = 0; i < ps.n_owned(); ++i) {
      ps[F::pressure][i] = 0.4 * ps[F::density][i] * ps[F::specific_energy][i];
      ps[F::sound_speed][i] = std::sqrt(1.4 * ps[F::pressure][i] / ps[F::density][i]);
      ps[F::hugoniot_slope][i] = 1.2;
    }
  };
  IntegratorOptions io;  // h follows rho; the list stays fixed (conservation holds on any list)
  eos();
  s.rates(false, true);
  const double E0 = total();
  const double dt = 2e-4;
  double max_heating = 0;
  for (int step = 0; step < 5; ++step) {
    kick_drift_predict(ps, dt, io);
    eos();
    s.rates(false, true);
    correct(ps, dt, io);
    for (std::size_t i = 0; i < ps.n_owned(); ++i)
      max_heating = std::max(max_heating, std::abs(ps[F::energy_rate][i]) * dt);
  }
  EXPECT_GT(max_heating, 1e-6);  // the state does change
  EXPECT_NEAR(total(), E0, 1e-13 * E0);
}

// The state check stops a run on e < 0 in an ideal gas (the EOS says e >= 0 is required), but not
// on e < 0 in a Mie-Grueneisen solid, where it is a state below the reference.
TEST(Hydro, StateCheckStopsOnNegativeEnergyOnlyWhereTheEosForbidsIt) {
  auto deck = [](const char* lib) {
    return parse_deck(std::string("[run]\nt_end = 1.0\n[materials.m]\nlibrary = \"") + lib +
                          "\"\n[[bodies]]\nmaterial = \"m\"\nshape = { box = { lo = [0, 0, 0], "
                          "hi = [0.4, 0.4, 0.4] } }\nspacing = 0.1\nspecific_energy = 0.01\n",
                      "test.toml");
  };
  for (const char* lib : {"ideal_gas_1.4", "al_6061"}) {
    SCOPED_TRACE(lib);
    Simulation sim(deck(lib));
    sim.initialize();
    sim.particles()[F::specific_energy][5] = -0.5;
    if (std::string(lib) == "ideal_gas_1.4") {
      try {
        sim.step();
        ADD_FAILURE() << "no RuntimeFailure for e < 0 in an ideal gas";
      } catch (const RuntimeFailure& e) {
        EXPECT_NE(std::string(e.what()).find("specific energy -"), std::string::npos) << e.what();
      }
    } else {
      EXPECT_NO_THROW(sim.step());
    }
  }
}
