// The smoothing length that follows the arrangement (run.h_adapt = "shape", E115-E116).
#include <gtest/gtest.h>

#include <cmath>

#include "cloud_testing.hpp"
#include "csph/integrate/integrator.hpp"
#include "csph/physics/adaptive_h.hpp"
#include "csph/physics/gradients.hpp"

using namespace csph;

namespace {
// R diag(a, b, c) R^T with R the rotation by `t` about (1, 1, 1)/sqrt(3), as xx yy zz xy yz zx.
void rotated(double a, double b, double c, double t, double m[6]) {
  const double u = 1.0 / std::sqrt(3.0), ct = std::cos(t), st = std::sin(t);
  const double R[3][3] = {
      {ct + u * u * (1 - ct), u * u * (1 - ct) - u * st, u * u * (1 - ct) + u * st},
      {u * u * (1 - ct) + u * st, ct + u * u * (1 - ct), u * u * (1 - ct) - u * st},
      {u * u * (1 - ct) - u * st, u * u * (1 - ct) + u * st, ct + u * u * (1 - ct)}};
  const double d[3] = {a, b, c};
  double M[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) M[i][j] += R[i][k] * d[k] * R[j][k];
  m[0] = M[0][0], m[1] = M[1][1], m[2] = M[2][2], m[3] = M[0][1], m[4] = M[1][2], m[5] = M[2][0];
}
}  // namespace

TEST(AdaptiveH, MomentShapeIsTheEigenvalueRatio) {
  const double iso[6] = {0.7, 0.7, 0.7, 0, 0, 0};
  EXPECT_EQ(moment_shape(iso), 1.0);
  const double diag[6] = {2.0, 1.0, 0.5, 0, 0, 0};
  EXPECT_NEAR(moment_shape(diag), 0.25, 1e-14);
  double m[6];
  rotated(2.0, 1.0, 0.5, 0.7, m);  // off-diagonal terms, the same eigenvalues
  EXPECT_GT(std::abs(m[3]), 0.1);
  EXPECT_NEAR(moment_shape(m), 0.25, 1e-12);
  // A double eigenvalue: acos at +-1 keeps half the digits (measured error 6e-10), far below what
  // the band of E116b needs.
  rotated(1.0, 1.0, 0.3, 1.9, m);
  EXPECT_NEAR(moment_shape(m), 0.3, 1e-8);
  rotated(1.0, 0.3, 0.3, 2.3, m);
  EXPECT_NEAR(moment_shape(m), 0.3, 1e-8);
  const double flat[6] = {1.0, 1.0, 0.0, 0, 0, 0};  // a layer: no extent along z
  EXPECT_NEAR(moment_shape(flat), 0.0, 1e-15);
  const double none[6] = {};  // an isolated particle
  EXPECT_EQ(moment_shape(none), 0.0);
}

TEST(AdaptiveH, ScaleGrowsShrinksAndStaysInItsBounds) {
  const AdaptiveH a;  // band [0.5, 0.8], s_max 2, rate 0.05
  EXPECT_DOUBLE_EQ(adapt_scale(1.0, 0.3, a), 1.05);
  EXPECT_DOUBLE_EQ(adapt_scale(1.2, 0.3, a), 1.26);
  EXPECT_EQ(adapt_scale(1.99, 0.3, a), 2.0);  // capped
  EXPECT_EQ(adapt_scale(1.3, 0.6, a), 1.3);   // in the band: kept
  EXPECT_DOUBLE_EQ(adapt_scale(1.26, 0.9, a), 1.2);
  EXPECT_EQ(adapt_scale(1.02, 0.9, a), 1.0);  // not below 1
  double s = 1.0;
  int steps = 0;
  while (s < a.max_scale) s = adapt_scale(s, 0.0, a), ++steps;
  EXPECT_EQ(steps, 15);  // ln 2 / ln 1.05 = 14.2
}

// The gradients' shape is the eigenvalue ratio of the moment: 1 inside a cubic lattice (cubic
// symmetry makes M isotropic); inside a lattice stretched along x the ratio of M's diagonal terms
// (M is diagonal by the lattice's mirror symmetries), falling as the stretch grows. At the centre
// of a flat free face of the cubic lattice the face's own layer adds to M_yy and M_zz but not to
// M_xx: 0.62 (measured), inside the band of E116b, so a flat free face keeps its h.
TEST(AdaptiveH, GradientsGiveTheShapeOfTheArrangement) {
  double last = 2.0;
  for (const double stretch : {1.0, 1.6, 2.5}) {
    ParticleStore ps;
    ps.enable(F::moment_shape.index);
    NeighborList nl;
    const int n = 11;
    const double dx = 0.1 * stretch, dy = 0.1;
    cloudtest::lattice(ps, nl, n, n, n, {dx, dy, dy}, {}, 1.2 * std::cbrt(dx * dy * dy),
                       [](const Vec3&) { return Vec3{}; });
    PairWorkspace ws;
    compute_gradients(ps, nl, kernels::KernelKind::wendland_c2, ws);
    const auto at = [&](int a, int b, int c) {
      return static_cast<std::size_t>((a * n + b) * n + c);
    };
    const double q = ps[F::moment_shape][at(5, 5, 5)];
    const SymTensor3 inv = ps[F::kernel_correction][at(5, 5, 5)];  // M^-1: the same ratio
    EXPECT_NEAR(q, std::min(inv.xx, inv.yy) / std::max(inv.xx, inv.yy), 1e-12) << stretch;
    EXPECT_LT(q, last) << stretch;
    last = q;
    if (stretch == 1.0) {
      EXPECT_NEAR(q, 1.0, 1e-12);
      const double face = ps[F::moment_shape][at(0, 5, 5)];
      const AdaptiveH a;
      EXPECT_GT(face, a.grow_below);
      EXPECT_LT(face, a.shrink_above);
    }
  }
  EXPECT_LT(last, AdaptiveH{}.grow_below);  // stretched 2.5 : 1 the support grows
}

// E116a: h = h_factor s (m/rho)^(1/3); the time-step vote takes h / s, so a grown support does
// not lengthen the step.
TEST(AdaptiveH, ScaleMultipliesHButNotTheTimeStep) {
  ParticleStore ps;
  NeighborList nl;
  cloudtest::lattice(ps, nl, 3, 3, 3, {0.1, 0.1, 0.1}, {}, 0.12,
                     [](const Vec3&) { return Vec3{}; });
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    ps[F::id][i] = static_cast<std::int64_t>(i);
    ps[F::signal_speed][i] = 2.0 + 0.1 * double(i);
  }
  const IntegratorOptions opt;
  update_smoothing_length(ps, opt.h_factor);
  const double h0 = ps[F::smoothing_length][4];
  const DtVote v0 = vote_time_step(ps, opt, -1);
  ps.enable(F::smoothing_scale.index);
  for (std::size_t i = 0; i < ps.n_owned(); ++i) ps[F::smoothing_scale][i] = 1.0 + 0.05 * double(i);
  update_smoothing_length(ps, opt.h_factor);
  EXPECT_DOUBLE_EQ(ps[F::smoothing_length][4], 1.2 * h0);
  const DtVote v1 = vote_time_step(ps, opt, -1);
  EXPECT_DOUBLE_EQ(v1.dt, v0.dt);
  EXPECT_EQ(v0.particle, 26);  // the fastest signal; with the scaled h it would be particle 0
  EXPECT_EQ(v1.particle, v0.particle);
}
