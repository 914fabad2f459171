#include <gtest/gtest.h>

#include <random>

#include "cloud_testing.hpp"
#include "csph/physics/gradients.hpp"
#include "csph/physics/pair_loop.hpp"

using namespace csph;

namespace {
void check_conservation(contact::SolverKind solver, kernels::KernelKind kernel,
                        bool correct = false, bool reconstruct = false) {
  ParticleStore ps;
  cloudtest::random_state(ps, 2000, 5);
  std::mt19937 g(9);
  std::uniform_real_distribution<double> U(-1, 1);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    // Arbitrary symmetric corrections and slopes: conservation must not depend on them.
    ps[F::kernel_correction][i] = {1 + 0.3 * U(g), 1 + 0.3 * U(g), 1 + 0.3 * U(g),
                                   0.2 * U(g),     0.2 * U(g),     0.2 * U(g)};
    ps[F::pressure_gradient][i] = {U(g), U(g), U(g)};
    ps[F::strain_rate][i] = {U(g), U(g), U(g), U(g), U(g), U(g)};
  }
  NeighborList nl;
  cloudtest::list_within_h(ps, nl);
  PairWorkspace ws;
  PairOptions opt;
  opt.kernel = kernel;
  opt.solver = solver;
  opt.correct = correct;
  opt.reconstruct = reconstruct;
  const PairStats st = compute_pair_rates(ps, nl, opt, ws);
  EXPECT_GT(st.interacting_pairs, 10000);
  Vec3 P{};
  double E = 0, Pscale = 0, Escale = 0;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    const double m = ps[F::mass][i];
    const Vec3 a = ps[F::acceleration][i], v = ps[F::velocity][i];
    P += m * a;
    Pscale += m * norm(a);
    const double dE = m * (dot(v, a) + ps[F::energy_rate][i]);
    E += dE;
    Escale += m * (std::abs(dot(v, a)) + std::abs(ps[F::energy_rate][i]));
  }
  EXPECT_LT(norm(P), 1e-13 * Pscale);
  EXPECT_LT(std::abs(E), 1e-13 * Escale);
}

}  // namespace

TEST(PairLoop, DukowiczConservesMomentumAndEnergyToRoundOff) {
  check_conservation(contact::SolverKind::dukowicz, kernels::KernelKind::wendland_c2);
}
TEST(PairLoop, CorrectedReconstructedPairTermsConserveToRoundOff) {
  check_conservation(contact::SolverKind::dukowicz, kernels::KernelKind::wendland_c2, true, true);
}
TEST(PairLoop, AcousticConservesMomentumAndEnergyToRoundOff) {
  check_conservation(contact::SolverKind::acoustic, kernels::KernelKind::cubic_spline);
}

TEST(PairLoop, TwoParticleHeadOnCollisionIsSymmetric) {
  ParticleStore ps;
  ps.resize_owned(2);
  for (int i = 0; i < 2; ++i) {
    ps[F::mass][i] = 1e-3;
    ps[F::density][i] = 1.0;
    ps[F::pressure][i] = 0.0;
    ps[F::sound_speed][i] = 1.0;
    ps[F::hugoniot_slope][i] = 1.2;
    ps[F::pressure_floor][i] = 0.0;
    ps[F::smoothing_length][i] = 0.12;
  }
  ps[F::position][0] = {0, 0, 0};
  ps[F::position][1] = {0.1, 0, 0};
  ps[F::velocity][0] = {0.5, 0, 0};
  ps[F::velocity][1] = {-0.5, 0, 0};
  std::vector<double> r = {0.12, 0.12};
  NeighborList nl;
  build_neighbor_list(ps[F::position], r, 2, nl);
  PairWorkspace ws;
  compute_pair_rates(ps, nl, {}, ws);
  // They repel, are compressed and heated equally.
  EXPECT_LT(ps[F::acceleration][0].x, 0.0);
  EXPECT_DOUBLE_EQ(ps[F::acceleration][0].x, -ps[F::acceleration][1].x);
  EXPECT_GT(ps[F::density_rate][0], 0.0);
  EXPECT_DOUBLE_EQ(ps[F::density_rate][0], ps[F::density_rate][1]);
  EXPECT_DOUBLE_EQ(ps[F::energy_rate][0], ps[F::energy_rate][1]);
}

