#include "csph/physics/summation.hpp"

#include <cmath>

namespace csph {

namespace {

template <class Kernel>
void summation(const ParticleStore& ps, const NeighborList& nl, std::vector<double>& out) {
  const std::size_t n = ps.n_owned();
  const auto x = ps[F::position];
  const auto m = ps[F::mass];
  const auto h = ps[F::smoothing_length];
  out.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) out[i] += m[i] * Kernel::w(0.0, h[i]);
  // Serial over the half list (a pair adds to both owned sides); one sum of m W per pair, cheap
  // against the pair loop.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    for (std::int64_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)]);
      const double r = norm(x[j] - xi);
      const double hij = 0.5 * (h[i] + h[j]);
      if (r >= kernels::kSupport * hij) continue;
      const double w = Kernel::w(r, hij);
      out[i] += m[j] * w;
      if (j < n) out[j] += m[i] * w;
    }
  }
}

}  // namespace

void compute_summation_density(const ParticleStore& ps, const NeighborList& nl,
                               kernels::KernelKind kernel, std::vector<double>& out) {
  if (kernel == kernels::KernelKind::cubic_spline)
    return summation<kernels::CubicSpline>(ps, nl, out);
  summation<kernels::WendlandC2>(ps, nl, out);
}

}  // namespace csph
