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

#include "csph/neighbors/neighbor_list.hpp"

namespace csph {

struct ThreadRange {
  std::size_t lo = 0, end = 0, hi = 0;  // own block [lo, end), buffer covers [lo, hi)
};

// The block schedule(static) without a chunk size gives thread t of nt (libgomp's split: the first
// n % nt threads take one more), so per-thread partial sums group exactly as with `omp for`.
inline ThreadRange thread_range(const NeighborList& nl, std::size_t n, int nt, int t) {
  const auto T = static_cast<std::size_t>(nt), k = static_cast<std::size_t>(t);
  std::size_t q = n / T, r = n % T;
  if (k < r) ++q, r = 0;
  ThreadRange tr;
  tr.lo = q * k + r;
  tr.end = tr.lo + q;
  tr.hi = tr.end;
  if (tr.lo < tr.end) {
    const auto* idx = nl.index.data();
    for (std::int64_t e = nl.offsets[tr.lo]; e < nl.offsets[tr.end]; ++e) {
      const auto j = static_cast<std::size_t>(idx[e]);
      if (j < n) tr.hi = std::max(tr.hi, j + 1);
    }
  }
  return tr;
}

}  // namespace csph
