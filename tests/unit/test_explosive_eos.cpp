// The jwl_two_phase EOS model (materials/eos/jwl_two_phase.*): exact reduction to the single
// phases at lambda = 0 and 1, equilibrium and warm start, Riemann c and s of Eqs. 14-15,
// failures as RuntimeFailure, ignition and growth over a step, removal marks, the library set.
#include <gtest/gtest.h>

#include <cmath>

#include "csph/core/require.hpp"
#include "csph/materials/eos/jwl_two_phase.hpp"
#include "csph/materials/explosive/pbx9404.hpp"
#include "csph/materials/library.hpp"
#include "csph/materials/material.hpp"

using namespace csph;

namespace {

Material pbx(std::vector<std::pair<std::string, double>> over = {}) {
  return Material(resolve_material("he", "pbx9404_shell_paper", "", over, "test"));
}

// One particle per (lambda, rho, e), with the material's on-demand fields.
ParticleStore store_for(const Material& m, const std::vector<std::array<double, 3>>& states) {
  ParticleStore ps;
  for (int f : m.required_fields()) ps.enable(f);
  ps.resize_owned(states.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    ps[F::id][i] = static_cast<std::int64_t>(i);
    ps[F::reaction_progress][i] = states[i][0];
    ps[F::density][i] = states[i][1];
    ps[F::specific_energy][i] = states[i][2];
  }
  return ps;
}

}  // namespace

TEST(ExplosiveEos, LibrarySetIsTableII) {
  const Material m = pbx();
  EXPECT_EQ(m.def().eos, "jwl_two_phase");
  EXPECT_TRUE(m.reactive());
  EXPECT_NE(m.def().source.find("Table II"), std::string::npos);
  // The set's values equal the registry defaults (Pbx9404 struct).
  const Material d(resolve_material("he", "", "jwl_two_phase", {}, "test"));
  for (const auto& [k, v] : m.def().params.values()) EXPECT_EQ(d.def().params.get(k), v) << k;
  EXPECT_DOUBLE_EQ(m.rho0(), 1.842);
}

TEST(ExplosiveEos, LambdaZeroAndOneAreExactlyTheSinglePhases) {
  const Material m = pbx({{"riemann_c_thermo", 0.0}});  // Eq. 14 alone
  const explosive::Pbx9404 set;
  const auto solid = set.solid_phase(), gas = set.gas_phase();
  std::vector<std::array<double, 3>> st;
  for (double lam : {0.0, 1.0})
    for (double comp : {0.8, 1.0, 1.3, 1.6})
      for (double e : {0.0, 0.5, 3.0}) st.push_back({lam, 1.842 * comp, e});
  ParticleStore ps = store_for(m, st);
  m.update(ps, 0, ps.n_owned());
  for (std::size_t i = 0; i < st.size(); ++i) {
    const bool is_gas = st[i][0] == 1.0;
    const auto& ph = is_gas ? gas : solid;
    const double v = 1.0 / st[i][1], E = st[i][2];
    const double T = ph.temperature(v, E);
    const double p = T < 0.0 ? ph.pc(v * ph.rho0()) : ph.pressure_ve(v, E);
    EXPECT_EQ(ps[F::pressure][i], p) << i;
    EXPECT_EQ(ps[F::temperature][i], T) << i;
    EXPECT_EQ(ps[F::sound_speed][i], is_gas ? 6.502 : 2.319) << i;    // Eq. 14
    EXPECT_EQ(ps[F::hugoniot_slope][i], is_gas ? 1.19 : 1.447) << i;  // Eq. 15
    EXPECT_EQ(ps[F::he_solid_volume][i], v);
    EXPECT_EQ(ps[F::pressure_floor][i], -0.0);
  }
}

