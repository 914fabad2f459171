#include <gtest/gtest.h>

#include <random>

#include "csph/contact/riemann.hpp"

using namespace csph::contact;

namespace {
// Oracle: bisection on the difference of the two wave curves (physics-notes section 4, caution 3).
Star bisect(const Side& L, const Side& R) {
  const double umax = L.u + L.c / (2 * L.s), umin = R.u - R.c / (2 * R.s);
  const double plmin = L.p - L.rho * L.c * L.c / (4 * L.s),
               prmin = R.p - R.rho * R.c * R.c / (4 * R.s);
  auto PL = [&](double u) { return plmin - L.rho * L.s * std::abs(u - umax) * (u - umax); };
  auto PR = [&](double u) { return prmin + R.rho * R.s * std::abs(u - umin) * (u - umin); };
  double lo = std::min({L.u, R.u, umin, umax}) - 100, hi = std::max({L.u, R.u, umin, umax}) + 100;
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (lo + hi);
    (PL(m) - PR(m) > 0 ? lo : hi) = m;
  }
  const double u = 0.5 * (lo + hi);
  return {u, 0.5 * (PL(u) + PR(u))};
}
}  // namespace

TEST(Dukowicz, CopperOnCopperImpedanceMatch) {
  // physics-notes section 4 worked example: Cu -> Cu at 1 km/s.
  const Side L{8.93, 1.0, 0.0, 3.94, 1.489}, R{8.93, 0.0, 0.0, 3.94, 1.489};
  const Star s = dukowicz(L, R);
  EXPECT_NEAR(s.u, 0.5, 1e-12);
  EXPECT_NEAR(s.p, 20.916, 5e-4);
  // Exact linear-Hugoniot match: p = rho0 (c + s up) up with up = 0.5.
  EXPECT_NEAR(s.p, 8.93 * (3.94 + 1.489 * 0.5) * 0.5, 1e-10);
}

TEST(Dukowicz, DissimilarImpedanceMatch) {
  // Cu flyer at 1.5 km/s on Al: solve rho_cu(c+s w) w = rho_al (c + s u) u with w = 1.5 - u.
  const Side L{8.93, 1.5, 0.0, 3.94, 1.489}, R{2.703, 0.0, 0.0, 5.24, 1.40};
  const Star s = dukowicz(L, R);
  const double w = 1.5 - s.u;
  EXPECT_NEAR(8.93 * (3.94 + 1.489 * w) * w, 2.703 * (5.24 + 1.40 * s.u) * s.u, 1e-9);
  EXPECT_NEAR(s.p, 2.703 * (5.24 + 1.40 * s.u) * s.u, 1e-9);
}

TEST(Dukowicz, MirrorSymmetry) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3), P(-5, 50), C(0.5, 8), S(0.8, 2.0), Rh(0.5, 12);
  for (int k = 0; k < 20000; ++k) {
    const Side L{Rh(rng), U(rng), P(rng), C(rng), S(rng)},
        R{Rh(rng), U(rng), P(rng), C(rng), S(rng)};
    const Star a = dukowicz(L, R);
    const Side Lm{R.rho, -R.u, R.p, R.c, R.s}, Rm{L.rho, -L.u, L.p, L.c, L.s};
    const Star b = dukowicz(Lm, Rm);
    ASSERT_NEAR(a.u, -b.u, 1e-9 * (1 + std::abs(a.u)));
    ASSERT_NEAR(a.p, b.p, 1e-9 * (1 + std::abs(a.p)));
  }
}

TEST(Dukowicz, AgreesWithBisectionOracle) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3, 3), P(-5, 50), C(0.0, 8), S(0.8, 2.0), Rh(0.5, 12);
  for (int k = 0; k < 50000; ++k) {
    const Side L{Rh(rng), U(rng), P(rng), C(rng), S(rng)},
        R{Rh(rng), U(rng), P(rng), C(rng), S(rng)};
    const Star a = dukowicz(L, R), b = bisect(L, R);
    ASSERT_NEAR(a.u, b.u, 1e-8 * (1 + std::abs(b.u))) << k;
    ASSERT_NEAR(a.p, b.p, 1e-7 * (1 + std::abs(b.p))) << k;
  }
}

TEST(Dukowicz, UniformStateIsFixedPoint) {
  const Side L{2.0, 0.3, 4.0, 3.0, 1.3};
  const Star s = dukowicz(L, L);
  EXPECT_NEAR(s.u, 0.3, 1e-13);
  EXPECT_NEAR(s.p, 4.0, 1e-12);
}

TEST(Acoustic, ImpedanceMatchAndSymmetry) {
  const Side L{8.93, 1.0, 0.0, 3.94, 1.489}, R{2.703, 0.0, 0.0, 5.24, 1.40};
  const Star s = acoustic(L, R);
  const double zl = 8.93 * 3.94, zr = 2.703 * 5.24;
  EXPECT_NEAR(s.u, zl / (zl + zr), 1e-14);
  EXPECT_NEAR(s.p, zl * zr / (zl + zr), 1e-12);
  const Star m = acoustic({R.rho, -R.u, R.p, R.c, R.s}, {L.rho, -L.u, L.p, L.c, L.s});
  EXPECT_NEAR(s.u, -m.u, 1e-14);
  EXPECT_NEAR(s.p, m.p, 1e-12);
}
