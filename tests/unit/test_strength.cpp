#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "csph/materials/damage/tensile.hpp"
#include "csph/materials/strength/hypoelastic.hpp"
#include "csph/materials/strength/johnson_holmquist.hpp"
#include "csph/materials/strength/riemann_params.hpp"
#include "csph/materials/strength/von_mises.hpp"

using namespace csph;
using namespace csph::strength;

namespace {

SymTensor3 random_deviator(std::mt19937& g, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return SymTensor3{u(g), u(g), u(g), u(g), u(g), u(g)}.deviator();
}

Tensor3 random_tensor(std::mt19937& g, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Tensor3 t;
  for (auto& row : t.m)
    for (double& v : row) v = u(g);
  return t;
}

double ddot2(const SymTensor3& a, const SymTensor3& b) {
  return a.xx * b.xx + a.yy * b.yy + a.zz * b.zz + 2 * (a.xy * b.xy + a.yz * b.yz + a.zx * b.zx);
}

Tensor3 diag(double a, double b, double c) {
  Tensor3 t;
  t.m[0][0] = a, t.m[1][1] = b, t.m[2][2] = c;
  return t;
}

}  // namespace

// ---- Hypoelasticity and radial return ----

TEST(RadialReturn, LandsOnYieldSurface) {
  std::mt19937 g(1);
  const double G = 50.0;
  for (int k = 0; k < 1000; ++k) {
    SymTensor3 S = random_deviator(g, 3.0);
    const SymTensor3 S0 = S;
    const double se = equivalent_stress(S);
    const double Y = 0.1 * se + 0.8 * se * (k % 7) / 7.0;
    const ReturnResult r = radial_return(S, Y, G);
    ASSERT_TRUE(r.plastic);
    EXPECT_NEAR(equivalent_stress(S), Y, 1e-12 * Y);
    EXPECT_NEAR(r.dep, (se - Y) / (3 * G), 1e-14 * se);
    EXPECT_NEAR(ddot2(S, S0), std::sqrt(S.ddot() * S0.ddot()), 1e-12 * S0.ddot());  // radial
  }
}

TEST(RadialReturn, LeavesElasticStatesAlone) {
  std::mt19937 g(2);
  for (int k = 0; k < 100; ++k) {
    SymTensor3 S = random_deviator(g, 1.0);
    const SymTensor3 S0 = S;
    const ReturnResult r = radial_return(S, 1.0001 * equivalent_stress(S), 10.0);
    EXPECT_TRUE(!r.plastic && r.dep == 0.0);
    EXPECT_TRUE(S.xx == S0.xx && S.yy == S0.yy && S.xy == S0.xy && S.yz == S0.yz && S.zx == S0.zx);
  }
  SymTensor3 S{1, -1, 0, 0.5, 0, 0};
  radial_return(S, 0.0, 10.0);  // no strength
  EXPECT_EQ(S.ddot(), 0.0);
}

TEST(Hypoelastic, EquivalentMeasures) {
  // Uniaxial stress S = dev(diag(s, 0, 0)): sigma_eq = |s|.
  EXPECT_NEAR(equivalent_stress(SymTensor3{3.0, 0, 0, 0, 0, 0}), 3.0, 1e-14);
  // Incompressible uniaxial stress: eps_eq = eps_dot; uniaxial strain: 2/3 eps_dot.
  EXPECT_NEAR(equivalent_strain_rate(diag(0.2, -0.1, -0.1)), 0.2, 1e-15);
  EXPECT_NEAR(equivalent_strain_rate(diag(0.3, 0, 0)), 0.2, 1e-15);
  // Simple shear dv_x/dy = g: eps_eq = g/sqrt(3).
  Tensor3 sh;
  sh.m[0][1] = 0.6;
  EXPECT_NEAR(equivalent_strain_rate(sh), 0.6 / std::sqrt(3.0), 1e-15);
}

