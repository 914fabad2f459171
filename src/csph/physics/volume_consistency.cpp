#include "csph/physics/volume_consistency.hpp"

#include <algorithm>
#include <cmath>

namespace csph {

namespace {

// h / s (E116a): E113 measures the arrangement at the smoothing length its reference was taken
// with, whatever the scale of run.h_adapt does to the support.
std::vector<double> base_smoothing_length(const ParticleStore& ps) {
  const auto h = ps[F::smoothing_length];
  std::vector<double> hb(h.begin(), h.end());
  if (ps.enabled(F::smoothing_scale)) {
    const auto s = ps[F::smoothing_scale];
    for (std::size_t i = 0; i < hb.size(); ++i) hb[i] /= s[i];
  }
  return hb;
}

template <class Kernel>
void sums(ParticleStore& ps, const NeighborList& nl, std::vector<double>& S) {
  const std::size_t n = ps.n_owned();
  const auto x = ps[F::position];
  const auto m = ps[F::mass];
  const auto rho = ps[F::density];
  const std::vector<double> h = base_smoothing_length(ps);
  S.assign(n, 0.0);
  std::vector<Vec3> g(n, Vec3{0.0, 0.0, 0.0});
  for (std::size_t i = 0; i < n; ++i) S[i] = m[i] / rho[i] * Kernel::w(0.0, h[i]);
  // Serial over the half list, as the summation density (summation.cpp): one sweep of W and
  // grad W per pair, cheap against the pair loop.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    const double vi = m[i] / rho[i];
    for (std::int64_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)]);
      const Vec3 d = xi - x[j];
      const double r = norm(d);
      const double hij = 0.5 * (h[i] + h[j]);
      if (r >= kernels::kSupport * hij) continue;
      const double w = Kernel::w(r, hij);
      const Vec3 gw = r > 0.0 ? (Kernel::grad(r, hij) / r) * d : Vec3{0.0, 0.0, 0.0};  // grad_i W
      const double vj = m[j] / rho[j];
      S[i] += vj * w;
      g[i] += vj * gw;
      if (j < n) {
        S[j] += vi * w;
        g[j] -= vi * gw;
      }
    }
  }
  auto G = ps[F::support_measure];
  for (std::size_t i = 0; i < n; ++i) G[i] = h[i] * norm(g[i]);
}

}  // namespace

void compute_kernel_sums(ParticleStore& ps, const NeighborList& nl, kernels::KernelKind kernel,
                         std::vector<double>& S) {
  if (kernel == kernels::KernelKind::cubic_spline) return sums<kernels::CubicSpline>(ps, nl, S);
  sums<kernels::WendlandC2>(ps, nl, S);
}

void mark_full_support(const ParticleStore& ps, const NeighborList& nl,
                       std::vector<std::uint8_t>& full) {
  const std::size_t n = ps.n_owned();
  const auto x = ps[F::position];
  const std::vector<double> h = base_smoothing_length(ps);
  const auto G = ps[F::support_measure];
  full.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) full[i] = G[i] < kFreeSurface ? 1 : 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::int64_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)]);
      if (norm(x[j] - x[i]) >= kernels::kSupport * 0.5 * (h[i] + h[j])) continue;
      if (!(G[j] < kFreeSurface)) full[i] = 0;
      if (j < n && !(G[i] < kFreeSurface)) full[j] = 0;
    }
}

double volume_consistency_factor(double S, double S0, double theta) {
  if (!(S0 > 0.0) || !(S > 0.0)) return 1.0;
  return std::exp(theta * std::log(S / S0));
}

double relax_volume_consistency(ParticleStore& ps, std::span<const double> S,
                                std::span<const std::uint8_t> full, double dt, double alpha) {
  auto rho = ps[F::density];
  auto ref = ps[F::volume_reference];
  const auto c = ps[F::sound_speed];
  const std::vector<double> h = base_smoothing_length(ps);
  double largest = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest)
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    if (!full[i]) continue;
    if (!(ref[i] > 0.0)) {  // the first time the support is full: the particle's own reference
      ref[i] = S[i];
      continue;
    }
    const double theta = std::min(1.0, alpha * dt * c[i] / h[i]);
    const double f = volume_consistency_factor(S[i], ref[i], theta);
    rho[i] *= f;
    largest = std::max(largest, std::abs(f - 1.0));
  }
  return largest;
}

}  // namespace csph