TEST(ExplosiveEos, MixtureIsTheEquilibriumWithWarmStartAndEq14) {
  const Material m = pbx({{"riemann_c_thermo", 0.0}});  // Eq. 14 alone
  const explosive::Pbx9404 set;
  const auto model = set.two_phase();
  std::vector<std::array<double, 3>> st;
  for (double lam : {1e-6, 0.1, 0.5, 0.9, 0.999})
    for (double comp : {0.9, 1.2, 1.35}) st.push_back({lam, 1.842 * comp, 2.0});
  ParticleStore ps = store_for(m, st);
  m.update(ps, 0, ps.n_owned());
  for (std::size_t i = 0; i < st.size(); ++i) {
    const double lam = st[i][0];
    const auto eq = explosive::solve_equilibrium(model, lam, 1.0 / st[i][1], st[i][2]);
    ASSERT_TRUE(eq.converged);
    EXPECT_NEAR(ps[F::pressure][i], eq.p, 1e-11 * std::abs(eq.p) + 1e-12) << i;
    EXPECT_NEAR(ps[F::he_solid_volume][i], eq.v_s, 1e-12 * eq.v_s);
    EXPECT_NEAR(ps[F::he_gas_volume][i], eq.v_g, 1e-10 * eq.v_g);
    const double c = std::sqrt(lam * 6.502 * 6.502 + (1 - lam) * 2.319 * 2.319);
    EXPECT_DOUBLE_EQ(ps[F::sound_speed][i], c);
    EXPECT_DOUBLE_EQ(ps[F::hugoniot_slope][i], lam * 1.19 + (1 - lam) * 1.447);
  }
  // A second update starts warm from the stored volumes and lands on the same state.
  const std::vector<double> p1(ps[F::pressure].begin(), ps[F::pressure].end());
  m.update(ps, 0, ps.n_owned());
  for (std::size_t i = 0; i < st.size(); ++i)
    EXPECT_NEAR(ps[F::pressure][i], p1[i], 1e-11 * std::abs(p1[i]) + 1e-12);
  // The default (riemann_c_thermo = 1, E72): the larger of Eq. 14 and the isentropic mixture c.
  const Material mt = pbx();
  ParticleStore pt = store_for(mt, st);
  mt.update(pt, 0, pt.n_owned());
  for (std::size_t i = 0; i < st.size(); ++i) {
    const auto eq = explosive::solve_equilibrium(model, st[i][0], 1.0 / st[i][1], st[i][2]);
    EXPECT_NEAR(pt[F::sound_speed][i], std::max(ps[F::sound_speed][i], eq.c()),
                1e-9 * ps[F::sound_speed][i])
        << i;
    EXPECT_EQ(pt[F::hugoniot_slope][i], ps[F::hugoniot_slope][i]);
  }
}

TEST(ExplosiveEos, DefaultSoundSpeedOfShockedSolidIsThermodynamic) {
  // Unreacted explosive at rest behind a 1 km/s shock (the unreacted Hugoniot of Table II: rho
  // 2.347, e = up^2/2 = 0.5 MJ/kg): its isentropic sound speed is far above the paper's c_s of
  // the uncompressed solid, and the default Riemann sound speed follows it (E72). At rho0, e = 0
  // the two agree to 0.4 % (c0 = 2.310 from Eq. 16 against c_s = 2.319), so Eq. 14 is kept.
  const explosive::Pbx9404 set;
  const auto solid = set.solid_phase();
  ParticleStore ps = store_for(pbx(), {{0.0, 2.347, 0.5}, {0.0, 1.842, 0.0}});
  pbx().update(ps, 0, ps.n_owned());
  const double c_shocked =
      std::sqrt(solid.sound_speed2(1.0 / 2.347, solid.temperature(1.0 / 2.347, 0.5)));
  EXPECT_GT(c_shocked, 1.5 * 2.319);
  EXPECT_NEAR(ps[F::sound_speed][0], c_shocked, 1e-9 * c_shocked);
  EXPECT_NEAR(ps[F::sound_speed][1], 2.319, 0.01 * 2.319);
}

