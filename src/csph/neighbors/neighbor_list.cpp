#include "csph/neighbors/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>

namespace csph {

namespace {
constexpr int kBits = 21;  // 2^21 cells per axis
constexpr std::int64_t kMask = (std::int64_t{1} << kBits) - 1;

std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (static_cast<std::uint64_t>(ix) << (2 * kBits)) |
         (static_cast<std::uint64_t>(iy) << kBits) | static_cast<std::uint64_t>(iz);
}

std::int64_t cell_coord(double x, double lo, double cell) {
  return std::clamp<std::int64_t>(static_cast<std::int64_t>((x - lo) / cell), 0, kMask);
}

inline bool is_pair(const Vec3& a, const Vec3& b, double ra, double rb) {
  const Vec3 d = a - b;
  const double r2 = norm2(d), s = ra + rb;
  return r2 < s * s && r2 > 0.0;
}
}  // namespace

std::uint64_t cell_key(const Vec3& x, const Vec3& lo, double cell) {
  return pack(cell_coord(x.x, lo.x, cell), cell_coord(x.y, lo.y, cell),
              cell_coord(x.z, lo.z, cell));
}

void build_neighbor_list(std::span<const Vec3> x, std::span<const double> radius,
                         std::size_t n_owned, NeighborList& out) {
  const std::size_t n = x.size();
  // Entries per particle of the previous build sizes the per-thread buffers (5 % margin), so
  // they do not reallocate in the middle of a build; 44 for the first build.
  const double per_particle =
      out.n_owned > 0 && !out.index.empty()
          ? 1.05 * static_cast<double>(out.index.size()) / static_cast<double>(out.n_owned)
          : 44.0;
  out.n_owned = n_owned;
  out.offsets.assign(n_owned + 1, 0);
  out.index.clear();
  if (n == 0) return;

  Vec3 lo = x[0], hi = x[0];
  double rmax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], x[k][d]), hi[d] = std::max(hi[d], x[k][d]);
    rmax = std::max(rmax, radius[k]);
  }
  // Dense grid of edge rmax/2 (a particle's candidates are the rows of cells that overlap the
  // box of half-width R_i + R_max around it; z-rows are contiguous in memory). Sparse domains
  // get coarser cells so that the grid stays O(N).
  double a = std::max(0.5 * rmax, 1e-300);
  std::int64_t nx, ny, nz;
  for (;;) {
    nx = static_cast<std::int64_t>((hi.x - lo.x) / a) + 1;
    ny = static_cast<std::int64_t>((hi.y - lo.y) / a) + 1;
    nz = static_cast<std::int64_t>((hi.z - lo.z) / a) + 1;
    if (static_cast<double>(nx) * ny * nz <= 4.0 * static_cast<double>(n) + 4096) break;
    a *= 1.5;
  }
  const std::int64_t ncell = nx * ny * nz;
  auto cidx = [&](const Vec3& q) {
    const std::int64_t ix =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((q.x - lo.x) / a), 0, nx - 1);
    const std::int64_t iy =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((q.y - lo.y) / a), 0, ny - 1);
    const std::int64_t iz =
        std::clamp<std::int64_t>(static_cast<std::int64_t>((q.z - lo.z) / a), 0, nz - 1);
    return (ix * ny + iy) * nz + iz;
  };
  // Counting sort by cell.
  std::vector<std::int64_t> pc(n);
  std::vector<std::int32_t> cstart(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    pc[k] = cidx(x[k]);
    ++cstart[static_cast<std::size_t>(pc[k]) + 1];
  }
  for (std::int64_t c = 0; c < ncell; ++c) cstart[c + 1] += cstart[c];
  std::vector<std::int32_t> order(n), fill(cstart.begin(), cstart.end() - 1);
  for (std::size_t k = 0; k < n; ++k)
    order[static_cast<std::size_t>(fill[pc[k]]++)] = static_cast<std::int32_t>(k);
  std::vector<Vec3> xs(n);
  std::vector<double> rs(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) xs[k] = x[order[k]], rs[k] = radius[order[k]];

  // One pass into per-thread buffers (static schedule: thread t holds a contiguous block of i),
  // concatenated in thread order, so the list is deterministic.
  std::vector<std::vector<std::int32_t>> tbuf;
  std::vector<std::vector<std::int64_t>> tcount;
