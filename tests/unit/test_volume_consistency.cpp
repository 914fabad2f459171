// Tests of the volume consistency of the continuity density (E113, run.volume_consistency).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "csph/physics/volume_consistency.hpp"

using namespace csph;

namespace {

constexpr int kHalf = 6;  // lattice -k..k in each direction: the centre has full support

std::size_t at(int a, int b, int c) {
  const int w = 2 * kHalf + 1;
  return static_cast<std::size_t>(((a + kHalf) * w + (b + kHalf)) * w + (c + kHalf));
}

// A cubic lattice of spacing (sx, 1, 1), volume V = sx per particle, h = 1.2 V^(1/3). Particles
// with a > 0 have `mass_ratio` times the mass and density of the others (a material contact at
// a = 0 with equal volumes).
void lattice(ParticleStore& ps, double sx, double mass_ratio = 1.0) {
  const int w = 2 * kHalf + 1;
  ps.resize_owned(static_cast<std::size_t>(w * w * w));
  const double V = sx, h = 1.2 * std::cbrt(V);
  for (int a = -kHalf; a <= kHalf; ++a)
    for (int b = -kHalf; b <= kHalf; ++b)
      for (int c = -kHalf; c <= kHalf; ++c) {
        const std::size_t i = at(a, b, c);
        const double f = a > 0 ? mass_ratio : 1.0;
        ps[F::position][i] = {a * sx, 1.0 * b, 1.0 * c};
        ps[F::mass][i] = f * V;
        ps[F::density][i] = f;
        ps[F::smoothing_length][i] = h;
        ps[F::sound_speed][i] = 1.0;
      }
}

// S, G and the full-support flags of every particle (no ghosts: the lattice's faces are free).
void sums(ParticleStore& ps, std::vector<double>& S, std::vector<double>& G,
          std::vector<std::uint8_t>* full = nullptr) {
  ps.enable(F::support_measure.index);
  const auto h = ps[F::smoothing_length];
  const std::vector<double> r(h.begin(), h.begin() + static_cast<long>(ps.size()));
  NeighborList nl;
  build_neighbor_list(ps[F::position], r, ps.n_owned(), nl);
  compute_kernel_sums(ps, nl, kernels::KernelKind::wendland_c2, S);
  const auto g = ps[F::support_measure];
  G.assign(g.begin(), g.begin() + static_cast<long>(ps.n_owned()));
  if (full) mark_full_support(ps, nl, *full);
}

}  // namespace

// S does not see a density jump at equal volumes (E113a: a contact is not an inconsistency).
TEST(VolumeConsistency, KernelSumIsTheSameAcrossAMaterialContact) {
  ParticleStore one, two;
  lattice(one, 1.0);
  lattice(two, 1.0, 8.0);
  std::vector<double> S1, G1, S2, G2;
  sums(one, S1, G1);
  sums(two, S2, G2);
  for (int a = -2; a <= 2; ++a) EXPECT_NEAR(S2[at(a, 0, 0)], S1[at(a, 0, 0)], 1e-13) << a;
}

// With h from the volume, a lattice compressed along x keeps its kernel sum (to 0.1 %), so S
// measures the volumes' consistency, not the compression.
TEST(VolumeConsistency, KernelSumDoesNotChangeUnderUniaxialCompression) {
  ParticleStore ps;
  std::vector<double> S, G;
  lattice(ps, 1.0);
  sums(ps, S, G);
  const double s0 = S[at(0, 0, 0)];
  for (double sx : {0.9, 0.8, 0.7}) {
    lattice(ps, sx);
    sums(ps, S, G);
    EXPECT_NEAR(S[at(0, 0, 0)] / s0, 1.0, 1e-3) << "sx " << sx;
  }
  EXPECT_GT(s0, 0.98);
  EXPECT_LT(s0, 1.05);
}

