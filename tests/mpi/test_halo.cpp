// Halo completeness and the ownership invariant (docs/parallel.md). Every rank builds the same
// random particle set; it keeps the part a decomposition gives it, the particles drift, the
// decomposition rebalances and they migrate. Then:
//   ownership: every global id is owned by exactly one rank, the count is conserved;
//   halo: for every owned particle i, every particle j of the global set (owned particles of
//     all ranks and their symmetry/periodic images, by a brute-force search) with
//     |x_i - x_j| < 2(1 + skin) h is present on i's rank, as an owned particle or a ghost, at the
//     same position.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "csph/parallel/decomposition.hpp"
#include "csph/parallel/exchange.hpp"
#include "csph/physics/ghosts.hpp"

namespace csph {
namespace {

const par::Comm& world() {
  return par::Comm::world();
}

std::vector<BoundarySpec> bounds() {
  BoundarySpec sym;  // x = 0, fluid at x >= 0
  sym.kind = BoundarySpec::Kind::symmetry;
  sym.normal = {1, 0, 0};
  sym.offset = 0;
  BoundarySpec per;  // periodic in y over [0, 1)
  per.kind = BoundarySpec::Kind::periodic;
  per.axis = 1;
  per.lo = 0, per.hi = 1;
  BoundarySpec sym_z;  // z = 0
  sym_z.kind = BoundarySpec::Kind::symmetry;
  sym_z.normal = {0, 0, 1};
  sym_z.offset = 0;
  return {sym, per, sym_z};
}

std::vector<Vec3> random_points(std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(n);
  for (auto& p : x) p = {u(g), u(g), u(g)};
  return x;
}

// The global positions of all owned particles, by id (sum over ranks: each id is one rank's).
std::vector<Vec3> gather_positions(const ParticleStore& ps, std::size_t n) {
  std::vector<double> v(3 * n, 0.0);
  const auto x = ps[F::position];
  const auto id = ps[F::id];
  for (std::size_t i = 0; i < ps.n_owned(); ++i)
    for (int a = 0; a < 3; ++a) v[3 * static_cast<std::size_t>(id[i]) + a] = x[i][a];
  world().sum_in_place(v);
  std::vector<Vec3> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
  return out;
}

void run_case(const std::string& policy) {
  const std::size_t n = 3000;
  const double h = 0.03, skin = 0.1, margin = 2.0 * (1.0 + skin) * h;
  const auto bs = bounds();
  std::vector<Vec3> x0 = random_points(n, 7);
  par::DecompositionOptions opt;
  opt.policy = policy;
  auto dec = par::make_decomposition(opt, world().size());
  dec->initialize(x0, margin);

  ParticleStore ps;
  ps.resize_owned(n);
  for (std::size_t i = 0; i < n; ++i) {
    ps[F::id][i] = static_cast<std::int64_t>(i);
    ps[F::position][i] = x0[i];
    ps[F::smoothing_length][i] = h;
    ps[F::mass][i] = static_cast<double>(i) + 1.0;  // the id, carried by ghosts (a halo field)
  }
  std::vector<std::uint8_t> keep(n);
  for (std::size_t i = 0; i < n; ++i) keep[i] = dec->owner(x0[i]) == world().rank();
  ps.compact_owned(keep);

  // Drift (the same displacement for an id on every rank), back into the domain, rebalance on
  // counts, migrate.
  std::mt19937_64 g(11);
  std::normal_distribution<double> d(0.0, 0.05);
  std::vector<Vec3> dx(n);
  for (auto& v : dx) v = {d(g), d(g), d(g)};
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    Vec3& p = ps[F::position][i];
    p += dx[static_cast<std::size_t>(ps[F::id][i])];
    p = {std::abs(p.x), p.y, std::abs(p.z)};  // stay on the fluid side of the planes
  }
  wrap_into_domain(bs, ps);
  dec->rebalance(world(), ps[F::position].subspan(0, ps.n_owned()),
                 static_cast<double>(ps.n_owned()), margin);
  std::vector<int> dest(ps.n_owned());
  for (std::size_t i = 0; i < dest.size(); ++i) dest[i] = dec->owner(ps[F::position][i]);
  par::migrate(world(), ps, dest);

