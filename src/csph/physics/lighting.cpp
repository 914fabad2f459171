// REFERENCES: docs/equations.md E95-E96; docs/explosive.md "Programmed burn and initiation".
// Lighting times for programmed burn (lighting.hpp).
#include "csph/physics/lighting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>

#include "csph/core/interrupt.hpp"

namespace csph {
namespace {

constexpr double kInfT = std::numeric_limits<double>::infinity();

struct Box {
  Vec3 lo{kInfT, kInfT, kInfT}, hi{-kInfT, -kInfT, -kInfT};
  void add(const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
};

// Uniform grid of cell size c over a padded box: integer coordinates and a flat index.
struct Grid {
  Vec3 lo{};
  double c = 1;
  std::int64_t nx = 1, ny = 1, nz = 1;
  Grid(const Box& b, double cell, double pad) : lo(b.lo - Vec3{pad, pad, pad}), c(cell) {
    nx = static_cast<std::int64_t>(std::floor((b.hi.x - lo.x + pad) / c)) + 1;
    ny = static_cast<std::int64_t>(std::floor((b.hi.y - lo.y + pad) / c)) + 1;
    nz = static_cast<std::int64_t>(std::floor((b.hi.z - lo.z + pad) / c)) + 1;
  }
  std::int64_t coord(double v, double o) const {
    return static_cast<std::int64_t>(std::floor((v - o) / c));
  }
  std::int64_t ix(const Vec3& p) const { return coord(p.x, lo.x); }
  std::int64_t iy(const Vec3& p) const { return coord(p.y, lo.y); }
  std::int64_t iz(const Vec3& p) const { return coord(p.z, lo.z); }
  bool inside(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz;
  }
  std::int64_t flat(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (k * ny + j) * nx + i;
  }
  std::int64_t size() const { return nx * ny * nz; }
};

// Points of the explosive: voxels whose centre lies within r_occ of a particle.
class Occupancy {
 public:
  Occupancy(std::span<const Vec3> x, std::span<const double> s, const Box& b, double voxel,
            double occ)
      : g_(b, voxel, occ * *std::max_element(s.begin(), s.end()) + voxel),
        bits_(static_cast<std::size_t>(g_.size() / 64 + 1), 0) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = occ * s[i];
      const std::int64_t m = static_cast<std::int64_t>(std::ceil(r / g_.c));
      const std::int64_t ci = g_.ix(x[i]), cj = g_.iy(x[i]), ck = g_.iz(x[i]);
      for (std::int64_t k = ck - m; k <= ck + m; ++k)
        for (std::int64_t j = cj - m; j <= cj + m; ++j)
          for (std::int64_t l = ci - m; l <= ci + m; ++l) {
            if (!g_.inside(l, j, k)) continue;
            const Vec3 c = g_.lo + g_.c * Vec3{l + 0.5, j + 0.5, k + 0.5};
            if (norm2(c - x[i]) <= r * r) set(g_.flat(l, j, k));
          }
    }
  }
  bool at(const Vec3& p) const {
    const std::int64_t i = g_.ix(p), j = g_.iy(p), k = g_.iz(p);
    if (!g_.inside(i, j, k)) return false;
    const auto f = static_cast<std::size_t>(g_.flat(i, j, k));
    return (bits_[f >> 6] >> (f & 63)) & 1u;
  }
  // The segment a -> b stays in the explosive (samples one voxel apart; those within `free_r` of
  // a, inside the detonator's sphere, count as explosive).
  bool visible(const Vec3& a, const Vec3& b, double free_r) const {
    const double len = norm(b - a);
    const auto n = static_cast<std::int64_t>(std::ceil(len / g_.c));
    for (std::int64_t k = n - 1; k >= 1; --k) {
      const double f = static_cast<double>(k) / static_cast<double>(n);
      if (f * len <= free_r) break;
      if (!at(a + f * (b - a))) return false;
    }
    return true;
  }

 private:
  void set(std::int64_t f) {
    const auto u = static_cast<std::size_t>(f);
    bits_[u >> 6] |= std::uint64_t{1} << (u & 63);
  }
  Grid g_;
  std::vector<std::uint64_t> bits_;
};

// Cell lists of size R_max for the neighbour graph.
class Cells {
 public:
  Cells(std::span<const Vec3> x, const Box& b, double cell) : x_(x), g_(b, cell, cell) {
    start_.assign(static_cast<std::size_t>(g_.size()) + 1, 0);
    std::vector<std::int64_t> key(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      key[i] = g_.flat(g_.ix(x[i]), g_.iy(x[i]), g_.iz(x[i]));
      ++start_[static_cast<std::size_t>(key[i]) + 1];
    }
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    order_.resize(x.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < x.size(); ++i)
      order_[fill[static_cast<std::size_t>(key[i])]++] = static_cast<std::uint32_t>(i);
  }
  // Calls f(j) for every particle j != i within r of particle i.
  template <class Fn>
  void for_neighbours(std::size_t i, double r, Fn&& f) const {
    const Vec3 p = x_[i];
    const std::int64_t ci = g_.ix(p), cj = g_.iy(p), ck = g_.iz(p);
    for (std::int64_t k = ck - 1; k <= ck + 1; ++k)
      for (std::int64_t j = cj - 1; j <= cj + 1; ++j)
        for (std::int64_t l = ci - 1; l <= ci + 1; ++l) {
          if (!g_.inside(l, j, k)) continue;
          const auto c = static_cast<std::size_t>(g_.flat(l, j, k));
          for (std::uint32_t a = start_[c]; a < start_[c + 1]; ++a) {
            const std::uint32_t q = order_[a];
            if (q != i && norm2(x_[q] - p) <= r * r) f(static_cast<std::size_t>(q));
          }
        }
  }

