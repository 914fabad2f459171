// Periodic pairs evaluated once (physics/thread_range.hpp, pair_partner; performance.md
// section 8): with the per-ghost map of periodic image sources, a pair across a periodic face is
// evaluated from one side and writes both owned particles; without it, from each side with the
// other's image. Both must give the same rates up to round-off (the solvers are symmetric in
// exact arithmetic), the same gradients, and the once-evaluation must count fewer pairs.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>

#include "cloud_testing.hpp"
#include "csph/materials/library.hpp"
#include "csph/materials/material.hpp"
#include "csph/physics/ghosts.hpp"
#include "csph/physics/gradients.hpp"
#include "csph/physics/pair_loop.hpp"

using namespace csph;

namespace {

// Solids (materials 0, 1) and a fluid (2) in [0,1]^2 x [0,0.5], periodic in x and y, a symmetry
// plane at z = 0 (mirror ghosts keep the map's -1 and the old treatment).
struct PeriodicCloud {
  ParticleStore ps;
  NeighborList nl;
  HaloPlan plan;
  std::vector<std::int32_t> image_source;
  std::size_t n_periodic = 0, n_mirror = 0;
};

void make_setup(PeriodicCloud& s) {
  const MaterialDef d = resolve_material(
      "m", "al_6061", "", {{"shear_modulus", 27.6}, {"yield_stress", 0.29}}, "test", "von_mises");
  const Material m(d);
  ParticleStore& ps = s.ps;
  for (int f : m.required_fields()) ps.enable(f);
  const std::size_t n = 3000;
  ps.resize_owned(n);
  std::mt19937 g(17);
  std::uniform_real_distribution<double> U(0, 1), V(-1, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const int mat = static_cast<int>(i % 3);
    ps[F::material][i] = mat;
    ps[F::position][i] = {U(g), U(g), 0.5 * U(g)};
    ps[F::velocity][i] = {V(g), V(g), V(g)};
    ps[F::mass][i] = mat == 0 ? 2.7 : 8.9;
    ps[F::density][i] = (mat == 0 ? 2.7 : 8.9) * (1 + 0.1 * V(g));
    ps[F::pressure][i] = 5 + 4 * V(g);
    ps[F::sound_speed][i] = 5 + V(g);
    ps[F::hugoniot_slope][i] = 1.4;
    ps[F::pressure_floor][i] = -1e300;
    ps[F::smoothing_length][i] = 0.07 * (1 + 0.3 * U(g));
    ps[F::deviatoric_stress][i] =
        mat == 2 ? SymTensor3{} : SymTensor3{V(g), V(g), V(g), V(g), V(g), V(g)}.deviator();
  }
  std::vector<BoundarySpec> b(3);
  for (int k = 0; k < 2; ++k)
    b[k].kind = BoundarySpec::Kind::periodic, b[k].axis = k, b[k].lo = 0, b[k].hi = 1;
  b[2].kind = BoundarySpec::Kind::symmetry;
  b[2].normal = {0, 0, 1};
  b[2].offset = 0.0;
  double hmax = 0;
  for (std::size_t i = 0; i < n; ++i) hmax = std::max(hmax, ps[F::smoothing_length][i]);
  std::vector<Vec3> xo(ps[F::position].begin(), ps[F::position].end());
  build_boundary_ghosts(b, xo, 2.0 * hmax, s.plan);
  s.plan.apply(ps);
  s.image_source = periodic_image_sources(s.plan);
  for (std::int32_t src : s.image_source) (src >= 0 ? s.n_periodic : s.n_mirror) += 1;
  cloudtest::list_within_h(ps, s.nl);
}

double max_abs_diff(std::span<const double> a, std::span<const double> b, double& scale) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(a[i]));
  }
  return d;
}

template <class T>
std::vector<double> flat(std::span<const T> v, std::size_t n) {
  const auto* p = reinterpret_cast<const double*>(v.data());
  return {p, p + n * sizeof(T) / sizeof(double)};
}

}  // namespace