#pragma omp parallel
  {
#pragma omp single
    {
      tbuf.resize(static_cast<std::size_t>(omp_get_num_threads()));
      tcount.resize(tbuf.size());
    }
    auto& buf = tbuf[static_cast<std::size_t>(omp_get_thread_num())];
    auto& cnt = tcount[static_cast<std::size_t>(omp_get_thread_num())];
    buf.reserve(static_cast<std::size_t>(per_particle * static_cast<double>(n_owned) /
                                         static_cast<double>(tbuf.size())) +
                16);
    auto cell_lo = [&](double q, double l, std::int64_t m) {
      return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((q - l) / a)), 0, m - 1);
    };
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n_owned; ++i) {
      const std::size_t before = buf.size();
      const Vec3 xi = x[i];
      const double ri = radius[i], reach = ri + rmax;
      const std::int64_t x0 = cell_lo(xi.x - reach, lo.x, nx), x1 = cell_lo(xi.x + reach, lo.x, nx);
      const std::int64_t y0 = cell_lo(xi.y - reach, lo.y, ny), y1 = cell_lo(xi.y + reach, lo.y, ny);
      const std::int64_t z0 = cell_lo(xi.z - reach, lo.z, nz), z1 = cell_lo(xi.z + reach, lo.z, nz);
      for (std::int64_t ix = x0; ix <= x1; ++ix)
        for (std::int64_t iy = y0; iy <= y1; ++iy) {
          const std::int64_t row = (ix * ny + iy) * nz;
          const std::int32_t k0 = cstart[static_cast<std::size_t>(row + z0)];
          const std::int32_t k1 = cstart[static_cast<std::size_t>(row + z1 + 1)];
          for (std::int32_t k = k0; k < k1; ++k) {
            const Vec3 d = xs[k] - xi;
            const double r2 = norm2(d), sr = ri + rs[k];
            if (r2 < sr * sr && r2 > 0.0) {
              const auto j = static_cast<std::size_t>(order[k]);
              if (j >= n_owned || j > i) buf.push_back(static_cast<std::int32_t>(j));
            }
          }
        }
      cnt.push_back(static_cast<std::int64_t>(buf.size() - before));
    }
  }
  std::size_t i = 0;
  for (const auto& cnt : tcount)
    for (const std::int64_t m : cnt) {
      out.offsets[i + 1] = out.offsets[i] + m;
      ++i;
    }
  if (tbuf.size() == 1) {  // one thread: the buffer is the list
    out.index.swap(tbuf[0]);
    return;
  }
  out.index.resize(static_cast<std::size_t>(out.offsets[n_owned]));
  std::size_t w = 0;
  for (const auto& buf : tbuf) {
    std::copy(buf.begin(), buf.end(), out.index.begin() + static_cast<long>(w));
    w += buf.size();
  }
}

void brute_force_neighbor_list(std::span<const Vec3> x, std::span<const double> radius,
                               std::size_t n_owned, NeighborList& out) {
  out.n_owned = n_owned;
  out.offsets.assign(n_owned + 1, 0);
  out.index.clear();
  for (std::size_t i = 0; i < n_owned; ++i) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (j == i || (j < n_owned && j < i)) continue;
      if (is_pair(x[i], x[j], radius[i], radius[j]))
        out.index.push_back(static_cast<std::int32_t>(j));
    }
    out.offsets[i + 1] = static_cast<std::int64_t>(out.index.size());
  }
}

}  // namespace csph