 private:
  std::span<const Vec3> x_;
  Grid g_;
  std::vector<std::uint32_t> start_, order_;
};

std::size_t find_root(std::vector<std::uint32_t>& up, std::size_t i) {
  while (up[i] != i) {
    up[i] = up[up[i]];
    i = up[i];
  }
  return i;
}

}  // namespace

LightingResult lighting_times(std::span<const Vec3> x, std::span<const double> spacing,
                              std::span<const double> speed, std::span<const LightSource> src,
                              const LightingOptions& opt) {
  const std::size_t n = x.size();
  LightingResult res;
  res.t.assign(n, kInfT);
  res.source.assign(n, -1);
  res.lit.assign(src.size(), 0);
  res.component.assign(src.size(), 0);
  res.nearest.assign(src.size(), n);
  if (n == 0) return res;
  Box box;
  for (const Vec3& p : x) box.add(p);
  const double s_max = *std::max_element(spacing.begin(), spacing.end());
  const double s_min = *std::min_element(spacing.begin(), spacing.end());
  // The occupancy voxel: half the finest spacing, coarsened to keep the bit grid <= 2^31 bits.
  const Vec3 ext = box.hi - box.lo + 4.0 * s_max * Vec3{1, 1, 1};
  double voxel = 0.5 * s_min;
  while ((ext.x / voxel + 1) * (ext.y / voxel + 1) * (ext.z / voxel + 1) > 2.1e9) voxel *= 1.25;
  const Occupancy occ(x, spacing, box, voxel, opt.occupancy_spacings);
  const Cells cells(x, box, opt.neighbour_spacings * s_max);

  // Virtual sources: t = ts + |x - s| / D, free radius sr (the detonator's sphere).
  std::vector<Vec3> s(n);
  std::vector<double> ts(n, kInfT), sr(n, 0.0);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const LightSource& d = src[k];
    double best = kInfT;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = norm(x[i] - d.position);
      if (r < best) best = r, res.nearest[k] = i;
    }
    auto light = [&](std::size_t i, const Vec3& sp, double t_s, double free_r) {
      if (d.time < res.t[i]) {
        res.t[i] = d.time, res.source[i] = static_cast<int>(k);
        s[i] = sp, ts[i] = t_s, sr[i] = free_r;
        heap.push({d.time, static_cast<std::uint32_t>(i)});
      }
    };
    for (std::size_t i = 0; i < n; ++i)
      if (norm(x[i] - d.position) <= d.radius) {
        ++res.lit[k];
        light(i, d.position, d.time - d.radius / speed[i], d.radius);  // E95: from the sphere
      }
    if (res.lit[k] == 0) {
      const std::size_t i = res.nearest[k];
      light(i, x[i], d.time, 0.0);
      res.lit[k] = 1;
    }
  }

  // E96: Dijkstra over the particles, the virtual source inherited where visible.
  std::vector<std::uint8_t> done(n, 0);
  for (std::size_t pops = 0; !heap.empty(); ++pops) {
    if (pops % 65536 == 0) throw_if_interrupted("the lighting-time solve");
    const auto [t_i, iu] = heap.top();
    heap.pop();
    const std::size_t i = iu;
    if (done[i] || t_i > res.t[i]) continue;
    done[i] = 1;
    cells.for_neighbours(i, opt.neighbour_spacings * spacing[i], [&](std::size_t j) {
      if (done[j]) return;
      // Never before the source fired: inside a detonator's sphere the virtual source (its
      // centre, at t_d - R/D) would give t < t_d (E95: t_l = t_d there).
      const double inherit =
          std::max(ts[i] + norm(x[j] - s[i]) / speed[j], ts[i] + sr[i] / speed[j]);
      if (!(inherit < res.t[j]) || inherit > opt.t_max) return;
      if (occ.visible(s[i], x[j], sr[i])) {
        res.t[j] = inherit, s[j] = s[i], ts[j] = ts[i], sr[j] = sr[i];
      } else {
        const double direct = t_i + norm(x[j] - x[i]) / speed[j];
        if (!(direct < res.t[j]) || direct > opt.t_max) return;
        res.t[j] = direct, s[j] = x[i], ts[j] = t_i, sr[j] = 0.0;
      }
      res.source[j] = res.source[i];
      heap.push({res.t[j], static_cast<std::uint32_t>(j)});
    });
  }
  for (std::size_t i = 0; i < n; ++i) res.unreached += done[i] ? 0 : 1;

  // Connected components of the same graph (union-find), for the per-detonator counts.
  std::vector<std::uint32_t> up(n);
  std::iota(up.begin(), up.end(), 0u);
  for (std::size_t i = 0; i < n; ++i)
    cells.for_neighbours(i, opt.neighbour_spacings * spacing[i], [&](std::size_t j) {
      const std::size_t a = find_root(up, i), b = find_root(up, j);
      if (a != b) up[std::max(a, b)] = static_cast<std::uint32_t>(std::min(a, b));
    });
  std::vector<std::size_t> size(n, 0);
  for (std::size_t i = 0; i < n; ++i) ++size[find_root(up, i)];
  for (std::size_t k = 0; k < src.size(); ++k)
    res.component[k] = size[find_root(up, res.nearest[k])];
  return res;
}

}  // namespace csph
