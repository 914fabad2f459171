#include "csph/physics/gradients.hpp"

#include <omp.h>

#include <cmath>
#include <span>

#include "csph/physics/adaptive_h.hpp"
#include "csph/physics/thread_range.hpp"

namespace csph {

namespace {

constexpr int kStride = 18;  // M (6: xx yy zz xy yz zx), G_p (3), K (9, row-major a,b)

constexpr double kMaxTraceInverse = 6.5;  // E104

bool invert_sym(const double m[6], double inv[6]) {
  const double xx = m[0], yy = m[1], zz = m[2], xy = m[3], yz = m[4], zx = m[5];
  const double c00 = yy * zz - yz * yz, c01 = zx * yz - xy * zz, c02 = xy * yz - yy * zx;
  const double det = xx * c00 + xy * c01 + zx * c02;
  // M = I for a full neighbourhood; a small determinant means a one-sided or sparse one.
  if (!(det > 0.05)) return false;
  const double id = 1.0 / det;
  inv[0] = c00 * id;
  inv[1] = (xx * zz - zx * zx) * id;
  inv[2] = (xx * yy - xy * xy) * id;
  inv[3] = c01 * id;
  inv[4] = (xy * zx - xx * yz) * id;
  inv[5] = c02 * id;
  // A full neighbourhood has tr(M^-1) = 3, a flat free surface (half space) 6. Beyond that the
  // neighbourhood is degenerate in some direction (a layer squeezed flat, a particle sticking
  // out): M^-1 would multiply the pair forces along it by its eigenvalue (13 measured in the
  // Taylor bar), an effective sound speed the time-step vote does not see; the layers then
  // collapse and the pair energy exchange drives e below zero (docs/strength.md section 13, E104).
  // Bounded continuously: beyond the bound M^-1 is blended toward I so that its trace is the bound
  // (weight 1 at the bound, toward I for a degenerate one). A switch to I at the bound made the
  // correction flicker on and off along an imploding free surface (isotropy case: 0.86 % ->
  // 1.68 %).
  const double tr = inv[0] + inv[1] + inv[2];
  if (tr > kMaxTraceInverse) {
    const double w = (kMaxTraceInverse - 3.0) / (tr - 3.0);
    for (int k = 0; k < 6; ++k) inv[k] = w * inv[k] + (k < 3 ? 1.0 - w : 0.0);
  }
  return true;
}

// A thread accumulates the 18 sums of its own block's rows in the output columns themselves (M in
// kernel_correction, G_p in pressure_gradient, K in strain_rate and spin), loaded into and stored
// from a row of 18 doubles, and only the slab beyond its block into its buffer. The reduction adds
// the slabs of earlier threads first, in thread order, so every sum is grouped as with one full
// buffer per thread (performance.md 7.3).
struct SumRows {
  std::span<SymTensor3> kc, sr;
  std::span<Vec3> gp, sp;
  void load(std::size_t i, double* r) const {
    const SymTensor3 &a = kc[i], &b = sr[i];
    const double v[kStride] = {a.xx, a.yy, a.zz, a.xy, a.yz, a.zx, gp[i].x, gp[i].y, gp[i].z,
                               b.xx, b.yy, b.zz, b.xy, b.yz, b.zx, sp[i].x, sp[i].y, sp[i].z};
    for (int c = 0; c < kStride; ++c) r[c] = v[c];
  }
  void store(std::size_t i, const double* r) const {
    kc[i] = {r[0], r[1], r[2], r[3], r[4], r[5]};
    gp[i] = {r[6], r[7], r[8]};
    sr[i] = {r[9], r[10], r[11], r[12], r[13], r[14]};
    sp[i] = {r[15], r[16], r[17]};
  }
};

template <class Kernel>
void gradients(ParticleStore& ps, const NeighborList& nl, PairWorkspace& ws,
               const ImageMap& image_source) {
  const std::size_t n = ps.n_owned();
  const auto x = ps[F::position];
  const auto v = ps[F::velocity];
  const auto m = ps[F::mass];
  const auto rho = ps[F::density];
  const auto p = ps[F::pressure];
  const auto h = ps[F::smoothing_length];
  const int nt = omp_get_max_threads();
  auto gp = ps[F::pressure_gradient];
  auto sr = ps[F::strain_rate];
  // K's third row (K[6..8]) accumulates in spin; a run without strength has no spin column
  // (Presence::on_demand) and uses the acceleration column of the owned rows instead, which the
  // pair loop overwrites next (gradients.hpp).
  const bool with_spin = ps.enabled(F::spin);
  auto sp = with_spin ? ps[F::spin] : ps[F::acceleration].first(n);
  auto kc = ps[F::kernel_correction];
  const SumRows rows{kc, sr, gp, sp};
  const auto shape = ps.enabled(F::moment_shape) ? ps[F::moment_shape] : std::span<double>{};
  // The columns as plain doubles (as in analysis/probes.cpp) for the mirrored terms of own rows.
  static_assert(sizeof(SymTensor3) == 6 * sizeof(double) && sizeof(Vec3) == 3 * sizeof(double));
  double* const kcd = reinterpret_cast<double*>(kc.data());
  double* const gpd = reinterpret_cast<double*>(gp.data());
  double* const srd = reinterpret_cast<double*>(sr.data());
  double* const spd = reinterpret_cast<double*>(sp.data());
  ws.prepare(nt);

#pragma omp parallel
  {
    const int t = omp_get_thread_num();
    // The static block of `omp for schedule(static)`: rows [lo, end) in the output columns, the
    // slab [end, hi) in the buffer.
    const ThreadRange tr = ws.begin_pass(nl, n, image_source, kStride, t, omp_get_num_threads());
    std::vector<double>& b = ws.buf[static_cast<std::size_t>(t)];
    std::vector<std::int32_t>& cand = ws.cand[static_cast<std::size_t>(t)];
    const std::size_t end = tr.end;
    const double zero[kStride] = {};
    for (std::size_t i = tr.lo; i < end; ++i) rows.store(i, zero);
    for (std::size_t i = tr.lo; i < end; ++i) {
      const Vec3 xi = x[i], vi = v[i];
      const double hi = h[i], pi = p[i], Vi = m[i] / rho[i];
      double bi[kStride];
      rows.load(i, bi);
      const std::size_t nk = interacting_entries(nl, i, x, h, cand);
      for (std::size_t k = 0; k < nk; ++k) {
        const auto j = static_cast<std::size_t>(cand[k]);
        // w: the index taking the mirrored terms (j, or the source of a periodic image).
        const std::size_t w = pair_partner(image_source, n, i, j);
        if (w == kSkipPair) continue;  // evaluated from the image's source
        const Vec3 d = x[j] - xi;
        const double r2 = norm2(d);
        const double hij = 0.5 * (hi + h[j]);
        const double r = std::sqrt(r2);
        const Vec3 e = (1.0 / r) * d;
        const double gw = -Kernel::grad(r, hij);
        const double Vj = m[j] / rho[j];
        const double mm[6] = {e.x * e.x, e.y * e.y, e.z * e.z, e.x * e.y, e.y * e.z, e.z * e.x};
        const double dp = p[j] - pi;
        const Vec3 dv = v[j] - vi;
        // Both sides see the same r e (x) e and (f_j - f_i) e: the j side gets V_i instead of V_j.
        const double wi = Vj * gw, wj = Vi * gw;
        for (int c = 0; c < 6; ++c) bi[c] += wi * r * mm[c];
        for (int c = 0; c < 3; ++c) bi[6 + c] += wi * dp * e[c];
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c) bi[9 + 3 * a + c] += wi * dv[a] * e[c];
        if (w < n) {
          // Own row: straight into the columns (M, G_p, K[0..5], K[6..8]); else the slab buffer.
          const bool own = w < end;
          double* const bj = own ? nullptr : &b[kStride * (w - end)];
          double* const pm = own ? kcd + 6 * w : bj;
          double* const pg = own ? gpd + 3 * w : bj + 6;
          double* const pk = own ? srd + 6 * w : bj + 9;
          double* const pk2 = own ? spd + 3 * w : bj + 15;
          for (int c = 0; c < 6; ++c) pm[c] += wj * r * mm[c];
          for (int c = 0; c < 3; ++c) pg[c] += wj * dp * e[c];
          for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) {
              const int q = 3 * a + c;
              (q < 6 ? pk[q] : pk2[q - 6]) += wj * dv[a] * e[c];
            }
        }
      }
      rows.store(i, bi);
    }
  }

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double s[kStride] = {};
    for (int t = 0; t < nt; ++t) {
      const double* bi = ws.slab_row(t, i, kStride);
      if (!bi) continue;
      for (int c = 0; c < kStride; ++c) s[c] += bi[c];
    }
    // Last, the owning thread's rows (the slabs cover only particles of later blocks).
    double own[kStride];
    rows.load(i, own);
    for (int c = 0; c < kStride; ++c) s[c] += own[c];
    if (!shape.empty()) shape[i] = moment_shape(s);  // E115, of M before E104's bound
    double inv[6] = {1, 1, 1, 0, 0, 0};
    if (!invert_sym(s, inv)) inv[0] = inv[1] = inv[2] = 1, inv[3] = inv[4] = inv[5] = 0;
    const double Mi[3][3] = {
        {inv[0], inv[3], inv[5]}, {inv[3], inv[1], inv[4]}, {inv[5], inv[4], inv[2]}};
    Vec3 g{};
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) g[a] += Mi[a][c] * s[6 + c];
    double L[3][3] = {};
    for (int a = 0; a < 3; ++a)
      for (int b2 = 0; b2 < 3; ++b2)
        for (int c = 0; c < 3; ++c) L[a][b2] += s[9 + 3 * a + c] * Mi[c][b2];
    gp[i] = g;
    kc[i] = {inv[0], inv[1], inv[2], inv[3], inv[4], inv[5]};
    sr[i] = {L[0][0],
             L[1][1],
             L[2][2],
             0.5 * (L[0][1] + L[1][0]),
             0.5 * (L[1][2] + L[2][1]),
             0.5 * (L[2][0] + L[0][2])};
    if (with_spin)
      sp[i] = {0.5 * (L[2][1] - L[1][2]), 0.5 * (L[0][2] - L[2][0]), 0.5 * (L[1][0] - L[0][1])};
  }
}

}  // namespace

void compute_gradients(ParticleStore& ps, const NeighborList& nl, kernels::KernelKind kernel,
                       PairWorkspace& ws, const ImageMap& image_source) {
  CSPH_REQUIRE(image_source.empty() || image_source.size() == ps.n_ghost(),
               "image_source: one entry per ghost");
  if (kernel == kernels::KernelKind::cubic_spline)
    return gradients<kernels::CubicSpline>(ps, nl, ws, image_source);
  gradients<kernels::WendlandC2>(ps, nl, ws, image_source);
}

}  // namespace csph