TEST(Jaumann, RateOfPureRotationIsOrthogonalToS) {
  std::mt19937 g(3);
  for (int k = 0; k < 200; ++k) {
    const SymTensor3 S = random_deviator(g, 2.0);
    const Tensor3 W = spin(random_tensor(g, 5.0));
    const SymTensor3 rate = jaumann_rate(S, W, 100.0);  // D = 0
    EXPECT_NEAR(ddot2(S, rate), 0.0, 1e-12 * S.ddot() * 5.0);
  }
}

TEST(Jaumann, FiniteRotationStepsKeepInvariant) {
  std::mt19937 g(4);
  SymTensor3 S = random_deviator(g, 2.0);
  const double inv0 = S.ddot();
  const Tensor3 W = spin(random_tensor(g, 3.0));
  for (int k = 0; k < 10000; ++k) S = advance_deviatoric(S, W, 100.0, 0.05);  // |W| dt ~ 0.1
  EXPECT_NEAR(S.ddot(), inv0, 1e-12 * inv0);
  EXPECT_NEAR(S.trace(), 0.0, 1e-12);
}

TEST(Jaumann, RotationAboutZMatchesCayleyAngle) {
  // L = W with dv_x/dy = -w, dv_y/dx = w (rigid rotation at rate w about z): S rotates by
  // 2 atan(w dt/2) per step.
  const double w = 2.0, dt = 0.01;
  Tensor3 L;
  L.m[0][1] = -w, L.m[1][0] = w;
  SymTensor3 S{1.0, -1.0, 0.0, 0.0, 0.0, 0.0};
  const int n = 100;
  for (int k = 0; k < n; ++k) S = advance_deviatoric(S, L, 1.0, dt);
  const double th = n * 2.0 * std::atan(0.5 * w * dt);
  EXPECT_NEAR(S.xx, std::cos(2 * th), 1e-12);
  EXPECT_NEAR(S.yy, -std::cos(2 * th), 1e-12);
  EXPECT_NEAR(S.xy, std::sin(2 * th), 1e-12);
  // Third-order local angle error (w dt)^3/12 per step.
  EXPECT_NEAR(th, w * n * dt, 1.01 * n * std::pow(w * dt, 3) / 12.0);
}

TEST(Jaumann, StretchGivesElasticDeviator) {
  const double G = 30.0, e = 0.01, dt = 0.1;
  const SymTensor3 S = advance_deviatoric({}, diag(e, 0, 0), G, dt);
  EXPECT_NEAR(S.xx, 2 * G * e * dt * 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(S.yy, -2 * G * e * dt / 3.0, 1e-14);
  EXPECT_NEAR(equivalent_stress(S), 2 * G * e * dt, 1e-13);  // uniaxial strain: 2G eps
}

TEST(VonMises, UniaxialStrainYieldsAtY) {
  const VonMisesParams vm{40.0, 0.5};
  ASSERT_TRUE(validate(vm).empty());
  SymTensor3 S;
  double eps_p = 0;
  for (int k = 0; k < 100; ++k) eps_p += von_mises_update(vm, diag(-0.01, 0, 0), 0.1, 2.7, S).dep;
  EXPECT_NEAR(equivalent_stress(S), 0.5, 1e-12);
  // d eps_p = (2/3) d eps in uniaxial strain, after the elastic part Y/(2G).
  EXPECT_NEAR(eps_p, 2.0 / 3.0 * (0.1 * 100 * 0.01 - 0.5 / (2 * 40.0)), 1e-12);
  EXPECT_NE(validate(VonMisesParams{-1.0, 0.5}).find("G"), std::string::npos);
  EXPECT_NE(validate(VonMisesParams{1.0, -0.5}).find("Y"), std::string::npos);
}

// ---- Boron carbide strength (Eqs. 1-4) ----

TEST(B4C, TableIEvaluated) {
  // physics-notes 7.1 "Table I evaluated" (T_i = 0.26, T_f = 0, eps* = 1).
  const double P[4] = {2, 5, 10, 20};
  const double si_ab[4] = {5.91, 11.30, 13.76, 14.28}, si_c[4] = {3.61, 8.40, 13.33, 14.28};
  const double sf_a[4] = {2.00, 5.00, 7.66, 8.45}, sf_b[4] = {1.00, 1.78, 1.98, 2.00},
               sf_c[4] = {0.33, 0.83, 1.49, 1.90};
  const JhParams a = b4c_hard(), b = b4c_soft(), c = b4c_adjusted();
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(P[k]);
    EXPECT_NEAR(curve_strength(a.intact, P[k]), si_ab[k], 0.01);
    EXPECT_NEAR(curve_strength(b.intact, P[k]), si_ab[k], 0.01);
    EXPECT_NEAR(curve_strength(c.intact, P[k]), si_c[k], 0.01);
    EXPECT_NEAR(curve_strength(a.failed, P[k]), sf_a[k], 0.01);
    EXPECT_NEAR(curve_strength(b.failed, P[k]), sf_b[k], 0.01);
    EXPECT_NEAR(curve_strength(c.failed, P[k]), sf_c[k], 0.01);
    // Eq. 1 at D = 0, 1 and 0.25, no rate effect.
    EXPECT_NEAR(strength_limit(c, P[k], 0.0, 0.0), si_c[k], 0.01);
    EXPECT_NEAR(strength_limit(c, P[k], 1.0, 0.0), sf_c[k], 0.01);
    EXPECT_NEAR(strength_limit(a, P[k], 0.25, 0.0), 0.75 * si_ab[k] + 0.25 * sf_a[k], 0.01);
  }
  // With rate: (c) at P = 5, D = 0.5, eps_dot = 1e4 /s = 1e-2 /us.
  EXPECT_NEAR(strength_limit(c, 5.0, 0.5, 1e-2), 0.5 * (8.40 + 0.83) * (1 + 0.005 * std::log(1e4)),
              0.01);
  // Default JhParams is the (c) set; sigma_i^max equals A sigma_HEL of JH-2 (physics-notes 7.3).
  EXPECT_EQ(JhParams{}.intact.sigma0, 10.0);
  EXPECT_NEAR(sigma_hel(c), 15.435, 1e-12);
  EXPECT_NEAR(0.927 * sigma_hel(c), c.intact.sigma_max, 0.02);
}

