// REFERENCES: shell-paper Sec. III A, Eqs. 1-4; physics-notes.md section 7; docs/strength.md.
#include "csph/materials/strength/johnson_holmquist.hpp"

#include <fmt/format.h>

namespace csph::strength {

namespace {

std::string bad(const char* name, double v, const char* why) {
  return fmt::format("johnson_holmquist: parameter '{}' = {} {}", name, v, why);
}

std::string check_curve(const StrengthCurve& c, bool intact) {
  const char* s0 = intact ? "sigma_i0" : "sigma_f0";
  const char* smax = intact ? "sigma_imax" : "sigma_fmax";
  const char* p0 = intact ? "P_i0" : "P_f0";
  const char* t = intact ? "T_i" : "T_f";
  if (!std::isfinite(c.sigma0) || (intact ? !(c.sigma0 > 0) : !(c.sigma0 >= 0)))
    return bad(s0, c.sigma0, intact ? "must be > 0" : "must be >= 0");
  if (!std::isfinite(c.sigma_max) || !(c.sigma_max >= c.sigma0))
    return bad(smax, c.sigma_max, fmt::format("must be >= {} = {}", s0, c.sigma0).c_str());
  if (!std::isfinite(c.T) || !(c.T >= 0)) return bad(t, c.T, "must be >= 0");
  if (!std::isfinite(c.P0) || !(c.P0 + c.T > 0))
    return bad(p0, c.P0, fmt::format("must be > -{} = {}", t, -c.T).c_str());
  return {};
}

}  // namespace

std::string validate(const JhParams& p) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!pos(p.rho0)) return bad("rho0", p.rho0, "must be > 0");
  if (!pos(p.G)) return bad("G", p.G, "must be > 0");
  if (!pos(p.K1)) return bad("K1", p.K1, "must be > 0");
  if (!nonneg(p.K3)) return bad("K3", p.K3, "must be >= 0 (P(mu) must keep rising)");
  if (!std::isfinite(p.K2)) return bad("K2", p.K2, "must be finite");
  // dP/dmu = K1 + 2 K2 mu + 3 K3 mu^2 > 0 for all mu >= 0.
  if (p.K2 < 0 && !(p.K3 > 0 && p.K1 - p.K2 * p.K2 / (3.0 * p.K3) > 0))
    return bad("K2", p.K2, "makes dP/dmu <= 0 for some mu > 0 (need K2^2 < 3 K1 K3)");
  const double nu = poisson_ratio(p);
  if (!(nu > -1.0 && nu < 0.5))
    return bad("poisson_ratio", nu, "(from K1, G) must lie in (-1, 0.5)");
  if (auto e = check_curve(p.intact, true); !e.empty()) return e;
  if (auto e = check_curve(p.failed, false); !e.empty()) return e;
  if (!(p.failed.sigma_max <= p.intact.sigma_max))
    return bad("sigma_fmax", p.failed.sigma_max,
               "must be <= sigma_imax (failed weaker than intact)");
  if (!(p.failed.T <= p.intact.T)) return bad("T_f", p.failed.T, "must be <= T_i");
  if (!nonneg(p.C)) return bad("C", p.C, "must be >= 0");
  if (!pos(p.eps_dot0)) return bad("eps_dot0", p.eps_dot0, "must be > 0");
  if (!(nonneg(p.beta) && p.beta <= 1.0)) return bad("beta", p.beta, "must lie in [0, 1]");
  if (!pos(p.D1)) return bad("D1", p.D1, "must be > 0");
  if (!nonneg(p.D2)) return bad("D2", p.D2, "must be >= 0");
  if (!nonneg(p.eps_f_min)) return bad("eps_f_min", p.eps_f_min, "must be >= 0");
  if (!pos(p.P_HEL)) return bad("P_HEL", p.P_HEL, "must be > 0");
  if (!(std::isfinite(p.HEL) && p.HEL > p.P_HEL)) return bad("HEL", p.HEL, "must be > P_HEL");
  if (!pos(p.tau_f)) return bad("tau_f", p.tau_f, "must be > 0");
  if (p.damage_law != DamageLaw::jh2_plastic_strain && p.damage_law != DamageLaw::kinetic)
    return bad("damage_law", static_cast<double>(p.damage_law), "is not a known law");
  return {};
}

