#include "csph/physics/pair_loop.hpp"

#include <omp.h>

#include <algorithm>
#include <span>

#include "csph/contact/solid.hpp"
#include "csph/physics/thread_range.hpp"

namespace csph {

namespace {

inline double minmod(double a, double b) {
  if (a * b <= 0.0) return 0.0;
  return std::abs(a) < std::abs(b) ? a : b;
}

// The partner's rate entries of one pair: its own rows in the rate columns or its row of the slab
// buffer (ax ay az drho de vsig).
struct PartnerRow {
  double* a;  // 3 doubles
  double *dr, *de, *vs;
};

// One pair with strength on at least one side (E54-E57): normal part from the Riemann solution
// (u*, P*) of the caller, tangential part from the acoustic shear problem (option B). The pair
// traction T = sigma*.G (G = e, or the corrected direction) enters a, drho/dt and de/dt of both
// sides antisymmetrically, so momentum and energy are conserved pair by pair. Sei, Sej: S_k.e;
// sni, snj: e.S_k.e.
// Inlined into the loop (GCC otherwise calls it, passing some thirty arguments per pair).
template <bool Correct>
[[gnu::always_inline]] inline void solid_pair(
    const Vec3& e, double r, double pstar, double ustar, double f, double vsig, const Vec3& vi,
    const Vec3& vj, double rhoi, double rhoj, double mi, double mj, const SymTensor3& Si,
    const SymTensor3& Sj, const Vec3& Sei, const Vec3& Sej, double sni, double snj, const Vec3& Dei,
    const Vec3& Dej, const Vec3& wi, const Vec3& wj, double zi, double zj, const Vec3& G,
    bool mean_continuity, double* bi, const PartnerRow* pj) {
  using contact::tangential;
  // Tangential jump a linear velocity field gives over the pair: r (D_mean.e + w_mean x e). A
  // ghost carries the transformed spin (det(R) R w); a pair across a periodic face is evaluated
  // once and writes both owned sides (thread_range.hpp, pair_partner).
  const Vec3 w = 0.5 * (wi + wj);
  const Vec3 De = 0.5 * (Dei + Dej);
  const Vec3 wxe{w.y * e.z - w.z * e.y, w.z * e.x - w.x * e.z, w.x * e.y - w.y * e.x};
  const Vec3 dv_lin = tangential(r * (De + wxe), e);
  const contact::ShearStar ss = contact::shear_star(zi, zj, tangential(vi, e), tangential(vj, e),
                                                    Sei - sni * e, Sej - snj * e, dv_lin);
  const Vec3 vstar = ustar * e + ss.v;
  Vec3 T = ss.t - pstar * e;  // sigma*.e = -P* e + t*_tau
  if constexpr (Correct) {
    // sigma* = -P* I + t*_tau (x) e + e (x) t*_tau + P_tau S_mean P_tau, applied to G (E57).
    const SymTensor3 Sm = 0.5 * (Si + Sj);
    const Vec3 Gt = tangential(G, e);
    T = (-pstar) * G + dot(e, G) * ss.t + dot(ss.t, G) * e + tangential(Sm.dot(Gt), e);
  }
  double wdi = dot(vi - vstar, G), wdj = dot(vstar - vj, G);
  if (mean_continuity) wdi = wdj = 0.5 * dot(vi - vj, G);  // E47, as for a fluid pair
  const double ei = dot(vstar - vi, T), ej = dot(vj - vstar, T);
  bi[0] += mj * f * T.x;
  bi[1] += mj * f * T.y;
  bi[2] += mj * f * T.z;
  bi[3] += mj * wdi * f * rhoi * rhoi;
  bi[4] += mj * f * ei;
  bi[5] = std::max(bi[5], vsig);
  if (pj) {
    pj->a[0] -= mi * f * T.x;
    pj->a[1] -= mi * f * T.y;
    pj->a[2] -= mi * f * T.z;
    *pj->dr += mi * wdj * f * rhoj * rhoj;
    *pj->de += mi * f * ej;
    *pj->vs = std::max(*pj->vs, vsig);
  }
}

// A thread accumulates the rows of its own block straight into the rate columns (ax ay az drho de
// vsig, loaded into and stored from a row of 6 doubles) and only the slab beyond its block into
// its buffer; the reduction adds the slabs of earlier threads first, in thread order, so every sum
// is grouped as with one full buffer per thread (performance.md 7.3).
struct RateRows {
  std::span<Vec3> a;
  std::span<double> dr, de, vs;
  void load(std::size_t i, double* r) const {
    r[0] = a[i].x, r[1] = a[i].y, r[2] = a[i].z, r[3] = dr[i], r[4] = de[i], r[5] = vs[i];
  }
  void store(std::size_t i, const double* r) const {
    a[i] = {r[0], r[1], r[2]}, dr[i] = r[3], de[i] = r[4], vs[i] = r[5];
  }
};

template <class Kernel, bool Reconstruct, bool Correct, bool Solid, class Solver>
PairStats pair_rates(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                     PairWorkspace& ws, const ImageMap& image_source, Solver solve) {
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
  // Solids (E54-E57): per-material shear modulus, deviatoric stress and spin.
  const auto mat = ps[F::material];
  const double* gmat = opt.shear_modulus.data();
  std::span<const SymTensor3> S;
  std::span<const Vec3> sp;
  if constexpr (Solid) S = ps[F::deviatoric_stress], sp = ps[F::spin];

  // The per-particle constants of the pair formulas. Solid runs keep them for owned and ghost
  // particles (48 B a slot); fluid runs compute a partner's on the fly, so that the fluid loop
  // stays within its memory budget (performance.md section 3.0): the same values either way.
  const auto make_side = [&](std::size_t k) {
    PairSideConst q;
    q.c3 = c[k] / 3.0;
    q.duk = contact::dukowicz_side(rho[k], c[k], s[k]);
    q.g = Solid ? gmat[mat[k]] : 0.0;
    q.zs = Solid ? std::sqrt(q.g * rho[k]) : 0.0;
    return q;
  };
  std::vector<PairSideConst>& sc = ws.side;
  if constexpr (Solid) {
    sc.resize(ps.size());
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < ps.size(); ++k) sc[k] = make_side(k);
  } else {
    std::vector<PairSideConst>().swap(sc);
  }
  const auto side = [&](std::size_t k) {
    if constexpr (Solid)
      return sc[k];
    else
      return make_side(k);
  };