TEST(B4C, Eq2ContinuousInValueAndSlopeAtP0) {
  for (const JhParams& p : {b4c_hard(), b4c_soft(), b4c_adjusted()}) {
    for (const StrengthCurve& c : {p.intact, p.failed}) {
      const double h = 1e-7;
      EXPECT_NEAR(curve_strength(c, c.P0 + h), curve_strength(c, c.P0 - h), 1e-6);
      EXPECT_NEAR(curve_strength(c, c.P0), c.sigma0, 1e-14);
      EXPECT_NEAR(curve_slope(c, c.P0 + 1e-12), curve_slope(c, c.P0 - 1e-12), 1e-9);
      const double fd_hi = (curve_strength(c, c.P0 + 2e-5) - curve_strength(c, c.P0 + 1e-5)) / 1e-5;
      const double fd_lo = (curve_strength(c, c.P0 - 1e-5) - curve_strength(c, c.P0 - 2e-5)) / 1e-5;
      EXPECT_NEAR(fd_hi, fd_lo, 1e-4);
      EXPECT_NEAR(
          curve_slope(c, c.P0 + 3.0),
          (curve_strength(c, c.P0 + 3.0 + 1e-6) - curve_strength(c, c.P0 + 3.0 - 1e-6)) / 2e-6,
          1e-6);
      EXPECT_LE(curve_strength(c, 1e3), c.sigma_max);
      EXPECT_EQ(curve_strength(c, -c.T - 1.0), 0.0);  // clamped below -T
    }
  }
}

TEST(B4C, StrainRateFactor) {
  const double C = 0.005, e0 = 1e-6;
  EXPECT_EQ(rate_factor(C, 0.0, e0), 1.0);
  EXPECT_EQ(rate_factor(C, 0.5e-6, e0), 1.0);  // eps* < 1 clamped: never below 1
  EXPECT_NEAR(rate_factor(C, 1e-6 * std::exp(2.0), e0), 1.01, 1e-14);
  EXPECT_NEAR(rate_factor(C, 0.1, e0), 1.0 + C * std::log(1e5), 1e-14);  // 1e5 /s: 1.0576
  const JhParams p = b4c_adjusted();
  EXPECT_NEAR(strength_limit(p, 10.0, 0.3, 0.1),
              strength_limit(p, 10.0, 0.3, 0.0) * (1 + C * std::log(1e5)), 1e-13);
}

