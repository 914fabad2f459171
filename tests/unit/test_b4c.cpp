// B4C EOS in runs (E60-E62), tensile failure of materials (E63), deck errors for unphysical B4C
// and cavitation values, and the interface probe's layer selection.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "csph/analysis/probes.hpp"
#include "csph/core/require.hpp"
#include "csph/materials/material.hpp"
#include "csph/materials/strength/johnson_holmquist.hpp"

namespace csph {
namespace {

std::string error_of(const std::string& lib, const std::vector<std::pair<std::string, double>>& o) {
  try {
    resolve_material("m", lib, "", o, "deck.toml:3 [materials.m]");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// One material over n particles at density rho, its fields enabled.
ParticleStore store_for(const Material& m, std::size_t n, double rho) {
  ParticleStore ps;
  for (int f : m.required_fields()) ps.enable(f);
  ps.resize_owned(n);
  for (std::size_t i = 0; i < n; ++i) ps[F::density][i] = rho;
  return ps;
}

TEST(B4cEos, LibrarySetsResolve) {
  for (const char* name : {"b4c_hard", "b4c_soft", "b4c_adjusted"}) {
    const MaterialDef d = resolve_material("b4c", name, "", {}, "x");
    EXPECT_EQ(d.eos, "b4c_polynomial");
    EXPECT_DOUBLE_EQ(d.params.get("K2"), -593.0);
    EXPECT_DOUBLE_EQ(d.params.get("T_i"), 0.26);
  }
}

TEST(B4cEos, PressureWithBulkingAndDamageCutoff) {
  const Material m(resolve_material("b4c", "b4c_adjusted", "", {}, "x"));
  ParticleStore ps = store_for(m, 4, 2.51);
  const double rho_c = 2.51 * 1.05, rho_t = 2.51 * 0.99;  // mu = 0.05, -0.01
  ps[F::density][0] = rho_c;                              // compressed, intact, with bulking
  ps[F::bulking_pressure][0] = 1.5;
  ps[F::density][1] = rho_t;  // tension beyond T_i = 0.26 (K1 mu = -2.33), intact
  ps[F::density][2] = rho_t;  // same, half damaged: T = 0.13
  ps[F::damage][2] = 0.5;
  ps[F::density][3] = rho_t;  // failed with bulking: tension cut at T_f = 0
  ps[F::damage][3] = 1.0;
  ps[F::bulking_pressure][3] = 1.0;
  m.update(ps, 0, 4);
  const double mu = 0.05;
  const double p_poly = 233 * mu - 593 * mu * mu + 2800 * mu * mu * mu;  // 10.5575 GPa
  EXPECT_NEAR(ps[F::pressure][0], p_poly + 1.5, 1e-12);
  EXPECT_NEAR(ps[F::pressure_floor][0], -0.26, 1e-15);
  EXPECT_NEAR(ps[F::pressure][1], -0.26, 1e-15);
  EXPECT_NEAR(ps[F::pressure][2], -0.13, 1e-15);
  EXPECT_NEAR(ps[F::pressure_floor][2], -0.13, 1e-15);
  EXPECT_NEAR(ps[F::pressure][3], 0.0, 1e-15);  // -2.33 + 1 < 0 -> 0
  EXPECT_NEAR(ps[F::pressure_floor][3], 0.0, 1e-15);
  // c = c_B of the polynomial EOS; s = the Us-up fit to 40 GPa (docs/strength.md R2: 0.317).
  EXPECT_NEAR(ps[F::sound_speed][0], std::sqrt((233 + 2 * -593 * mu + 3 * 2800 * mu * mu) / 2.51),
              1e-12);
  EXPECT_NEAR(ps[F::hugoniot_slope][0], 0.317, 2e-3);
}

TEST(B4cEos, DeckErrorsNameTheKey) {
  EXPECT_NE(error_of("b4c_soft", {{"T_f", 0.5}}).find("'T_f'"), std::string::npos);
  EXPECT_NE(error_of("b4c_soft", {{"T_i", -0.1}}).find("'T_i'"), std::string::npos);
  EXPECT_NE(error_of("b4c_soft", {{"K2", -2000.0}}).find("'K2'"), std::string::npos);
  EXPECT_NE(error_of("b4c_soft", {{"K1", 0.0}}).find("'K1'"), std::string::npos);
  EXPECT_NE(
      error_of("pb_shell_paper", {{"cavitation_pressure", -1.0}}).find("'cavitation_pressure'"),
      std::string::npos);
  EXPECT_EQ(error_of("b4c_soft", {{"T_f", 0.1}}), "");
}

TEST(Cavitation, LeadFailsAtOneGpaAndCarriesNoTensionAfter) {
  const Material pb(resolve_material("pb", "pb_shell_paper", "", {}, "x"));
  ASSERT_DOUBLE_EQ(pb.cavitation_pressure(), 1.0);
  const double rho0 = pb.rho0();
  // Find densities giving p ~ -0.5 and ~ -1.5 GPa at e = 0 (c0^2 rho0 = 75.5 GPa).
  const double rho_mild = rho0 * (1 - 0.5 / 75.55), rho_deep = rho0 * (1 - 1.5 / 75.55);
  ParticleStore ps = store_for(pb, 2, rho0);
  ps[F::density][0] = rho_mild;
  ps[F::density][1] = rho_deep;
  pb.update(ps, 0, 2);
  EXPECT_LT(ps[F::pressure][0], -0.4);  // intact under 0.5 GPa tension: keeps it
  EXPECT_EQ(ps[F::tensile_failed][0], 0);
  EXPECT_DOUBLE_EQ(ps[F::pressure_floor][0], -1.0);  // contact carries at most 1 GPa tension
  EXPECT_EQ(ps[F::tensile_failed][1], 1);            // beyond 1 GPa: failed ...
  EXPECT_DOUBLE_EQ(ps[F::pressure][1], 0.0);         // ... and stress-free at once
  EXPECT_DOUBLE_EQ(ps[F::pressure_floor][1], 0.0);
  // Back to mild tension: a failed particle stays failed and carries none (not a floor at -1).
  ps[F::density][1] = rho_mild;
  pb.update(ps, 0, 2);
  EXPECT_EQ(ps[F::tensile_failed][1], 1);
  EXPECT_DOUBLE_EQ(ps[F::pressure][1], 0.0);
  // Recompressed: carries compression.
  ps[F::density][1] = rho0 * 1.01;
  pb.update(ps, 0, 2);
  EXPECT_EQ(ps[F::tensile_failed][1], 1);
  EXPECT_GT(ps[F::pressure][1], 0.5);
}

TEST(Cavitation, GeneralOptionOnOtherMaterials) {
  const Material cu(resolve_material("cu", "cu_ofhc", "", {{"cavitation_pressure", 2.0}}, "x"));
  const Material al(resolve_material("al", "al_6061", "", {}, "x"));
  EXPECT_DOUBLE_EQ(cu.cavitation_pressure(), 2.0);
  EXPECT_DOUBLE_EQ(al.cavitation_pressure(), 0.0);  // off unless asked for
  ParticleStore ps = store_for(cu, 1, cu.rho0() * 0.97);
  cu.update(ps, 0, 1);
  EXPECT_EQ(ps[F::tensile_failed][0], 1);
  EXPECT_DOUBLE_EQ(ps[F::pressure][0], 0.0);
}

TEST(InterfaceProbe, PicksTheFirstLayerOfTheWindow) {
  // A 4 x 3 x 3 cubic lattice, dx = 0.5: material 0 for x < 1, material 1 (window) for x > 1.
  ParticleStore ps;
  ps.resize_owned(36);
  std::size_t k = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      for (int l = 0; l < 3; ++l, ++k) {
        ps[F::id][k] = static_cast<std::int64_t>(100 + k);
        ps[F::position][k] = Vec3{0.25 + 0.5 * i, 0.5 * j, 0.5 * l};
        ps[F::material][k] = i < 2 ? 0 : 1;
        ps[F::mass][k] = 0.125;
        ps[F::density][k] = 1.0;
        ps[F::velocity][k] = Vec3{i == 2 ? 1.0 + 0.1 * j : 9.0, 0, 0};
      }
  ProbeDef d;
  d.name = "visar";
  d.interface = true;
  d.material = 1;
  d.position = Vec3{1.0, 0.5, 0.5};
  d.normal = Vec3{1, 0, 0};
  d.fields = {F::velocity.index};
  const auto layer = interface_layer(d, ps);
  ASSERT_EQ(layer.size(), 9u);  // the x = 1.25 plane only
  for (auto id : layer) EXPECT_EQ(ps[F::position][static_cast<std::size_t>(id - 100)].x, 1.25);
  d.radius = 0.6;  // lateral patch: the centre and its 4 side neighbours
  EXPECT_EQ(interface_layer(d, ps).size(), 5u);
  d.material = 0;  // nothing of the target lies on the window side: an input error
  EXPECT_THROW(ProbeSet().init({d}, ps), InputError);
  d.material = 1;
  ProbeSet set;
  d.radius = 1e300;
  set.init({d}, ps);
  std::ostringstream out;
  set.sample(0.0, ps, out, true);
  EXPECT_EQ(out.str(), "0,1.1,0,0\n");  // mean of 1.0, 1.1, 1.2 (three each)
  // The state round-trips through a checkpoint string.
  ProbeSet again;
  ProbeDef d2 = d;
  d2.position.x = 1.4;  // would select the x = 1.75 layer; load_state must restore the saved one
  again.init({d2}, ps);
  again.load_state(set.save_state());
  std::ostringstream out2;
  again.sample(0.0, ps, out2, true);
  EXPECT_EQ(out2.str(), out.str());
}

}  // namespace
}  // namespace csph

// ---- The "johnson_holmquist" strength model in a store (E64-E66) ----

namespace csph {
namespace {

Material b4c(const char* set, std::vector<std::pair<std::string, double>> o = {}) {
  return Material(resolve_material("b4c", set, "", o, "x", "johnson_holmquist"));
}

// Sets particle i to pressure-density rho, damage D, uniaxial deviatoric strain rate a (eps_eq =
// a) and a large deviator along x (far beyond any limit).
void set_state(ParticleStore& ps, std::size_t i, double rho, double D, double a) {
  ps[F::density][i] = rho;
  ps[F::damage][i] = D;
  ps[F::strain_rate][i] = SymTensor3{a, -a / 2, -a / 2, 0, 0, 0};
  ps[F::deviatoric_stress][i] = SymTensor3{40, -20, -20, 0, 0, 0};
}

// rho with P(mu) = P (bisection on the polynomial EOS).
double rho_at(double P) {
  double lo = -0.5, hi = 0.5;
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (lo + hi);
    const double p = m > 0 ? m * (233 + m * (-593 + m * 2800)) : 233 * m;
    (p < P ? lo : hi) = m;
  }
  return 2.51 * (1 + 0.5 * (lo + hi));
}

TEST(B4cStrength, RegistryEntryAndTableISets) {
  const Material m = b4c("b4c_soft");
  ASSERT_NE(m.strength(), nullptr);
  EXPECT_DOUBLE_EQ(m.shear_modulus(), 197.0);
  EXPECT_DOUBLE_EQ(m.def().params.get("sigma_fmax"), 2.0);
  EXPECT_DOUBLE_EQ(m.def().params.get("P_i0"), 2.3);
  EXPECT_DOUBLE_EQ(b4c("b4c_hard").def().params.get("sigma_fmax"), 8.5);
  EXPECT_DOUBLE_EQ(b4c("b4c_adjusted").def().params.get("sigma_i0"), 10.0);
  // The Table I sets select the kinetic failure law (J10, docs/strength.md sec. 4); a deck key
  // still overrides it.
  for (const char* set : {"b4c_hard", "b4c_soft", "b4c_adjusted"})
    EXPECT_DOUBLE_EQ(b4c(set).def().params.get("damage_law"), 1.0) << set;
  EXPECT_DOUBLE_EQ(b4c("b4c_soft", {{"damage_law", 0.0}}).def().params.get("damage_law"), 0.0);
}

TEST(B4cStrength, LimitAtGivenPressureDamageAndRateMatchesHandValues) {
  // Hand values (Eqs. 1-4, T_i = 0.26, T_f = 0, C = 0.005, eps* = 1e5):
  //   (c) P = 8, D = 0.5:  sigma_i = 12.25455, sigma_f = 1.28347, factor 1.057565 -> 7.15866
  //   (b) P = 8, D = 0.5:  sigma_i = 13.23257, sigma_f = 1.95021 -> 8.02838
  //   (c) P = -0.1 (tension), D = 0: 10 (P + 0.26)/6.26 * 1.057565 = 0.270304
  struct Case {
    const char* set;
    double P, D, expect;
  } cases[] = {{"b4c_adjusted", 8.0, 0.5, 7.158665},
               {"b4c_soft", 8.0, 0.5, 8.028385},
               {"b4c_adjusted", -0.1, 0.0, 0.270304}};
  for (const Case& c : cases) {
    const Material m = b4c(c.set);
    ParticleStore ps = store_for(m, 1, 2.51);
    ps.enable(F::strain_rate.index);
    set_state(ps, 0, rho_at(c.P), c.D, 0.1);  // 0.1 /us = 1e5 /s
    m.update(ps, 0, 1);
    EXPECT_NEAR(ps[F::pressure][0], c.P, 1e-9) << c.set;
    EXPECT_NEAR(ps[F::equivalent_stress][0], c.expect, 1e-5) << c.set << " P " << c.P;
    EXPECT_NEAR(strength::equivalent_stress(ps[F::deviatoric_stress][0]), c.expect, 1e-5);
    // The solver's c is c_L = sqrt(c_B^2 + 4G/(3 rho)) by default (R3).
    const double cb = strength::bulk_sound_speed(strength::b4c_adjusted(), rho_at(c.P));
    EXPECT_NEAR(ps[F::sound_speed][0], std::sqrt(cb * cb + 4 * 197.0 / (3 * rho_at(c.P))), 1e-12);
  }
}

TEST(B4cStrength, CorrectStateGrowsDamageAndBulking) {
  const Material m = b4c("b4c_adjusted", {{"damage_law", 0.0}});  // JH-2 accumulation (J9)
  ParticleStore ps = store_for(m, 2, 2.51);
  ps.enable(F::strain_rate.index);
  set_state(ps, 0, rho_at(8.0), 0.0, 0.1);  // far beyond sigma_i: JH-2 damage, bulking
  set_state(ps, 1, rho_at(8.0), 0.0, 0.1);
  ps[F::deviatoric_stress][1] = SymTensor3{2, -1, -1, 0, 0, 0};  // sigma_eq = 3 < sigma_i: elastic
  m.correct_state(ps, 0, 2, 1e-3);
  // Particle 0: d eps_p = (40*1.5 - 12.254*1.0576)/(3G) = 0.0796 >> eps_f = 0.001 (P*+T*)^0.5
  // -> fully failed in one step, limit sigma_f(P_new), positive bulking pressure.
  EXPECT_DOUBLE_EQ(ps[F::damage][0], 1.0);
  EXPECT_GT(ps[F::bulking_pressure][0], 0.0);
  EXPECT_GT(ps[F::plastic_strain][0], 0.07);
  const double P_new = 8.0 + ps[F::bulking_pressure][0];
  const strength::JhParams c = strength::b4c_adjusted();
  EXPECT_NEAR(ps[F::equivalent_stress][0], strength::strength_limit(c, P_new, 1.0, 0.1), 1e-9);
  // Particle 1 is untouched.
  EXPECT_EQ(ps[F::damage][1], 0.0);
  EXPECT_EQ(ps[F::bulking_pressure][1], 0.0);
  EXPECT_NEAR(ps[F::equivalent_stress][1], 3.0, 1e-12);
  // The next EOS update sees the bulking: p = P(mu) + dP.
  m.update(ps, 0, 1);
  EXPECT_NEAR(ps[F::pressure][0], P_new, 1e-9);
}

TEST(B4cStrength, KineticLawOption) {
  const Material m = b4c("b4c_adjusted", {{"tau_f", 0.01}});  // kinetic law: the set's default
  ParticleStore ps = store_for(m, 1, 2.51);
  ps.enable(F::strain_rate.index);
  set_state(ps, 0, rho_at(8.0), 0.0, 0.1);
  m.correct_state(ps, 0, 1, 1e-3);
  EXPECT_NEAR(ps[F::damage][0], 1.0 - std::exp(-0.1), 1e-12);  // 1 - exp(-dt/tau_f)
}

TEST(B4cStrength, DeckErrorsNameTheKey) {
  auto err = [](std::vector<std::pair<std::string, double>> o) {
    try {
      resolve_material("b4c", "b4c_soft", "", o, "deck.toml:3", "johnson_holmquist");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err({{"sigma_imax", 5.0}}).find("'sigma_imax'"), std::string::npos);  // < sigma_i0
  EXPECT_NE(err({{"sigma_fmax", 0.5}}).find("'sigma_fmax'"), std::string::npos);  // < sigma_f0
  EXPECT_NE(err({{"HEL", 5.0}}).find("'HEL'"), std::string::npos);                // < P_HEL
  EXPECT_NE(err({{"damage_law", 0.5}}).find("'damage_law'"), std::string::npos);
  EXPECT_NE(err({{"G", -1.0}}).find("'G'"), std::string::npos);
  EXPECT_EQ(err({}), "");
  // The model needs the B4C EOS.
  try {
    resolve_material("x", "cu_ofhc", "", {}, "deck.toml:9", "johnson_holmquist");
    ADD_FAILURE() << "accepted johnson_holmquist on a Mie-Grueneisen EOS";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b4c_polynomial"), std::string::npos);
  }
}

}  // namespace
}  // namespace csph