HelState hel_uniaxial(const JhParams& p, double eps_dot_eq) {
  const double f = rate_factor(p.C, eps_dot_eq, p.eps_dot0);
  auto g = [&](double mu) {
    return 2.0 * p.G * std::log1p(mu) - curve_strength(p.intact, eos_pressure(p, mu)) * f;
  };
  // 2G ln(1+mu) exceeds sigma_max f beyond mu_hi; scan for the first sign change, then bisect.
  const double mu_hi = std::expm1(1.01 * p.intact.sigma_max * f / (2.0 * p.G)) + 1e-6;
  const int n = 4000;
  double lo = 0.0, hi = mu_hi;
  for (int k = 1; k <= n; ++k) {
    const double mu = mu_hi * k / n;
    if (g(mu) >= 0) {
      lo = mu_hi * (k - 1) / n, hi = mu;
      break;
    }
  }
  for (int k = 0; k < 100; ++k) {
    const double m = 0.5 * (lo + hi);
    (g(m) < 0 ? lo : hi) = m;
  }
  HelState h;
  h.mu = 0.5 * (lo + hi);
  h.P = eos_pressure(p, h.mu);
  h.sigma_eq = 2.0 * p.G * std::log1p(h.mu);
  h.sigma_x = h.P + 2.0 / 3.0 * h.sigma_eq;
  return h;
}

JhStep jh_update(const JhParams& p, const Tensor3& L, double dt, double rho, JhState& st) {
  // 2. Elastic predictor (Jaumann, S1); the rest is the return with history.
  st.S = advance_deviatoric(st.S, L, p.G, dt);
  return jh_return(p, equivalent_strain_rate(L), dt, rho, st);
}

JhStep jh_return(const JhParams& p, double ed, double dt, double rho, JhState& st) {
  JhStep out;
  const double D0 = st.D;
  const double mu = eos_mu(p, rho);
  const double p_poly = eos_pressure(p, mu);
  // 1. Pressure at the start-of-step damage and bulking, with the tensile cutoff (J5, J6).
  const double p_raw = p_poly + st.dP_bulk;
  const double t0 = tensile_limit(p, D0);
  const double P = std::max(p_raw, -t0);
  // 2. The trial deviator st.S against the current limit sigma_d(P, D_n, eps_dot) (J1-J4).
  SymTensor3 S = st.S;
  const double sig_tr = equivalent_stress(S);
  const double sd0 = strength_limit(p, P, D0, ed);
  // 3. Damage (J9 or J10) from the trial state against the current limit.
  double D1 = D0;
  if (p.damage_law == DamageLaw::jh2_plastic_strain) {
    D1 = damage_jh2(p, D0, std::max(0.0, sig_tr - sd0) / (3.0 * p.G), P);
  } else {
    const bool on_surface = sig_tr >= sd0 * (1.0 - 1e-12) || p_raw <= -t0;
    D1 = damage_kinetic(D0, dt, p.tau_f, on_surface);
  }
  // 4. Bulking (J8) from the elastic energy released by the strength drop at fixed P.
  if (D1 > D0 && p.beta > 0) {
    const double dU = released_elastic_energy(sd0, strength_limit(p, P, D1, ed), p.G);
    st.dP_bulk = bulking_update(st.dP_bulk, mu, p.K1, p.beta, dU);
  }
  // 5. End-of-step pressure and radial return to sigma_d(P_{n+1}, D_{n+1}) (S4).
  out.p = std::max(p_poly + st.dP_bulk, -tensile_limit(p, D1));
  out.sigma_limit = strength_limit(p, out.p, D1, ed);
  const ReturnResult r = radial_return(S, out.sigma_limit, p.G);
  st.S = S;
  st.D = D1;
  st.eps_p += r.dep;
  out.sigma_eq = r.plastic ? out.sigma_limit : r.sigma_trial;
  out.dep = r.dep;
  out.dw = plastic_work_per_mass(out.sigma_limit, r.dep, rho);
  out.dD = D1 - D0;
  out.c_bulk = bulk_sound_speed(p, rho);
  out.c_long = longitudinal_sound_speed(out.c_bulk, p.G, rho);
  return out;
}

}  // namespace csph::strength