TEST(B4C, TensileLimitInterpolatesWithDamage) {
  const JhParams p;
  EXPECT_EQ(tensile_limit(p, 0.0), 0.26);
  EXPECT_NEAR(tensile_limit(p, 0.5), 0.13, 1e-15);
  EXPECT_EQ(tensile_limit(p, 1.0), 0.0);
  JhState st;
  const JhStep s = jh_update(p, Tensor3{}, 1e-3, 0.9 * p.rho0, st);  // mu = -0.1
  EXPECT_EQ(s.p, -0.26);
}

// ---- Polynomial EOS ----

TEST(B4C, EosSoundSpeedMatchesFiniteDifference) {
  const JhParams p;
  for (double mu : {-0.05, -0.01, 0.01, 0.04, 0.0706, 0.12, 0.25}) {
    const double rho = p.rho0 * (1 + mu), d = 1e-6 * rho;
    const double fd =
        (eos_pressure(p, eos_mu(p, rho + d)) - eos_pressure(p, eos_mu(p, rho - d))) / (2 * d);
    EXPECT_NEAR(bulk_sound_speed(p, rho), std::sqrt(fd), 1e-6) << mu;
  }
  // physics-notes 7.3 derived speeds at rho0.
  EXPECT_NEAR(bulk_sound_speed(p, p.rho0), 9.635, 5e-4);
  EXPECT_NEAR(longitudinal_sound_speed(bulk_sound_speed(p, p.rho0), p.G, p.rho0), 14.05, 5e-3);
  EXPECT_NEAR(shear_sound_speed(p.G, p.rho0), 8.86, 5e-3);
  EXPECT_NEAR(eos_pressure(p, 0.0408), p.P_HEL, 0.01);  // mu_HEL of 7.3
  EXPECT_NEAR(poisson_ratio(p), 0.1702, 1e-4);
}

TEST(B4C, BulkingSatisfiesEnergyBalance) {
  const double K1 = 233, beta = 1.0;
  EXPECT_EQ(bulking_update(0.3, 0.02, K1, beta, 0.0), 0.3);
  EXPECT_EQ(bulking_update(0.3, -0.02, K1, beta, 0.0), 0.3);
  for (double mu : {0.03, 0.0, -0.01}) {
    const double dp0 = 0.4, dU = 0.05, dp = bulking_update(dp0, mu, K1, beta, dU);
    EXPECT_GT(dp, dp0);
    const double x = std::max(K1 * mu + dp0, 0.0), inc = dp - dp0;
    // inc (x + inc/2) = beta K1 dU: potential energy of the increment.
    EXPECT_NEAR(inc * (x + 0.5 * inc), beta * K1 * dU, 1e-12) << mu;
  }
  EXPECT_NEAR(released_elastic_energy(12.0, 6.0, 197.0), (144.0 - 36.0) / (6 * 197.0), 1e-15);
  EXPECT_EQ(released_elastic_energy(6.0, 12.0, 197.0), 0.0);
}

// ---- Failure kinetics ----

TEST(B4C, KineticDamageStaysInRangeAndMonotone) {
  double D = 0;
  for (int k = 0; k < 1000; ++k) {
    const double Dn = damage_kinetic(D, 0.01 * (1 + k % 5), 0.03, k % 3 != 0);
    ASSERT_GE(Dn, D);
    ASSERT_LE(Dn, 1.0);
    D = Dn;
  }
  EXPECT_GT(D, 0.999);
  EXPECT_NEAR(damage_kinetic(0.2, 0.03, 0.03, true), 1 - 0.8 * std::exp(-1.0), 1e-15);
  EXPECT_EQ(damage_kinetic(0.2, 0.03, 0.03, false), 0.2);
  EXPECT_EQ(damage_kinetic(1.0, 1e3, 0.03, true), 1.0);
  EXPECT_NEAR(tau_f_from_h(0.26, 197, 2.51), 0.26 / 8.8593, 1e-4);
}