  const int nt = omp_get_max_threads();
  auto a = ps[F::acceleration];
  auto drho = ps[F::density_rate];
  auto de = ps[F::energy_rate];
  auto vs = ps[F::signal_speed];
  const RateRows rows{a, drho, de, vs};
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  double* const ad = reinterpret_cast<double*>(a.data());  // as in analysis/probes.cpp
  ws.prepare(nt);
  std::int64_t npairs = 0;

#pragma omp parallel reduction(+ : npairs)
  {
    const int t = omp_get_thread_num();
    // The static block of `omp for schedule(static)`: rows [lo, end) in the rate columns, the
    // slab [end, hi) in the buffer.
    const ThreadRange tr = ws.begin_pass(nl, n, image_source, 6, t, omp_get_num_threads());
    std::vector<double>& b = ws.buf[static_cast<std::size_t>(t)];
    std::vector<std::int32_t>& cand = ws.cand[static_cast<std::size_t>(t)];
    const std::size_t end = tr.end;
    for (std::size_t i = tr.lo; i < end; ++i) {
      a[i] = Vec3{};
      drho[i] = de[i] = vs[i] = 0.0;
    }
    // Layout per particle: ax ay az drho de vsig.
    for (std::size_t i = tr.lo; i < end; ++i) {
      const Vec3 xi = x[i], vi = v[i];
      const double rhoi = rho[i], hi = h[i], mi = m[i], pi = p[i], ci = c[i], si = s[i];
      const double pfi = pf[i];
      const PairSideConst qi = side(i);
      Vec3 gpi{};
      SymTensor3 sri{}, kci{}, Si{};
      Vec3 wi{};
      if constexpr (Reconstruct) gpi = gp[i];
      if constexpr (Reconstruct || Solid) sri = sr[i];
      if constexpr (Correct) kci = kc[i];
      if constexpr (Solid) Si = S[i], wi = sp[i];
      double bi[6];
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
        ++npairs;
        const double r = std::sqrt(r2);
        const Vec3 e = (1.0 / r) * d;
        const double gw = -Kernel::grad(r, hij);
        const Vec3 vj = v[j];
        const double ul = dot(vi, e), ur = dot(vj, e);
        const double pj = p[j], rhoj = rho[j];
        const PairSideConst qj = side(j);
        double pl = pi, pr = pj, ulr = ul, urr = ur;
        [[maybe_unused]] bool solid = false;
        [[maybe_unused]] Vec3 Sei, Sej, Dei, Dej;
        [[maybe_unused]] double sni = 0, snj = 0;
        if constexpr (Solid) {
          // Normal traction into the same solver: p^R_k = p_k - e.S_k.e (E54).
          solid = qi.g > 0 || qj.g > 0;
          if (solid) {
            Sei = Si.dot(e), Sej = S[j].dot(e);
            sni = dot(e, Sei), snj = dot(e, Sej);
            pl -= sni, pr -= snj;
          }
        }
        if constexpr (Reconstruct || Solid) Dei = sri.dot(e), Dej = sr[j].dot(e);
        if constexpr (Reconstruct) {
          // Limited linear states at the contact point (E35); first order in strong compression
          // (E36), where the Riemann solver's dissipation is wanted.
          if (ul - ur < std::min(qi.c3, qj.c3)) {
            const double half = 0.5 * r;
            const double dp = 0.5 * (pj - pi), du = 0.5 * (ur - ul);
            pl += minmod(dot(gpi, e) * half, dp);
            pr -= minmod(dot(gp[j], e) * half, dp);
            ulr += minmod(dot(e, Dei) * half, du);
            urr -= minmod(dot(e, Dej) * half, du);
          }
        }
        const double cj = c[j], sj = s[j];
        const contact::Star st = solve(contact::Side{rhoi, ulr, pl, ci, si},
                                       contact::Side{rhoj, urr, pr, cj, sj}, qi, qj);
        // The linear-Hugoniot wave curves continue into tension; a contact carries no more
        // tension than the weaker side allows (a gas none: physics-notes section 4, caution 1).
        const double pstar = std::max(st.p, std::max(pfi, pf[j]));
        const double f = 2.0 * gw / (rhoi * rhoj);
        const double fp = pstar * f;
        const double vsig = std::max(ci, cj) + std::max(si, sj) * std::max(0.0, ul - ur);
        // Pair gradient direction: e, or with kernel-gradient correction the symmetric
        // G = (M_i^-1 + M_j^-1) e / 2 (E37), which keeps the pair terms antisymmetric.
        Vec3 G = e;
        if constexpr (Correct) G = 0.5 * (kci.dot(e) + kc[j].dot(e));
        // An owned partner (or a periodic image's source) gets the mirrored terms (other ghost
        // contributions belong to their source): its own rows straight in the rate columns, else
        // its row of the slab buffer.
        PartnerRow pjr{};
        if (w < n) {
          if (w < end)
            pjr = {ad + 3 * w, &drho[w], &de[w], &vs[w]};
          else {
            double* const bj = &b[6 * (w - end)];
            pjr = {bj, bj + 3, bj + 4, bj + 5};
          }
        }
        if constexpr (Solid) {
          if (solid) {
            solid_pair<Correct>(e, r, pstar, st.u, f, vsig, vi, vj, rhoi, rhoj, mi, m[j], Si, S[j],
                                Sei, Sej, sni, snj, Dei, Dej, wi, sp[j], qi.zs, qj.zs, G,
                                opt.mean_continuity, bi, w < n ? &pjr : nullptr);
            continue;
          }
        }
        Vec3 vstar_i{}, vstar_j{};  // v_i - v*, v* - v_j with v* = u* e + mean tangential part
        if constexpr (Correct) {
          const Vec3 vt = 0.5 * ((vi - ul * e) + (vj - ur * e));
          const Vec3 vsr = st.u * e + vt;
          vstar_i = vi - vsr;
          vstar_j = vsr - vj;
        }
        const double wdi = Correct ? dot(vstar_i, G) : ul - st.u;
        const double wdj = Correct ? dot(vstar_j, G) : st.u - ur;
        // Continuity (E47): the Riemann u* (E30, E37) or the pair mean, v* -> (v_i + v_j)/2;
        // along G, or along each side's own M^-1 e (E37b, fluid pairs).
        double cdi = wdi, cdj = wdj;
        if constexpr (Correct) {
          const bool own = opt.own_continuity_gradient;
          const Vec3 Gi = own ? kci.dot(e) : G, Gj = own ? kc[j].dot(e) : G;
          if (opt.mean_continuity)
            cdi = 0.5 * dot(vi - vj, Gi), cdj = 0.5 * dot(vi - vj, Gj);
          else if (own)
            cdi = dot(vstar_i, Gi), cdj = dot(vstar_j, Gj);
        } else if (opt.mean_continuity) {
          cdi = cdj = 0.5 * (ul - ur);
        }
        const double mj = m[j];
        bi[0] -= mj * fp * G.x;
        bi[1] -= mj * fp * G.y;
        bi[2] -= mj * fp * G.z;
        bi[3] += mj * cdi * f * rhoi * rhoi;
        bi[4] += mj * fp * wdi;
        bi[5] = std::max(bi[5], vsig);
        if (w < n) {
          pjr.a[0] += mi * fp * G.x;
          pjr.a[1] += mi * fp * G.y;
          pjr.a[2] += mi * fp * G.z;
          *pjr.dr += mi * cdj * f * rhoj * rhoj;
          *pjr.de += mi * fp * wdj;
          *pjr.vs = std::max(*pjr.vs, vsig);
        }
      }
      rows.store(i, bi);
    }
  }

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 ai{};
    double dr = 0, dee = 0, vm = c[i];
    for (int t = 0; t < nt; ++t) {
      const double* bi = ws.slab_row(t, i, 6);
      if (!bi) continue;
      ai += Vec3{bi[0], bi[1], bi[2]};
      dr += bi[3];
      dee += bi[4];
      vm = std::max(vm, bi[5]);
    }
    // Last, the owning thread's rows (the slabs cover only particles of later blocks).
    ai += a[i];
    dr += drho[i];
    dee += de[i];
    vm = std::max(vm, vs[i]);
    a[i] = ai;
    drho[i] = dr;
    de[i] = dee;
    vs[i] = vm;
  }
  return {npairs};
}

