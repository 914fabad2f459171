// REFERENCES: physics-notes section 9 (VD3 steps 1-4, 7); docs/equations.md E120-E124;
// docs/parallel.md.
#include "csph/parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "csph/core/require.hpp"

namespace csph::par {

std::unique_ptr<Decomposition> make_decomposition(const DecompositionOptions& opt, int ranks) {
  if (opt.policy == "static") return std::make_unique<RcbDecomposition>(ranks);
  return std::make_unique<Vd3Decomposition>(ranks, opt);
}

// --- static: recursive coordinate bisection ---------------------------------------------------

int RcbDecomposition::build(std::vector<Vec3>& pts, std::size_t b, std::size_t e, int r0, int r1) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  if (r1 - r0 == 1) {
    nodes_[static_cast<std::size_t>(id)].rank = r0;
    return id;
  }
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t i = b; i < e; ++i)
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(lo[a], pts[i][a]), hi[a] = std::max(hi[a], pts[i][a]);
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
  const int rm = r0 + (r1 - r0) / 2;
  // The count quantile that gives each side its share of the ranks.
  const std::size_t k =
      b + (e - b) * static_cast<std::size_t>(rm - r0) / static_cast<std::size_t>(r1 - r0);
  double cut = e > b ? lo[axis] : 0.0;
  if (k < e && k > b) {
    const auto by = [axis](const Vec3& p, const Vec3& q) { return p[axis] < q[axis]; };
    std::nth_element(pts.begin() + static_cast<long>(b), pts.begin() + static_cast<long>(k),
                     pts.begin() + static_cast<long>(e), by);
    cut = pts[k][axis];
  }
  const int l = build(pts, b, k, r0, rm);
  const int r = build(pts, k, e, rm, r1);
  Node& n = nodes_[static_cast<std::size_t>(id)];
  n.axis = axis, n.cut = cut, n.left = l, n.right = r;
  return id;
}

void RcbDecomposition::initialize(std::span<const Vec3> x, double) {
  nodes_.clear();
  std::vector<Vec3> pts(x.begin(), x.end());
  build(pts, 0, pts.size(), 0, ranks_);
}

int RcbDecomposition::owner(const Vec3& x) const {
  std::size_t k = 0;
  while (nodes_[k].axis >= 0)
    k = static_cast<std::size_t>(x[nodes_[k].axis] < nodes_[k].cut ? nodes_[k].left
                                                                   : nodes_[k].right);
  return nodes_[k].rank;
}

std::vector<Vec3> RcbDecomposition::centroids(std::span<const Vec3> x) const {
  std::vector<Vec3> c(static_cast<std::size_t>(ranks_));
  std::vector<double> n(static_cast<std::size_t>(ranks_), 0.0);
  for (const Vec3& p : x) {
    const auto r = static_cast<std::size_t>(owner(p));
    c[r] += p, n[r] += 1;
  }
  for (std::size_t r = 0; r < c.size(); ++r) c[r] = n[r] > 0 ? (1.0 / n[r]) * c[r] : c[r];
  return c;
}

// --- VD3 -------------------------------------------------------------------------------------

int Vd3Decomposition::owner(const Vec3& x) const {
  int best = 0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g_.size(); ++i) {  // E120; a tie goes to the lower rank
    const double di = norm2(x - g_[i]);
    if (di < d) d = di, best = static_cast<int>(i);
  }
  return best;
}

bool Vd3Decomposition::may_be_near(const Vec3& y, int rank, double rs) const {
  const auto a = static_cast<std::size_t>(rank);
  const double da = norm2(y - g_[a]);
  for (std::size_t k = 0; k < g_.size(); ++k) {
    if (k == a) continue;
    const double gak = norm(g_[k] - g_[a]);
    // Signed distance of y from the bisector of a and k, positive on a's side.
    if (gak > 0 && (norm2(y - g_[k]) - da) / (2.0 * gak) < -rs) return false;
  }
  return true;
}

Vd3Decomposition::Sums Vd3Decomposition::make_sums() const {
  const auto p = static_cast<std::size_t>(ranks_);
  return {std::vector<double>(p, 0.0), std::vector<double>(p, 0.0), std::vector<double>(3 * p, 0.0),
          std::vector<double>(p * p, 0.0)};
}