TEST(B4C, Jh2DamageStaysInRangeAndMonotone) {
  const JhParams p;
  EXPECT_NEAR(failure_strain(p, 10.0), 0.001 * std::sqrt(10.26 / 8.71), 1e-15);
  EXPECT_EQ(failure_strain(p, -1.0), 0.0);
  EXPECT_EQ(damage_jh2(p, 0.3, 1e-5, -1.0), 1.0);  // no ductility beyond -T
  EXPECT_EQ(damage_jh2(p, 0.3, 0.0, 5.0), 0.3);
  double D = 0;
  for (int k = 0; k < 100; ++k) {
    const double Dn = damage_jh2(p, D, 2e-5, 5.0);
    ASSERT_GE(Dn, D);
    ASSERT_LE(Dn, 1.0);
    D = Dn;
  }
  EXPECT_EQ(D, 1.0);
}

TEST(B4C, UniaxialCompressionFailsPastHel) {
  // Uniaxial-strain compression at 1e5 /s: elastic to the HEL, then damage grows monotonically to 1
  // under both laws; the stress never exceeds the current limit.
  for (DamageLaw law : {DamageLaw::jh2_plastic_strain, DamageLaw::kinetic}) {
    JhParams p = b4c_adjusted();
    p.damage_law = law;
    const HelState hel = hel_uniaxial(p, 0.2 / 3.0);  // eps_eq = 2/3 |rate|
    JhState st;
    const double rate = -0.1, dt = 1e-3;  // 1/us, us
    double rho = p.rho0, D = 0, mu_fail = -1;
    for (int k = 0; k < 2500; ++k) {
      rho *= std::exp(-rate * dt);
      const JhStep s = jh_update(p, diag(rate, 0, 0), dt, rho, st);
      ASSERT_GE(st.D, D);
      ASSERT_LE(st.D, 1.0);
      ASSERT_LE(s.sigma_eq, s.sigma_limit * (1 + 1e-12));
      if (D == 0 && st.D > 0) mu_fail = rho / p.rho0 - 1;
      D = st.D;
    }
    EXPECT_GT(D, 0.99);
    EXPECT_NEAR(mu_fail, hel.mu, 2e-4);  // within about one step
    EXPECT_GT(st.dP_bulk, 0.0);
    EXPECT_GT(st.eps_p, 0.0);
  }
}

TEST(B4C, HelOfTheHypoelasticPath) {
  // First crossing of sigma_eq = 2G ln(1 + mu) with sigma_i(P(mu)) f; reference values from an
  // independent scan in mu (step 1e-6): sigma_x = 15.793 (a, b) and 6.507 (c) GPa static, 11.968
  // for (c) at eps* = 1e5.
  const double ref[3] = {15.793, 15.793, 6.507};
  int k = 0;
  for (const JhParams& p : {b4c_hard(), b4c_soft(), b4c_adjusted()}) {
    const HelState h = hel_uniaxial(p);
    EXPECT_NEAR(h.sigma_eq, curve_strength(p.intact, h.P), 1e-9);
    EXPECT_NEAR(h.sigma_x, ref[k++], 2e-3);
  }
  const HelState hc = hel_uniaxial(b4c_adjusted(), 0.1);
  EXPECT_NEAR(hc.sigma_eq, strength_limit(b4c_adjusted(), hc.P, 0.0, 0.1), 1e-9);
  EXPECT_NEAR(hc.sigma_x, 11.968, 2e-3);
}

// ---- Validator ----

