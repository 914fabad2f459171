// The VD3 balancer from a concentrated start (docs/parallel.md): the generators start spread over
// the unit box (the RCB centroids of a uniform lattice, as if the particles had filled it), the
// particles sit in a thin off-centre spherical shell or in one dense corner. Each iteration
// rebalances on counts (E121-E122) and migrates; the owned counts must reach max/mean <= 1.10
// within kMaxIterations iterations, and stay there.
#include <gtest/gtest.h>

#include <random>

#include "csph/parallel/decomposition.hpp"
#include "csph/parallel/exchange.hpp"

namespace csph {
namespace {

constexpr int kMaxIterations = 150;

const par::Comm& world() {
  return par::Comm::world();
}

double imbalance(const ParticleStore& ps) {
  const auto c = world().allgather(static_cast<std::int64_t>(ps.n_owned()));
  std::int64_t s = 0, m = 0;
  for (auto v : c) s += v, m = std::max(m, v);
  return static_cast<double>(m) * static_cast<double>(c.size()) / static_cast<double>(s);
}

void run_case(const std::vector<Vec3>& pts, const char* name) {
  const double rs = 0.02;
  std::vector<Vec3> lattice;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k)
        lattice.push_back({(i + 0.5) / 20, (j + 0.5) / 20, (k + 0.5) / 20});
  par::RcbDecomposition rcb(world().size());
  rcb.initialize(lattice, rs);
  par::DecompositionOptions opt;  // xi = 0.2, I0 = 0.01, sigma = 0.25
  par::Vd3Decomposition vd3(world().size(), opt);
  vd3.set_generators(rcb.centroids(lattice));

  ParticleStore ps;
  std::size_t mine = 0;
  for (const Vec3& p : pts) mine += vd3.owner(p) == world().rank();
  ps.resize_owned(mine);
  for (std::size_t i = 0, k = 0; i < pts.size(); ++i)
    if (vd3.owner(pts[i]) == world().rank()) {
      ps[F::position][k] = pts[i];
      ps[F::id][k++] = static_cast<std::int64_t>(i);
    }
  const double start = imbalance(ps);
  int reached = -1;
  double last = start;
  for (int it = 1; it <= kMaxIterations; ++it) {
    vd3.rebalance(world(), ps[F::position].subspan(0, ps.n_owned()),
                  static_cast<double>(ps.n_owned()), rs);
    std::vector<int> dest(ps.n_owned());
    for (std::size_t i = 0; i < dest.size(); ++i) dest[i] = vd3.owner(ps[F::position][i]);
    par::migrate(world(), ps, dest);
    last = imbalance(ps);
    if (reached < 0 && last <= 1.10) reached = it;
  }
  if (world().root())
    std::printf(
        "[ %s ] %d ranks: max/mean %.3f at the start, <= 1.10 after %d iterations, %.4f "
        "after %d\n",
        name, world().size(), start, reached, last, kMaxIterations);
  EXPECT_GT(reached, world().size() > 1 ? 0 : -2) << name;
  EXPECT_LE(last, 1.10) << name;
  EXPECT_EQ(world().sum(static_cast<std::int64_t>(ps.n_owned())),
            static_cast<std::int64_t>(pts.size()));
}

TEST(Balance, ThinSphericalShell) {
  std::mt19937_64 g(3);
  std::normal_distribution<double> d(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> pts(8000);
  for (auto& p : pts) {
    Vec3 n{d(g), d(g), d(g)};
    n = (1.0 / norm(n)) * n;
    p = Vec3{0.35, 0.4, 0.45} + (0.25 + 0.02 * u(g)) * n;  // off-centre, 0.02 thick
  }
  run_case(pts, "thin shell");
}

TEST(Balance, DenseCorner) {
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> pts(8000);
  for (auto& p : pts) p = {0.15 * u(g), 0.15 * u(g), 0.15 * u(g)};  // 1/300 of the box
  run_case(pts, "dense corner");
}

}  // namespace
}  // namespace csph
