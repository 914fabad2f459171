// Storage layout of ghost rows (performance.md section 3.0): only halo columns have ghost rows,
// and a run without strength has no spin column (the gradient pass then keeps K's third row in
// the acceleration column). A read of a non-halo column at a ghost index aborts in a build with
// CSPH_CHECKED=ON or CMAKE_BUILD_TYPE=Debug (bounds-checked spans).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "cloud_testing.hpp"
#include "csph/physics/ghosts.hpp"
#include "csph/physics/gradients.hpp"
#include "csph/physics/pair_loop.hpp"

using namespace csph;

namespace {

// n random particles in the unit cube, periodic in x and y (so ghosts exist), with ghosts filled
// and a neighbour list over owned + ghosts.
void periodic_state(ParticleStore& ps, HaloPlan& plan, NeighborList& nl, std::size_t n) {
  std::mt19937 g(17);
  std::uniform_real_distribution<double> U(0, 1), V(-1, 1);
  ps.resize_owned(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps[F::position][i] = {U(g), U(g), U(g)};
    ps[F::velocity][i] = {V(g), V(g), V(g)};
    ps[F::mass][i] = 1.2;
    ps[F::density][i] = 1.2 * (1 + 0.2 * V(g));
    ps[F::pressure][i] = 5 + 4 * V(g);
    ps[F::sound_speed][i] = 3.5 + V(g);
    ps[F::hugoniot_slope][i] = 1.5;
    ps[F::pressure_floor][i] = -1e300;
    ps[F::smoothing_length][i] = 0.1 * (1 + 0.3 * U(g));
    ps[F::acceleration][i] = {V(g), V(g), V(g)};  // stale rates: must not matter
  }
  std::vector<BoundarySpec> b(2);
  for (int a = 0; a < 2; ++a) {
    b[a].kind = BoundarySpec::Kind::periodic;
    b[a].axis = a;
    b[a].lo = 0.0;
    b[a].hi = 1.0;
  }
  std::vector<Vec3> x(ps[F::position].begin(), ps[F::position].end());
  build_boundary_ghosts(b, x, 0.3, plan);
  plan.apply(ps);
  cloudtest::list_within_h(ps, nl);
}

template <class T>
bool same_bits(std::span<const T> a, std::span<const T> b, std::size_t n) {
  return a.size() >= n && b.size() >= n && std::memcmp(a.data(), b.data(), n * sizeof(T)) == 0;
}

}  // namespace

TEST(StoreRows, OnlyHaloColumnsHaveGhostRows) {
  ParticleStore ps;
  ps.enable(F::deviatoric_stress.index);  // halo, on demand
  ps.enable(F::plastic_strain.index);     // not halo, on demand
  HaloPlan plan;
  NeighborList nl;
  periodic_state(ps, plan, nl, 300);
  ASSERT_GT(ps.n_ghost(), 50u);
  for (int k = 0; k < kFieldCount; ++k) {
    if (!ps.enabled(k)) continue;
    EXPECT_EQ(ps.rows(k), kFieldTable[k].halo ? ps.size() : ps.n_owned()) << kFieldTable[k].name;
  }
  EXPECT_EQ(ps[F::position].size(), ps.size());
  EXPECT_EQ(ps[F::deviatoric_stress].size(), ps.size());
  EXPECT_EQ(ps[F::acceleration].size(), ps.n_owned());
  EXPECT_EQ(ps[F::velocity_half].size(), ps.n_owned());
  EXPECT_EQ(ps[F::plastic_strain].size(), ps.n_owned());
  // A field enabled later gets the rows its kind has.
  ps.enable(F::spin.index);
  EXPECT_EQ(ps[F::spin].size(), ps.size());
  ps.enable(F::stress_half.index);
  EXPECT_EQ(ps[F::stress_half].size(), ps.n_owned());
  // Ghosts copy their source's halo fields (periodic: identity rotation).
  const std::size_t g = ps.n_owned() + 7;
  EXPECT_EQ(ps[F::density][g], ps[F::density][static_cast<std::size_t>(plan.source[7])]);
  ps.resize_ghosts(0);
  EXPECT_EQ(ps[F::position].size(), ps.n_owned());
}

TEST(StoreRows, SpinIsOnDemandAndTheGradientsDoNotNeedIt) {
  ParticleStore a, b;  // b carries spin (as in a strength run), a does not
  b.enable(F::spin.index);
  EXPECT_FALSE(a.enabled(F::spin));
  HaloPlan pa, pb;
  NeighborList na, nb;
  periodic_state(a, pa, na, 400);
  periodic_state(b, pb, nb, 400);
  PairWorkspace wa, wb;
  compute_gradients(a, na, kernels::KernelKind::wendland_c2, wa);
  compute_gradients(b, nb, kernels::KernelKind::wendland_c2, wb);
  const std::size_t n = a.n_owned();
  // The same sums in the same order: bitwise the same gradients with or without a spin column.
  EXPECT_TRUE(same_bits<SymTensor3>(a[F::kernel_correction], b[F::kernel_correction], n));
  EXPECT_TRUE(same_bits<Vec3>(a[F::pressure_gradient], b[F::pressure_gradient], n));
  EXPECT_TRUE(same_bits<SymTensor3>(a[F::strain_rate], b[F::strain_rate], n));
  // The spin is not zero here (random velocities), so the third row of K was really needed.
  double w = 0;
  for (std::size_t i = 0; i < n; ++i) w += norm(b[F::spin][i]);
  EXPECT_GT(w, 0.0);
  // The pair loop overwrites the acceleration column that served as scratch in `a`.
  pa.apply(a, {F::pressure_gradient.index, F::strain_rate.index, F::kernel_correction.index});
  pb.apply(b, {F::pressure_gradient.index, F::strain_rate.index, F::kernel_correction.index,
               F::spin.index});
  PairOptions opt;
  opt.reconstruct = true;
  opt.correct = true;
  compute_pair_rates(a, na, opt, wa);
  compute_pair_rates(b, nb, opt, wb);
  EXPECT_TRUE(same_bits<Vec3>(a[F::acceleration], b[F::acceleration], n));
  EXPECT_TRUE(same_bits<double>(a[F::energy_rate], b[F::energy_rate], n));
  EXPECT_TRUE(same_bits<double>(a[F::density_rate], b[F::density_rate], n));
}

#ifdef _GLIBCXX_ASSERTIONS
// In a checked build (CSPH_CHECKED=ON or Debug) the row rule is enforced: a non-halo column read
// at a ghost index aborts.
TEST(StoreRowsDeathTest, NonHaloReadAtAGhostIndexAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // OpenMP threads exist
  ParticleStore ps;
  HaloPlan plan;
  NeighborList nl;
  periodic_state(ps, plan, nl, 200);
  ASSERT_GT(ps.n_ghost(), 0u);
  const std::size_t g = ps.n_owned();  // the first ghost
  EXPECT_EQ(ps[F::density][g], ps[F::density][static_cast<std::size_t>(plan.source[0])]);
  EXPECT_DEATH((void)ps[F::acceleration][g], "");
}
#endif