TEST(B4C, ValidatorNamesTheParameter) {
  for (const JhParams& p : {JhParams{}, b4c_hard(), b4c_soft(), b4c_adjusted()})
    EXPECT_EQ(validate(p), "");
  auto msg = [](auto edit) {
    JhParams p;
    edit(p);
    return validate(p);
  };
  auto has = [](const std::string& m, const std::string& n) {
    return m.find("'" + n + "'") != m.npos;
  };
  EXPECT_TRUE(has(msg([](JhParams& p) { p.G = -197; }), "G"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.K1 = -1; }), "K1"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.rho0 = 0; }), "rho0"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.K2 = -2000; }), "K2"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.K3 = -1; }), "K3"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.intact.sigma_max = 5.0; }), "sigma_imax"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.failed.sigma_max = 0.5; }), "sigma_fmax"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.intact.T = -0.1; }), "T_i"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.failed.T = -0.1; }), "T_f"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.failed.T = 0.5; }), "T_f"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.intact.sigma0 = 0; }), "sigma_i0"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.intact.P0 = -1; }), "P_i0"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.C = -0.1; }), "C"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.beta = 1.5; }), "beta"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.D1 = 0; }), "D1"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.HEL = 5; }), "HEL"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.tau_f = 0; }), "tau_f"));
  EXPECT_TRUE(has(msg([](JhParams& p) { p.G = NAN; }), "G"));
  EXPECT_NE(validate(RiemannParams{RiemannSpeed::bulk, 40, 0}).find("s_min"), std::string::npos);
}

// ---- Riemann c and s ----

TEST(B4C, RiemannSlopeIsPositive) {
  const JhParams p;
  const UsUpFit f40 = usup_fit(p, 40.0), f60 = usup_fit(p, 60.0), f10 = usup_fit(p, 10.0);
  EXPECT_NEAR(f40.s, 0.317, 0.005);  // physics-notes 7.4: ~0.32 to 40 GPa, ~0.72 to 60 GPa
  EXPECT_NEAR(f60.s, 0.724, 0.005);
  EXPECT_NEAR(f40.c0, 9.30, 0.01);
  EXPECT_LT(f10.s, 0.0);
  RiemannParams r;
  EXPECT_NEAR(riemann_slope(p, r), f40.s, 1e-15);
  r.p_fit_max = 10.0;
  EXPECT_EQ(riemann_slope(p, r), r.s_min);
  const double cb = bulk_sound_speed(p, p.rho0);
  EXPECT_EQ(riemann_speed({RiemannSpeed::bulk}, cb, p.G, p.rho0, 0.0), cb);
  EXPECT_NEAR(riemann_speed({RiemannSpeed::longitudinal}, cb, p.G, p.rho0, 1.0), 14.05, 5e-3);
  EXPECT_NEAR(riemann_speed({RiemannSpeed::damage_weighted}, cb, p.G, p.rho0, 1.0), cb, 1e-14);
  EXPECT_NEAR(riemann_speed({RiemannSpeed::damage_weighted}, cb, p.G, p.rho0, 0.0), 14.05, 5e-3);
}

// ---- Tensile failure ----

TEST(Tensile, CavitationRule) {
  using namespace csph::damage;
  const TensileParams t{1.0};
  ASSERT_TRUE(validate(t).empty());
  EXPECT_NE(validate(TensileParams{0.0}).find("p_cav"), std::string::npos);
  const SymTensor3 S{0.2, -0.1, -0.1, 0.05, 0, 0};
  TensileResult r = apply_tensile_failure(t, false, -0.5, S);  // above -P_cav: unchanged
  EXPECT_TRUE(!r.failed && r.p == -0.5 && r.S.xx == 0.2);
  r = apply_tensile_failure(t, false, -1.0, S);  // exactly at -P_cav: not yet
  EXPECT_FALSE(r.failed);
  r = apply_tensile_failure(t, false, -1.5, S);  // onset: failed, stress-free at once
  EXPECT_TRUE(r.failed && r.newly_failed && r.p == 0.0 && r.S.ddot() == 0.0);
  r = apply_tensile_failure(t, true, -0.1, S);  // failed: no tension at all
  EXPECT_TRUE(r.failed && !r.newly_failed && r.p == 0.0 && r.S.ddot() == 0.0);
  r = apply_tensile_failure(t, true, 2.0, S);  // failed but compressed: carries p and S
  EXPECT_TRUE(r.failed && r.p == 2.0 && r.S.xy == 0.05);
}
