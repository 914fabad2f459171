#pragma once
// Run-wide values of a run over several MPI ranks, where the files take them (docs/parallel.md,
// I/O). The run's accumulators (the initial totals and particles_initial, the removed ledger, the
// walls' impulse, the interacting-pair and particle-step counts) are each rank's own part: the
// run-wide value is their sum, the health minima their minimum, formed by every rank (these are
// collectives) before the root writes it. A restart gives the root the whole sum and every other
// rank zero, so that the sums stay right on any rank count. Serial: the values themselves.
#include "csph/analysis/conservation.hpp"
#include "csph/parallel/comm.hpp"

namespace csph {

inline Totals sum_over(const par::Comm& c, const Totals& t) {
  std::vector<double> v = {t.mass, t.momentum.x, t.momentum.y, t.momentum.z, t.kinetic, t.internal};
  c.sum_in_place(v);
  return {v[0], {v[1], v[2], v[3]}, v[4], v[5]};
}

inline Vec3 sum_over(const par::Comm& c, const Vec3& x) {
  std::vector<double> v = {x.x, x.y, x.z};
  c.sum_in_place(v);
  return {v[0], v[1], v[2]};
}

inline RemovedLedger sum_over(const par::Comm& c, const RemovedLedger& r) {
  std::vector<std::int64_t> n = {r.count, r.escaped};
  c.sum_in_place(n);
  return {sum_over(c, r.removed), n[0], n[1]};
}

}  // namespace csph