void Vd3Decomposition::add_particles(Sums& s, int rank, std::span<const Vec3> x, double rs) const {
  const auto p = static_cast<std::size_t>(ranks_);
  for (const Vec3& xi : x) {
    const auto i = static_cast<std::size_t>(rank >= 0 ? rank : owner(xi));
    s.count[i] += 1;
    for (int a = 0; a < 3; ++a) s.sum_x[3 * i + static_cast<std::size_t>(a)] += xi[a];
    const double di = norm2(xi - g_[i]);
    // Voronoi neighbours (notes 9.8): the bisector plane with j is within rs of a particle of i.
    for (std::size_t j = 0; j < p; ++j) {
      if (j == i || s.near[i * p + j] != 0) continue;
      const double gij = norm(g_[j] - g_[i]);
      if (gij > 0 && (norm2(xi - g_[j]) - di) / (2.0 * gij) <= rs) s.near[i * p + j] = 1;
    }
  }
}

void Vd3Decomposition::step(const Sums& s) {
  const auto p = static_cast<std::size_t>(ranks_);
  std::vector<Vec3> g = g_;
  for (std::size_t i = 0; i < p; ++i) {
    std::vector<std::size_t> nb;
    for (std::size_t j = 0; j < p; ++j)
      if (j != i && (s.near[i * p + j] != 0 || s.near[j * p + i] != 0)) nb.push_back(j);
    if (nb.empty())  // an isolated cell (no particles near any bisector): all ranks
      for (std::size_t j = 0; j < p; ++j)
        if (j != i) nb.push_back(j);
    double r_in = std::numeric_limits<double>::infinity(), i_max = 0;
    Vec3 pull{};
    for (const std::size_t j : nb) {
      const double d = norm(g_[j] - g_[i]);
      if (!(d > 0)) continue;  // coincident generators: no direction
      r_in = std::min(r_in, 0.5 * d);
      const double lsum = s.load[i] + s.load[j];
      const double iij = lsum > 0 ? (s.load[j] - s.load[i]) / lsum : 0.0;  // E121
      i_max = std::max(i_max, std::abs(iij));
      pull += (iij / d) * (g_[j] - g_[i]);
    }
    Vec3 dg{};
    if (std::isfinite(r_in) && i_max > 0) {
      dg = (opt_.xi * i_max / (i_max + opt_.i0) * r_in) * pull;
      const double len = norm(dg);
      if (len > r_in) dg = (r_in / len) * dg;  // never past the nearest bisector
    }
    if (s.count[i] > 0) {  // E122: centroidal relaxation keeps the cell compact
      const Vec3 c{s.sum_x[3 * i] / s.count[i], s.sum_x[3 * i + 1] / s.count[i],
                   s.sum_x[3 * i + 2] / s.count[i]};
      g[i] = opt_.sigma * c + (1.0 - opt_.sigma) * (g_[i] + dg);
    } else {
      g[i] = g_[i] + dg;
    }
  }
  g_ = std::move(g);
}

void Vd3Decomposition::initialize(std::span<const Vec3> x, double rs) {
  RcbDecomposition rcb(ranks_);
  rcb.initialize(x, rs);
  g_ = rcb.centroids(x);  // a balanced, compact start
  // Coincident centroids (more ranks than distinct positions) would never separate.
  for (std::size_t i = 0; i < g_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      CSPH_REQUIRE(norm(g_[i] - g_[j]) > 0, "VD3: two generators coincide at start-up");
  if (ranks_ == 1) return;
  for (int it = 0; it < opt_.prebalance_iterations; ++it) {  // notes 9.7, count loads
    Sums s = make_sums();
    add_particles(s, -1, x, rs);
    s.load = s.count;
    step(s);
  }
}

void Vd3Decomposition::rebalance(const Comm& c, std::span<const Vec3> owned_x, double load,
                                 double rs) {
  if (ranks_ == 1) return;
  Sums s = make_sums();
  add_particles(s, c.rank(), owned_x, rs);
  s.load[static_cast<std::size_t>(c.rank())] = load;
  // One reduction for all four sums: every rank then takes the same step.
  std::vector<double> all;
  for (const auto* v : {&s.load, &s.count, &s.sum_x, &s.near})
    all.insert(all.end(), v->begin(), v->end());
  c.sum_in_place(all);
  std::size_t o = 0;
  for (auto* v : {&s.load, &s.count, &s.sum_x, &s.near})
    for (double& d : *v) d = all[o++];
  step(s);
}

}  // namespace csph::par