// G finds a free surface (kFreeSurface); the support is full only where no particle within it is
// at the surface: from the third layer in (the support 2h = 2.4 spacings).
TEST(VolumeConsistency, SupportMeasureFindsTheFreeSurface) {
  ParticleStore ps;
  lattice(ps, 1.0);
  std::vector<double> S, G;
  std::vector<std::uint8_t> full;
  sums(ps, S, G, &full);
  EXPECT_LT(G[at(0, 0, 0)], 1e-12);
  EXPECT_GT(G[at(kHalf, 0, 0)], kFreeSurface);      // a face
  EXPECT_LT(G[at(kHalf - 1, 0, 0)], kFreeSurface);  // one layer in (0.01)
  EXPECT_LT(S[at(kHalf, 0, 0)], 0.9 * S[at(0, 0, 0)]);
  EXPECT_EQ(full[at(kHalf, 0, 0)], 0);
  EXPECT_EQ(full[at(kHalf - 1, 0, 0)], 0);
  EXPECT_EQ(full[at(kHalf - 2, 0, 0)], 0);
  EXPECT_EQ(full[at(kHalf - 3, 0, 0)], 1);
  EXPECT_EQ(full[at(0, 0, 0)], 1);
}

TEST(VolumeConsistency, FactorIsThePowerOfTheRatio) {
  EXPECT_DOUBLE_EQ(volume_consistency_factor(1.03, 1.0, 1.0), 1.03);
  EXPECT_NEAR(volume_consistency_factor(1.03, 1.0, 0.5), std::sqrt(1.03), 1e-15);
  EXPECT_DOUBLE_EQ(volume_consistency_factor(1.03, 1.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(volume_consistency_factor(1.03, 0.0, 1.0), 1.0);  // no reference yet
}

// The first call sets the reference where the support is full; after the densities fall 3 %
// (the volumes exceed the arrangement's), a full relaxation (theta = 1) restores them in the
// interior and leaves the free surface alone.
TEST(VolumeConsistency, RelaxationRestoresTheArrangementsDensity) {
  ParticleStore ps;
  lattice(ps, 1.0);
  ps.enable(F::volume_reference.index);
  std::vector<double> S, G;
  std::vector<std::uint8_t> full;
  sums(ps, S, G, &full);
  EXPECT_DOUBLE_EQ(relax_volume_consistency(ps, S, full, 1.0, 10.0), 0.0);  // references only
  const auto rho = ps[F::density];
  for (std::size_t i = 0; i < ps.n_owned(); ++i) ASSERT_DOUBLE_EQ(rho[i], 1.0);
  EXPECT_EQ(ps[F::volume_reference][at(kHalf, 0, 0)], 0.0);  // surface: none
  for (std::size_t i = 0; i < ps.n_owned(); ++i) rho[i] = 0.97;
  sums(ps, S, G, &full);  // h kept: S scales as 1 / rho exactly
  const double largest = relax_volume_consistency(ps, S, full, 1.0, 10.0);
  EXPECT_NEAR(largest, 1.0 / 0.97 - 1.0, 1e-12);
  EXPECT_NEAR(rho[at(0, 0, 0)], 1.0, 1e-12);
  EXPECT_NEAR(rho[at(2, -3, 1)], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(rho[at(kHalf, 0, 0)], 0.97);
  // A partial step: theta = alpha dt c / h = 0.5 * 1 * 1 / 1.2.
  for (std::size_t i = 0; i < ps.n_owned(); ++i) rho[i] = 0.97;
  sums(ps, S, G, &full);
  relax_volume_consistency(ps, S, full, 1.0, 0.5);
  EXPECT_NEAR(rho[at(0, 0, 0)], 0.97 * std::pow(1.0 / 0.97, 0.5 / 1.2), 1e-12);
}

// With run.h_adapt, E113 takes the unscaled h / s: scaling a particle's h and its s together
// (here every other particle's, by up to 2) leaves S, G and the full-support flags as they were.
TEST(VolumeConsistency, SumsTakeTheUnscaledSmoothingLength) {
  ParticleStore plain, scaled;
  lattice(plain, 1.0);
  lattice(scaled, 1.0);
  scaled.enable(F::smoothing_scale.index);
  for (std::size_t i = 0; i < scaled.n_owned(); ++i) {
    const double s = i % 2 ? 1.0 + 0.1 * double(i % 11) : 1.0;
    scaled[F::smoothing_scale][i] = s;
    scaled[F::smoothing_length][i] *= s;
  }
  std::vector<double> S0, G0, S1, G1;
  std::vector<std::uint8_t> f0, f1;
  sums(plain, S0, G0, &f0);
  sums(scaled, S1, G1, &f1);
  for (std::size_t i = 0; i < S0.size(); ++i) {
    EXPECT_NEAR(S1[i], S0[i], 1e-13) << i;
    EXPECT_NEAR(G1[i], G0[i], 1e-13) << i;
    EXPECT_EQ(f1[i], f0[i]) << i;
  }
}