template <class Kernel, bool Reconstruct, bool Correct, bool Solid>
PairStats with_solver(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                      PairWorkspace& ws, const ImageMap& img) {
  if (opt.solver == contact::SolverKind::acoustic)
    return pair_rates<Kernel, Reconstruct, Correct, Solid>(
        ps, nl, opt, ws, img,
        [](const contact::Side& l, const contact::Side& r, const PairSideConst&,
           const PairSideConst&) { return contact::acoustic(l, r); });
  return pair_rates<Kernel, Reconstruct, Correct, Solid>(
      ps, nl, opt, ws, img,
      [](const contact::Side& l, const contact::Side& r, const PairSideConst& ql,
         const PairSideConst& qr) {
        return contact::dukowicz(l.u, l.p, ql.duk, r.u, r.p, qr.duk);
      });
}

// Solids take their own instantiation: a run without strength runs the fluid loop unchanged.
template <class Kernel, bool Reconstruct, bool Correct>
PairStats with_solid(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                     PairWorkspace& ws, const ImageMap& img) {
  const bool any = ps.enabled(F::deviatoric_stress) &&
                   std::any_of(opt.shear_modulus.begin(), opt.shear_modulus.end(),
                               [](double g) { return g > 0; });
  if (any) return with_solver<Kernel, Reconstruct, Correct, true>(ps, nl, opt, ws, img);
  return with_solver<Kernel, Reconstruct, Correct, false>(ps, nl, opt, ws, img);
}

template <class Kernel>
PairStats with_kernel(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                      PairWorkspace& ws, const ImageMap& img) {
  if (opt.reconstruct && opt.correct) return with_solid<Kernel, true, true>(ps, nl, opt, ws, img);
  if (opt.reconstruct) return with_solid<Kernel, true, false>(ps, nl, opt, ws, img);
  if (opt.correct) return with_solid<Kernel, false, true>(ps, nl, opt, ws, img);
  return with_solid<Kernel, false, false>(ps, nl, opt, ws, img);
}

}  // namespace

PairStats compute_pair_rates(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                             PairWorkspace& ws, const ImageMap& image_source) {
  CSPH_REQUIRE(image_source.empty() || image_source.size() == ps.n_ghost(),
               "image_source: one entry per ghost");
  if (opt.kernel == kernels::KernelKind::cubic_spline)
    return with_kernel<kernels::CubicSpline>(ps, nl, opt, ws, image_source);
  return with_kernel<kernels::WendlandC2>(ps, nl, opt, ws, image_source);
}

}  // namespace csph