TEST(ExplosiveEos, ReactionReleasesEnergyThroughTheEos) {
  // At fixed (rho, e), more products means more pressure: Q enters through e0_g.
  const Material m = pbx();
  ParticleStore ps =
      store_for(m, {{0.0, 2.5, 1.0}, {0.3, 2.5, 1.0}, {0.7, 2.5, 1.0}, {1.0, 2.5, 1.0}});
  m.update(ps, 0, 4);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_GT(ps[F::pressure][i], ps[F::pressure][i - 1]);
  EXPECT_EQ(ps[F::specific_energy][3], 1.0);
}

TEST(ExplosiveEos, FailuresAreRuntimeFailuresWithTheState) {
  const Material m = pbx();
  for (double bad_lam : {-0.1, 1.5, std::nan("")}) {
    ParticleStore ps = store_for(m, {{0.2, 1.9, 1.0}, {bad_lam, 1.9, 1.0}});
    try {
      m.update(ps, 0, 2);
      FAIL() << bad_lam;
    } catch (const RuntimeFailure& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("lambda outside [0, 1]"), std::string::npos) << w;
      EXPECT_NE(w.find("particle id 1"), std::string::npos) << w;
    }
  }
  ParticleStore ps = store_for(m, {{0.4, 1.9, std::nan("")}});
  try {
    m.update(ps, 0, 1);
    FAIL();
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("not converged"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::isnan(ps[F::specific_energy][0]));
  EXPECT_EQ(ps[F::pressure][0], 0.0);  // nothing stored
}

TEST(ExplosiveEos, IgnitionAndGrowthAdvancesLambdaInRange) {
  const Material m = pbx();
  const explosive::Pbx9404 set;
  // Compressed solid (ignition), a burning mixture (growth), products, a solid at rest.
  ParticleStore ps =
      store_for(m, {{0.0, 1.842 * 1.5, 2.0}, {0.3, 2.4, 2.5}, {1.0, 2.4, 2.5}, {0.0, 1.842, 0.0}});
  m.update(ps, 0, 4);
  const double dt = 0.01;
  const double l1 = ps[F::reaction_progress][1];
  const auto ref = explosive::advance_lambda(
      set.rate, l1, explosive::ig_eta(1 / 1.842, ps[F::he_solid_volume][1]), ps[F::pressure][1],
      dt);
  m.eos().advance_reaction(ps, 0, 4, dt);
  EXPECT_GT(ps[F::reaction_progress][0], 0.0);
  EXPECT_EQ(ps[F::reaction_progress][1], ref.lambda);
  EXPECT_GT(ps[F::reaction_progress][1], l1);
  EXPECT_EQ(ps[F::reaction_progress][2], 1.0);
  EXPECT_EQ(ps[F::reaction_progress][3], 0.0);  // eta = 0 and P = 0: nothing drives it
  // A long step completes the reaction without overshoot.
  m.update(ps, 0, 4);
  m.eos().advance_reaction(ps, 0, 4, 10.0);
  EXPECT_EQ(ps[F::reaction_progress][1], 1.0);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_GE(ps[F::reaction_progress][i], 0.0);
    EXPECT_LE(ps[F::reaction_progress][i], 1.0);
  }
}

TEST(ExplosiveEos, ExpandedReactedGasIsMarkedForRemoval) {
  const Material m = pbx({{"removal_pressure", 1.0}});
  // Reacted and expanded (p < 1 GPa), reacted at high p, nearly reacted expanded, unreacted.
  ParticleStore ps = store_for(m, {{1.0, 0.2, -3.0},
                                   {1.0, 2.4, 2.5},
                                   {1.0 - 1e-7, 0.2, -3.0},
                                   {0.9, 0.2, -3.0},
                                   {0.0, 1.0, 0.0}});
  m.update(ps, 0, 5);
  ASSERT_LT(ps[F::pressure][0], 1.0);
  std::vector<std::uint8_t> keep(5, 1);
  m.mark_removable(ps, 0, 5, keep);
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{0, 1, 0, 1, 1}));
  const Material off = pbx({{"removal_pressure", 0.0}});
  std::vector<std::uint8_t> k2(5, 1);
  off.mark_removable(ps, 0, 5, k2);
  EXPECT_EQ(k2, std::vector<std::uint8_t>(5, 1));
}