  // Ownership: each id once, all owned particles belong here.
  std::vector<std::int64_t> seen(n, 0);
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    ++seen[static_cast<std::size_t>(ps[F::id][i])];
    EXPECT_EQ(dec->owner(ps[F::position][i]), world().rank());
  }
  world().sum_in_place(seen);
  std::size_t wrong = 0;
  for (auto s : seen) wrong += s != 1;
  EXPECT_EQ(wrong, 0u) << "ids not owned exactly once";
  EXPECT_EQ(world().sum(static_cast<std::int64_t>(ps.n_owned())), static_cast<std::int64_t>(n));
  const auto m = ps[F::mass];
  for (std::size_t i = 0; i < ps.n_owned(); ++i)
    ASSERT_EQ(m[i], static_cast<double>(ps[F::id][i]) + 1.0);  // every column moved with its row

  // The global reference: all positions and their boundary images.
  const std::vector<Vec3> xg = gather_positions(ps, n);
  HaloPlan gplan;
  build_boundary_ghosts(bs, xg, margin, gplan);
  std::vector<std::pair<std::int64_t, Vec3>> all;
  for (std::size_t k = 0; k < n; ++k) all.push_back({static_cast<std::int64_t>(k), xg[k]});
  for (std::size_t g2 = 0; g2 < gplan.size(); ++g2) {
    const auto s = static_cast<std::size_t>(gplan.source[g2]);
    all.push_back(
        {static_cast<std::int64_t>(s),
         gplan.transforms[static_cast<std::size_t>(gplan.transform_index[g2])].apply_point(xg[s])});
  }

  // This rank's ghosts: boundary images of its owned particles, then the MPI halo.
  const std::size_t no = ps.n_owned();
  std::vector<Vec3> xo(ps[F::position].begin(), ps[F::position].begin() + static_cast<long>(no));
  HaloPlan plan;
  build_boundary_ghosts(bs, xo, margin, plan);
  par::RemoteHalo remote;
  remote.build(world(), ps, plan, skin, dec.get());
  ps.resize_ghosts(plan.size() + remote.size());
  ps.fill_ghosts(plan.source, plan.transforms, plan.transform_index);
  remote.exchange(world(), ps, ps.halo_fields(), no + plan.size());
  if (world().size() == 1) {
    EXPECT_EQ(remote.size(), 0u);
  }

  std::multimap<std::int64_t, Vec3> have;
  for (std::size_t k = 0; k < ps.size(); ++k)
    have.insert({static_cast<std::int64_t>(ps[F::mass][k]) - 1, ps[F::position][k]});
  std::size_t missing = 0, checked = 0;
  for (std::size_t i = 0; i < no; ++i) {
    const Vec3 xi = ps[F::position][i];
    for (const auto& [id, xj] : all) {
      const double r = norm(xj - xi);
      if (!(r < margin) || r == 0) continue;
      ++checked;
      bool found = false;
      auto [b, e] = have.equal_range(id);
      for (auto it = b; it != e && !found; ++it) found = norm(it->second - xj) < 1e-12;
      missing += found ? 0 : 1;
    }
  }
  EXPECT_EQ(missing, 0u) << "of " << checked << " pairs within the search radius";
  // The brute-force count over the whole set: each owned particle's pairs counted on its rank.
  std::int64_t expected = 0;
  for (std::size_t k = 0; k < n; ++k)
    for (const auto& [id, xj] : all) {
      const double r = norm(xj - xg[k]);
      expected += (r < margin && r != 0) ? 1 : 0;
    }
  EXPECT_EQ(world().sum(static_cast<std::int64_t>(checked)), expected);
  EXPECT_GT(expected, 5000);
  if (world().root())
    std::printf("[ %s ] %d ranks: %lld pairs checked, MPI ghosts on rank 0: %zu\n", policy.c_str(),
                world().size(),
                static_cast<long long>(world().sum(static_cast<std::int64_t>(checked))),
                remote.size());
  else
    world().sum(static_cast<std::int64_t>(checked));
}

TEST(Halo, CompleteAfterMigrationVd3) {
  run_case("vd3");
}
TEST(Halo, CompleteAfterMigrationStatic) {
  run_case("static");
}

}  // namespace
}  // namespace csph