// 1 thread, and 3 threads (partners in the slabs of later blocks, thread_range with the map).
static void check_once_equals_twice(int threads) {
  SCOPED_TRACE(threads);
  omp_set_num_threads(threads);
  PeriodicCloud s;
  make_setup(s);
  ParticleStore& ps = s.ps;
  const std::size_t n = ps.n_owned();
  EXPECT_GT(s.n_periodic, 300u);
  EXPECT_GT(s.n_mirror, 100u);
  PairWorkspace ws;

  auto grads = [&](bool once) {
    compute_gradients(
        ps, s.nl, kernels::KernelKind::wendland_c2, ws,
        once ? std::span<const std::int32_t>(s.image_source) : std::span<const std::int32_t>{});
    std::vector<double> out = flat(std::span<const SymTensor3>(ps[F::kernel_correction]), n);
    for (auto v : {flat(std::span<const Vec3>(ps[F::pressure_gradient]), n),
                   flat(std::span<const SymTensor3>(ps[F::strain_rate]), n),
                   flat(std::span<const Vec3>(ps[F::spin]), n)})
      out.insert(out.end(), v.begin(), v.end());
    return out;
  };
  const std::vector<double> g2 = grads(false), g1 = grads(true);
  double gs = 0;
  const double dg = max_abs_diff(g1, g2, gs);
  EXPECT_LT(dg, 1e-12 * gs);
  EXPECT_GT(gs, 0.1);
  // The ghosts' gradients from their sources, as in the simulation's step.
  s.plan.apply(ps, {F::pressure_gradient.index, F::strain_rate.index, F::kernel_correction.index,
                    F::spin.index});

  PairOptions opt;
  opt.correct = true;
  opt.reconstruct = true;
  opt.shear_modulus = {27.6, 47.7, 0.0};
  auto rates = [&](bool once, std::int64_t& pairs) {
    pairs = compute_pair_rates(ps, s.nl, opt, ws,
                               once ? std::span<const std::int32_t>(s.image_source)
                                    : std::span<const std::int32_t>{})
                .interacting_pairs;
    std::vector<double> out = flat(std::span<const Vec3>(ps[F::acceleration]), n);
    for (auto f : {F::density_rate, F::energy_rate, F::signal_speed})
      out.insert(out.end(), ps[f].begin(), ps[f].begin() + static_cast<long>(n));
    return out;
  };
  std::int64_t p2 = 0, p1 = 0;
  const std::vector<double> r2 = rates(false, p2), r1 = rates(true, p1);
  double rs = 0;
  const double dr = max_abs_diff(r1, r2, rs);
  EXPECT_LT(dr, 1e-11 * rs);
  EXPECT_GT(rs, 1.0);
  // Each interacting pair across a periodic face was counted twice, now once.
  EXPECT_LT(p1, p2);
  EXPECT_GT(p1, p2 / 2);

  // Momentum along the periodic axes is conserved pair by pair (the mirror plane takes z).
  Vec3 P{};
  double Ps = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = ps[F::acceleration][i];
    P += ps[F::mass][i] * a;
    Ps += ps[F::mass][i] * norm(a);
  }
  EXPECT_LT(std::abs(P.x), 1e-13 * Ps);
  EXPECT_LT(std::abs(P.y), 1e-13 * Ps);
}

TEST(PeriodicPairs, OnceEqualsTwiceForGradientsAndRates) {
  const int nt = omp_get_max_threads();
  check_once_equals_twice(1);
  check_once_equals_twice(3);
  omp_set_num_threads(nt);
}

TEST(PeriodicPairs, MapHasOneEntryPerGhost) {
  PeriodicCloud s;
  make_setup(s);
  PairWorkspace ws;
  std::vector<std::int32_t> short_map(s.image_source.begin(), s.image_source.end() - 1);
  EXPECT_THROW(
      compute_pair_rates(s.ps, s.nl, PairOptions{}, ws, std::span<const std::int32_t>(short_map)),
      std::exception);
}

// The index band: a periodic pair whose owners lie further apart than it is evaluated from both
// sides, as without a map (band 0: bitwise the result without a map), and with the list's band
// no thread writes a partner beyond its block plus the band (its slab buffer stays thin).
TEST(PeriodicPairs, BandKeepsFarPairsTwiceAndTheSlabThin) {
  const int nt = omp_get_max_threads();
  omp_set_num_threads(3);
  PeriodicCloud s;
  make_setup(s);
  const std::size_t n = s.ps.n_owned();
  PairOptions opt;
  opt.shear_modulus = {27.6, 47.7, 0.0};
  PairWorkspace ws;
  auto rates = [&](const ImageMap& im, std::int64_t& pairs) {
    pairs = compute_pair_rates(s.ps, s.nl, opt, ws, im).interacting_pairs;
    std::vector<double> out = flat(std::span<const Vec3>(s.ps[F::acceleration]), n);
    for (auto f : {F::density_rate, F::energy_rate})
      out.insert(out.end(), s.ps[f].begin(), s.ps[f].begin() + static_cast<long>(n));
    return out;
  };
  std::int64_t p_none = 0, p_zero = 0, p_half = 0, p_all = 0;
  const auto r_none = rates(ImageMap{}, p_none);
  const auto r_zero = rates(ImageMap{s.image_source, 0}, p_zero);
  EXPECT_EQ(p_zero, p_none);
  EXPECT_EQ(r_zero, r_none);  // bitwise
  rates(ImageMap{s.image_source, n / 2}, p_half);
  rates(ImageMap{s.image_source}, p_all);
  EXPECT_LT(p_half, p_none);
  EXPECT_GT(p_half, p_all);

  const std::size_t band = list_band(s.nl, n);
  EXPECT_GT(band, 0u);
  EXPECT_LT(band, n);
  for (int t = 0; t < 3; ++t) {
    const ThreadRange tr = thread_range(s.nl, n, 3, t, ImageMap{s.image_source, band});
    EXPECT_LE(tr.hi, tr.end + band);
  }
  omp_set_num_threads(nt);
}