// On a lattice with v = alpha x the continuity rate must be -rho div v = -3 alpha rho in the
// interior, and the acceleration must vanish for a uniform pressure.
TEST(PairLoop, UniformExpansionOnLatticeGivesMinusRhoDivV) {
  ParticleStore ps;
  NeighborList nl;
  const int n = 14;
  const double dx = 0.1, alpha = 0.01;
  cloudtest::lattice(ps, nl, n, n, n, {dx, dx, dx}, {0.5 * dx, 0.5 * dx, 0.5 * dx}, 1.2 * dx,
                     [&](const Vec3& x) { return alpha * x; });
  PairWorkspace ws;
  compute_pair_rates(ps, nl, {}, ws);
  const std::size_t mid = static_cast<std::size_t>((7 * n + 7) * n + 7);
  EXPECT_NEAR(ps[F::density_rate][mid], -3 * alpha, 0.02 * 3 * alpha);  // lattice sum error ~1.5 %
  EXPECT_NEAR(norm(ps[F::acceleration][mid]), 0.0, 1e-9);
  // de/dt = (p/rho^2) drho/dt
  EXPECT_NEAR(ps[F::energy_rate][mid], 2.0 * ps[F::density_rate][mid], 1e-3 * 6 * alpha);
}

// E37b: at a free surface the pair direction (M_i^-1 + M_j^-1)/2 is not the particle's own
// corrected gradient, so the continuity misses a linear field's divergence there; with each
// side's own M^-1 (run.continuity_gradient = "own") it is exact.
TEST(PairLoop, OwnContinuityGradientIsExactAtAFreeSurface) {
  ParticleStore ps;
  NeighborList nl;
  const int n = 9;  // a cubic block; the particle at the centre of the x = 0 face is one-sided
  const double dx = 0.1, alpha = 0.01;
  cloudtest::lattice(ps, nl, n, n, n, {dx, dx, dx}, {}, 1.2 * dx, [&](const Vec3& x) {
    return Vec3{0.0, -alpha * x.y, -alpha * x.z};  // div v = -2 alpha
  });
  PairWorkspace ws;
  compute_gradients(ps, nl, kernels::KernelKind::wendland_c2, ws);
  const std::size_t face = static_cast<std::size_t>((0 * n + 4) * n + 4);
  const std::size_t inner = static_cast<std::size_t>((4 * n + 4) * n + 4);
  PairOptions opt;
  opt.correct = true;
  compute_pair_rates(ps, nl, opt, ws);
  const double pair_face = ps[F::density_rate][face];
  EXPECT_NEAR(ps[F::density_rate][inner], 2.0 * alpha, 1e-9);  // full support: exact either way
  EXPECT_GT(std::abs(pair_face - 2.0 * alpha), 0.01 * 2.0 * alpha);  // measured: 2.3 % off
  opt.own_continuity_gradient = true;
  compute_pair_rates(ps, nl, opt, ws);
  EXPECT_NEAR(ps[F::density_rate][face], 2.0 * alpha, 1e-9);
  EXPECT_NEAR(ps[F::density_rate][inner], 2.0 * alpha, 1e-9);
  // Momentum and energy keep the pair direction: the same rates as with "pair".
  const Vec3 a_own = ps[F::acceleration][face];
  const double e_own = ps[F::energy_rate][face];
  opt.own_continuity_gradient = false;
  compute_pair_rates(ps, nl, opt, ws);
  EXPECT_EQ(a_own.x, ps[F::acceleration][face].x);
  EXPECT_EQ(e_own, ps[F::energy_rate][face]);
}

// With the kernel-gradient correction the continuity rate is exact for a linear velocity field
// even on an anisotropic lattice (layers compressed 2.5x along x, as behind a planar shock).
TEST(PairLoop, CorrectedContinuityIsExactOnAnisotropicLattice) {
  ParticleStore ps;
  NeighborList nl;
  const int nx = 24, n = 8;  // interior particles and their neighbours have full support
  const double dx = 0.04, dy = 0.1, alpha = 0.01;
  cloudtest::lattice(ps, nl, nx, n, n, {dx, dy, dy}, {}, 1.2 * std::cbrt(dx * dy * dy),
                     [&](const Vec3& x) {
                       return Vec3{alpha * x.x, 0.5 * alpha * x.y, 0.0};
                     });
  PairWorkspace ws;
  compute_gradients(ps, nl, kernels::KernelKind::wendland_c2, ws);
  PairOptions opt;
  opt.correct = true;
  compute_pair_rates(ps, nl, opt, ws);
  const std::size_t mid = static_cast<std::size_t>((12 * n + 4) * n + 4);
  EXPECT_NEAR(ps[F::density_rate][mid], -1.5 * alpha, 1e-9);
  EXPECT_NEAR(ps[F::strain_rate][mid].xx, alpha, 1e-12);
  EXPECT_NEAR(ps[F::strain_rate][mid].yy, 0.5 * alpha, 1e-12);
  EXPECT_NEAR(norm(ps[F::acceleration][mid]), 0.0, 1e-9);
  // The pair-mean continuity (E47, run.continuity = "mean") is exact here too.
  opt.mean_continuity = true;
  compute_pair_rates(ps, nl, opt, ws);
  EXPECT_NEAR(ps[F::density_rate][mid], -1.5 * alpha, 1e-9);
}
