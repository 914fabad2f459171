#include <gtest/gtest.h>

#include <numbers>

#include "csph/kernels/kernels.hpp"
#include "csph/materials/eos.hpp"
#include "csph/materials/library.hpp"
#include "csph/materials/material.hpp"

using namespace csph;

template <class K>
void check_kernel() {
  const double h = 0.7;
  // Normalisation: integral of W over the ball of radius 2h is 1 (Simpson in r).
  const int n = 4000;
  const double R = kernels::kSupport * h, dr = R / n;
  double s = 0;
  for (int k = 0; k <= n; ++k) {
    const double r = k * dr, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    s += w * 4 * std::numbers::pi * r * r * K::w(r, h);
  }
  EXPECT_NEAR(s * dr / 3, 1.0, 1e-8) << K::name;
  // Gradient against a central difference.
  for (double r = 0.05; r < R; r += 0.05) {
    const double fd = (K::w(r + 1e-6, h) - K::w(r - 1e-6, h)) / 2e-6;
    EXPECT_NEAR(K::grad(r, h), fd, 1e-6 * (1 + std::abs(fd))) << K::name << " r=" << r;
    EXPECT_LE(K::grad(r, h), 0.0);
  }
  EXPECT_EQ(K::w(R, h), 0.0);
  EXPECT_EQ(K::grad(R * 1.01, h), 0.0);
}

TEST(Kernels, CubicSplineNormalisedWithConsistentGradient) {
  check_kernel<kernels::CubicSpline>();
}
TEST(Kernels, WendlandC2NormalisedWithConsistentGradient) {
  check_kernel<kernels::WendlandC2>();
}

// c^2 must equal dp/drho along an isentrope (de = p/rho^2 drho), for every library set.
TEST(Eos, SoundSpeedIsIsentropicDerivative) {
  for (const auto& set : material_library()) {
    MaterialDef d = resolve_material("m", set.name, "", {}, "test");
    Material m(d);
    // An explosive's c is the Riemann parameter of shell-paper Eq. 14, not the isentropic c
    // (test_explosive_eos.cpp checks it).
    if (m.reactive()) continue;
    const double rho0 = m.rho0();
    for (double comp : {0.9, 1.0, 1.2, 1.5}) {
      const double rho = rho0 * comp;
      const double e = std::max(0.0, m.eos().energy_from_pressure(rho, 0.0)) + 0.5;
      const double dr = 1e-6 * rho;
      const double p0 = m.eos().eval(rho, e).p;
      auto p_at = [&](double r) {
        // second-order isentropic step from (rho, e)
        const double ee = e + p0 / (rho * rho) * (r - rho);
        return m.eos().eval(r, ee).p;
      };
      const double dpdr = (p_at(rho + dr) - p_at(rho - dr)) / (2 * dr);
      const EosResult r = m.eos().eval(rho, e);
      if (dpdr <= 0) continue;  // below the c floor
      EXPECT_NEAR(r.c * r.c, dpdr, 1e-5 * dpdr) << set.name << " rho/rho0=" << comp;
    }
  }
}

TEST(Eos, MieGruneisenHugoniotMatchesUsUp) {
  // On the Hugoniot from (rho0, e = 0, p = 0) the state with particle velocity up has
  // p = rho0 (c0 + s up) up and rho = rho0 Us/(Us - up), e = up^2/2.
  MaterialDef d = resolve_material("cu", "cu_ofhc", "", {}, "test");
  Material m(d);
  const double c0 = 3.94, s = 1.489, rho0 = 8.93;
  for (double up : {0.2, 0.5, 1.0, 2.0}) {
    const double us = c0 + s * up;
    const double rho = rho0 * us / (us - up);
    EXPECT_NEAR(m.eos().eval(rho, 0.5 * up * up).p, rho0 * us * up, 1e-9 * rho0 * us * up);
  }
}

TEST(Eos, EnergyFromPressureInvertsPressure) {
  for (const auto& set : material_library()) {
    if (set.eos == "b4c_polynomial") continue;  // p(rho) only: no energy term to invert
    Material m(resolve_material("m", set.name, "", {}, "test"));
    const double rho = 1.1 * m.rho0();
    const double e = m.eos().energy_from_pressure(rho, 3.0);
    EXPECT_NEAR(m.eos().eval(rho, e).p, 3.0, 1e-10) << set.name;
  }
}

TEST(Materials, BadParametersAreRejectedWithTheKey) {
  try {
    resolve_material("pb", "pb_shell_paper", "", {{"c0", -1.0}}, "deck.toml:3 [materials.pb]");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c0"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("deck.toml:3"), std::string::npos);
  }
  EXPECT_THROW(resolve_material("pb", "no_such_set", "", {}, "x"), InputError);
  EXPECT_THROW(resolve_material("pb", "pb_shell_paper", "", {{"gama", 1.0}}, "x"), InputError);
}
