// Tests of the summation density (E80, run.continuity = "summation").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cloud_testing.hpp"
#include "csph/physics/summation.hpp"

using namespace csph;

namespace {

// The half-list sum must equal the O(N^2) sum over all particles with the same pair kernel.
void check_against_brute_force(kernels::KernelKind kind) {
  ParticleStore ps;
  const std::size_t n = 600;
  std::mt19937 g(3);
  std::uniform_real_distribution<double> U(0, 1);
  ps.resize_owned(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps[F::position][i] = {U(g), U(g), U(g)};
    ps[F::mass][i] = i % 4 == 0 ? 8.0 : 1.0;
    ps[F::smoothing_length][i] = 0.08 * (1 + 0.5 * U(g));
  }
  NeighborList nl;
  cloudtest::list_within_h(ps, nl);
  std::vector<double> rho;
  compute_summation_density(ps, nl, kind, rho);
  ASSERT_EQ(rho.size(), n);
  const auto x = ps[F::position];
  const auto h = ps[F::smoothing_length];
  const auto m = ps[F::mass];
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double hij = i == j ? h[i] : 0.5 * (h[i] + h[j]);
      const double d = norm(x[j] - x[i]);
      if (d < kernels::kSupport * hij)
        s += m[j] * kernels::dispatch(kind, [&](auto k) { return decltype(k)::w(d, hij); });
    }
    EXPECT_NEAR(rho[i], s, 1e-12 * s) << "particle " << i;
  }
}

// Summation density of the centre particle of a lattice with spacing (sx, 1, 1), h from the
// lattice volume, relative to m/V.
double lattice_ratio(kernels::KernelKind kind, double sx, double eta) {
  ParticleStore ps;
  const int k = 7;  // -k..k in each direction: the centre has full support
  const int w = 2 * k + 1;
  ps.resize_owned(static_cast<std::size_t>(w * w * w));
  const double V = sx, hh = eta * std::cbrt(V);
  std::size_t i = 0, centre = 0;
  for (int a = -k; a <= k; ++a)
    for (int b = -k; b <= k; ++b)
      for (int c = -k; c <= k; ++c, ++i) {
        if (a == 0 && b == 0 && c == 0) centre = i;
        ps[F::position][i] = {a * sx, 1.0 * b, 1.0 * c};
        ps[F::mass][i] = V;  // density 1
        ps[F::smoothing_length][i] = hh;
      }
  std::vector<double> r(ps.size(), hh);
  NeighborList nl;
  build_neighbor_list(ps[F::position], r, ps.n_owned(), nl);
  std::vector<double> rho;
  compute_summation_density(ps, nl, kind, rho);
  return rho[centre];
}

}  // namespace

TEST(Summation, HalfListEqualsBruteForceWendland) {
  check_against_brute_force(kernels::KernelKind::wendland_c2);
}
TEST(Summation, HalfListEqualsBruteForceCubic) {
  check_against_brute_force(kernels::KernelKind::cubic_spline);
}

// The lattice bias quoted in docs/verification.md (Sod, sod_summation): on a cubic lattice and
// on one stretched 2.35 : 1 in x (the Sod left plateau), the cubic spline at h_factor 1.5 is within
// 0.6 %; Wendland C2 at the default 1.2 is 1.7 % high on the cubic lattice and 13 % when stretched.
TEST(Summation, LatticeBiasOfKernelChoices) {
  using K = kernels::KernelKind;
  EXPECT_NEAR(lattice_ratio(K::cubic_spline, 1.0, 1.5), 1.0, 0.003);
  EXPECT_NEAR(lattice_ratio(K::cubic_spline, 2.35, 1.5), 1.0, 0.006);
  EXPECT_NEAR(lattice_ratio(K::wendland_c2, 1.0, 1.2), 1.0175, 0.001);
  EXPECT_GT(lattice_ratio(K::wendland_c2, 2.35, 1.2), 1.10);
}
