#include "csph/physics/pair_loop.hpp"

#include <omp.h>

#include <algorithm>

namespace csph {

namespace {

inline double minmod(double a, double b) {
  if (a * b <= 0.0) return 0.0;
  return std::abs(a) < std::abs(b) ? a : b;
}

template <class Kernel, bool Reconstruct, bool Correct, class Solver>
PairStats pair_rates(ParticleStore& ps, const NeighborList& nl, PairWorkspace& ws, Solver solve,
                     bool mean_continuity) {
  const std::size_t n = ps.n_owned();
  const auto x = ps[F::position];
  const auto v = ps[F::velocity];
  const auto m = ps[F::mass];
  const auto rho = ps[F::density];
  const auto p = ps[F::pressure];
  const auto c = ps[F::sound_speed];
  const auto s = ps[F::hugoniot_slope];
  const auto h = ps[F::smoothing_length];
  const auto pf = ps[F::pressure_floor];
  const auto gp = ps[F::pressure_gradient];
  const auto sr = ps[F::strain_rate];
  const auto kc = ps[F::kernel_correction];

  const int nt = omp_get_max_threads();
  ws.buf.resize(static_cast<std::size_t>(nt));
  std::int64_t npairs = 0;

#pragma omp parallel reduction(+ : npairs)
  {
    const int t = omp_get_thread_num();
    std::vector<double>& b = ws.buf[static_cast<std::size_t>(t)];
    b.assign(6 * n, 0.0);
    // Layout per particle: ax ay az drho de vsig.
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = x[i], vi = v[i];
      const double rhoi = rho[i], hi = h[i], mi = m[i];
      double* bi = &b[6 * i];
      for (std::int64_t k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)]);
        const Vec3 d = x[j] - xi;
        const double r2 = norm2(d);
        const double hij = 0.5 * (hi + h[j]);
        const double supp = kernels::kSupport * hij;
        if (r2 >= supp * supp) continue;
        ++npairs;
        const double r = std::sqrt(r2);
        const Vec3 e = (1.0 / r) * d;
        const double gw = -Kernel::grad(r, hij);
        const double ul = dot(vi, e), ur = dot(v[j], e);
        double pl = p[i], pr = p[j], ulr = ul, urr = ur;
        if constexpr (Reconstruct) {
          // Limited linear states at the contact point (E35); first order in strong compression
          // (E36), where the Riemann solver's dissipation is wanted.
          if (ul - ur < std::min(c[i], c[j]) / 3.0) {
            const double half = 0.5 * r;
            const double dp = 0.5 * (p[j] - p[i]), du = 0.5 * (ur - ul);
            pl += minmod(dot(gp[i], e) * half, dp);
            pr -= minmod(dot(gp[j], e) * half, dp);
            ulr += minmod(dot(e, sr[i].dot(e)) * half, du);
            urr -= minmod(dot(e, sr[j].dot(e)) * half, du);
          }
        }
        const contact::Star st = solve(contact::Side{rhoi, ulr, pl, c[i], s[i]},
                                       contact::Side{rho[j], urr, pr, c[j], s[j]});
        // The linear-Hugoniot wave curves continue into tension; a contact carries no more
        // tension than the weaker side allows (a gas none: physics-notes section 4, caution 1).
        const double pstar = std::max(st.p, std::max(pf[i], pf[j]));
        const double f = 2.0 * gw / (rhoi * rho[j]);
        const double fp = pstar * f;
        const double vsig = std::max(c[i], c[j]) + std::max(s[i], s[j]) * std::max(0.0, ul - ur);
        // Pair gradient direction: e, or with kernel-gradient correction the symmetric
        // G = (M_i^-1 + M_j^-1) e / 2 (E37), which keeps the pair terms antisymmetric.
        Vec3 G = e;
        Vec3 vstar_i{}, vstar_j{};  // v_i - v*, v* - v_j with v* = u* e + mean tangential part
        if constexpr (Correct) {
          G = 0.5 * (kc[i].dot(e) + kc[j].dot(e));
          const Vec3 vt = 0.5 * ((vi - ul * e) + (v[j] - ur * e));
          const Vec3 vs = st.u * e + vt;
          vstar_i = vi - vs;
          vstar_j = vs - v[j];
        }
        const double wi = Correct ? dot(vstar_i, G) : ul - st.u;
        const double wj = Correct ? dot(vstar_j, G) : st.u - ur;
        // Continuity (E47): the Riemann u* (E30, E37) or the pair mean, v* -> (v_i + v_j)/2.
        double ci = wi, cj = wj;
        if (mean_continuity) {
          ci = Correct ? 0.5 * dot(vi - v[j], G) : 0.5 * (ul - ur);
          cj = ci;
        }
        const double mj = m[j];
        bi[0] -= mj * fp * G.x;
        bi[1] -= mj * fp * G.y;
        bi[2] -= mj * fp * G.z;
        bi[3] += mj * ci * f * rhoi * rhoi;
        bi[4] += mj * fp * wi;
        bi[5] = std::max(bi[5], vsig);
        if (j < n) {  // owned partner: mirrored terms (ghost contributions belong to their source)
          double* bj = &b[6 * j];
          bj[0] += mi * fp * G.x;
          bj[1] += mi * fp * G.y;
          bj[2] += mi * fp * G.z;
          bj[3] += mi * cj * f * rho[j] * rho[j];
          bj[4] += mi * fp * wj;
          bj[5] = std::max(bj[5], vsig);
        }
      }
    }
  }

  auto a = ps[F::acceleration];
  auto drho = ps[F::density_rate];
  auto de = ps[F::energy_rate];
  auto vs = ps[F::signal_speed];
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 ai{};
    double dr = 0, dee = 0, vm = c[i];
    for (int t = 0; t < nt; ++t) {
      const double* bi = &ws.buf[static_cast<std::size_t>(t)][6 * i];
      ai += Vec3{bi[0], bi[1], bi[2]};
      dr += bi[3];
      dee += bi[4];
      vm = std::max(vm, bi[5]);
    }
    a[i] = ai;
    drho[i] = dr;
    de[i] = dee;
    vs[i] = vm;
  }
  return {npairs};
}

template <class Kernel, bool Reconstruct, bool Correct>
PairStats with_solver(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                      PairWorkspace& ws) {
  if (opt.solver == contact::SolverKind::acoustic)
    return pair_rates<Kernel, Reconstruct, Correct>(
        ps, nl, ws,
        [](const contact::Side& l, const contact::Side& r) { return contact::acoustic(l, r); },
        opt.mean_continuity);
  return pair_rates<Kernel, Reconstruct, Correct>(
      ps, nl, ws,
      [](const contact::Side& l, const contact::Side& r) { return contact::dukowicz(l, r); },
      opt.mean_continuity);
}

template <class Kernel>
PairStats with_kernel(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                      PairWorkspace& ws) {
  if (opt.reconstruct && opt.correct) return with_solver<Kernel, true, true>(ps, nl, opt, ws);
  if (opt.reconstruct) return with_solver<Kernel, true, false>(ps, nl, opt, ws);
  if (opt.correct) return with_solver<Kernel, false, true>(ps, nl, opt, ws);
  return with_solver<Kernel, false, false>(ps, nl, opt, ws);
}

}  // namespace

PairStats compute_pair_rates(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                             PairWorkspace& ws) {
  if (opt.kernel == kernels::KernelKind::cubic_spline)
    return with_kernel<kernels::CubicSpline>(ps, nl, opt, ws);
  return with_kernel<kernels::WendlandC2>(ps, nl, opt, ws);
}

}  // namespace csph
