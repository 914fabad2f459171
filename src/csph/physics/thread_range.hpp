#pragma once
// REFERENCES: docs/performance.md section 7, item 3 (accumulation buffers over each thread's
// range). The pair loop and the gradients pass walk the half list with a static split of the owned
// particles over the threads. A thread writes to its own block [lo, end) and to owned partners
// j > i of its list entries, so its accumulation buffer needs only [lo, hi) with hi one past the
// largest such j: the block plus a thin slab beyond it (the particles are sorted by cell). The
// block's own rows accumulate in the output columns, so the buffer holds only the slab [end, hi).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "csph/core/vec3.hpp"
#include "csph/kernels/kernels.hpp"
#include "csph/neighbors/neighbor_list.hpp"

namespace csph {

struct ThreadRange {
  std::size_t lo = 0, end = 0, hi = 0;  // own block [lo, end), buffer covers [lo, hi)
};

// Periodic images computed once (performance.md section 8). source[g - n] is the owned source s
// of ghost g when g is a translated image of s on this rank (a periodic image), else -1 (a mirror
// image); an empty map computes every pair from both sides. A pair (i, g) with s > i is then
// evaluated once, here, and s takes the mirrored terms as an owned partner would (a translation
// changes no vector or tensor); the same pair seen from s, (s, image of i), is skipped (s > i
// there). band: a pair whose owners lie further apart in index than the band of the list's owned
// pairs (list_band) is still evaluated from both sides, so that a thread's partner writes stay in
// its slab [end, hi) (else a periodic box sends thread 0's writes across the whole index range and
// its slab buffer to most particles). The rule depends on i and s only, not on the thread count.
inline constexpr std::size_t kSkipPair = std::numeric_limits<std::size_t>::max();

struct ImageMap {
  std::span<const std::int32_t> source;
  std::size_t band = std::numeric_limits<std::size_t>::max();
  ImageMap() = default;
  ImageMap(std::span<const std::int32_t> src,  // NOLINT: a plain span is a map without a band
           std::size_t b = std::numeric_limits<std::size_t>::max())
      : source(src), band(b) {}
  bool empty() const { return source.empty(); }
  std::size_t size() const { return source.size(); }
};

// Returns the index that takes the mirrored terms: j itself (owned j, a ghost without a map, a
// self-image s == i, or owners further apart than the band: no mirrored terms, as before), s, or
// kSkipPair.
inline std::size_t pair_partner(const ImageMap& image_source, std::size_t n, std::size_t i,
                                std::size_t j) {
  if (j < n || image_source.empty()) return j;
  const std::int32_t s = image_source.source[j - n];
  if (s < 0) return j;
  const auto su = static_cast<std::size_t>(s);
  if (su == i || (su > i ? su - i : i - su) > image_source.band) return j;
  return su > i ? su : kSkipPair;
}

// The largest j - i over the list's owned pairs (j < n): the index band of the half list.
inline std::size_t list_band(const NeighborList& nl, std::size_t n) {
  std::size_t band = 0;
#pragma omp parallel for schedule(static) reduction(max : band)
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t e = nl.offsets[i]; e < nl.offsets[i + 1]; ++e) {
      const auto j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(e)]);
      if (j < n && j > i) band = std::max(band, j - i);
    }
  return band;
}

// The block schedule(static) without a chunk size gives thread t of nt (libgomp's split: the first
// n % nt threads take one more), so per-thread partial sums group exactly as with `omp for`.
inline ThreadRange thread_range(const NeighborList& nl, std::size_t n, int nt, int t,
                                const ImageMap& image_source = {}) {
  const auto T = static_cast<std::size_t>(nt), k = static_cast<std::size_t>(t);
  std::size_t q = n / T, r = n % T;
  if (k < r) ++q, r = 0;
  ThreadRange tr;
  tr.lo = q * k + r;
  tr.end = tr.lo + q;
  tr.hi = tr.end;
  // The last block (all of them at 1 thread) writes no partner beyond n = its end: no scan.
  if (tr.lo < tr.end && tr.end < n) {
    const auto* idx = nl.index.data();
    if (image_source.empty()) {
      for (std::int64_t e = nl.offsets[tr.lo]; e < nl.offsets[tr.end]; ++e) {
        const auto j = static_cast<std::size_t>(idx[e]);
        if (j < n) tr.hi = std::max(tr.hi, j + 1);
      }
    } else {
      for (std::size_t i = tr.lo; i < tr.end; ++i)
        for (std::int64_t e = nl.offsets[i]; e < nl.offsets[i + 1]; ++e) {
          const std::size_t w = pair_partner(image_source, n, i, static_cast<std::size_t>(idx[e]));
          if (w < n) tr.hi = std::max(tr.hi, w + 1);
        }
    }
  }
  return tr;
}

// The entries of row i inside the kernel support (r^2 < (kSupport h_ij)^2, h_ij = (h_i + h_j)/2),
// in list order, into out (resized as needed); returns their count. Branch-free: with the skin,
// about half the entries of a row lie outside the support, a branch the predictor cannot learn.
// A pass then evaluates exactly the pairs, in the order, of the test inside its loop.
inline std::size_t interacting_entries(const NeighborList& nl, std::size_t i,
                                       std::span<const Vec3> x, std::span<const double> h,
                                       std::vector<std::int32_t>& out) {
  const auto k0 = static_cast<std::size_t>(nl.offsets[i]);
  const auto k1 = static_cast<std::size_t>(nl.offsets[i + 1]);
  if (out.size() < k1 - k0) out.resize(k1 - k0);
  const Vec3 xi = x[i];
  const double hi = h[i];
  std::int32_t* o = out.data();
  std::size_t c = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::int32_t j = nl.index[k];
    const auto ju = static_cast<std::size_t>(j);
    const double r2 = norm2(x[ju] - xi);
    const double supp = kernels::kSupport * (0.5 * (hi + h[ju]));
    o[c] = j;
    c += r2 < supp * supp ? 1 : 0;
  }
  return c;
}

}  // namespace csph
