// REFERENCES: shell-paper Sec. III A, Eqs. 1-4, Table I; Johnson & Holmquist, AIP Conf. Proc. 309
// (1994) (JH-2 damage and bulking); physics-notes.md sections 3, 7; docs/strength.md (J1-J10,
// R3); docs/equations.md (E64-E66).
// Per-range loops of the B4C model around the pure functions of johnson_holmquist.hpp:
//   update_state (predicted):  S <- return to sigma_d(p, D, eps_dot) (no history), sigma_eq,
//                              c <- riemann_speed(c_B, G, rho, D) (R3)              (E64)
//   update_rates:              Jaumann rate with G (E50)
//   correct_state (end):       jh_return: damage J9/J10, bulking J8, return to
//                              sigma_d(P_{n+1}, D_{n+1}), eps_p                      (E65)
// eps_dot_eq is S3 of the strain_rate field (sym grad v of the last gradient pass; in
// update_state that is the previous evaluation's, lagged by one step).                (E66)
#include "csph/materials/strength/johnson_holmquist_model.hpp"

#include <fmt/format.h>

#include <cmath>

#include "csph/materials/eos/b4c_polynomial.hpp"
#include "csph/materials/strength/hypoelastic.hpp"
#include "csph/materials/strength/johnson_holmquist.hpp"
#include "csph/materials/strength/riemann_params.hpp"

namespace csph::strength {

namespace {

RiemannSpeed speed_of(double v) {
  return v < 0.5 ? RiemannSpeed::longitudinal
                 : (v < 1.5 ? RiemannSpeed::bulk : RiemannSpeed::damage_weighted);
}

class JohnsonHolmquistModel final : public StrengthModel {
 public:
  JohnsonHolmquistModel(JhParams p, RiemannSpeed speed) : p_(p), speed_(speed) {}
  double shear_modulus() const override { return p_.G; }
  std::vector<int> extra_fields() const override {
    return {F::damage.index, F::bulking_pressure.index};
  }

  void update_state(ParticleStore& ps, std::size_t b, std::size_t e) const override {
    auto S = ps[F::deviatoric_stress];
    auto seq = ps[F::equivalent_stress];
    auto c = ps[F::sound_speed];
    const auto P = ps[F::pressure];
    const auto rho = ps[F::density];
    const auto D = ps[F::damage];
    const auto d = ps[F::strain_rate];
#pragma omp parallel for schedule(static)
    for (std::size_t i = b; i < e; ++i) {
      const double ed = equivalent_strain_rate(d[i]);
      radial_return(S[i], strength_limit(p_, P[i], D[i], ed), p_.G);  // no history (E64)
      seq[i] = equivalent_stress(S[i]);
      c[i] = riemann_speed({speed_}, c[i], p_.G, rho[i], D[i]);  // c[i] = c_B from the EOS
    }
  }

  void correct_state(ParticleStore& ps, std::size_t b, std::size_t e, double dt) const override {
    auto S = ps[F::deviatoric_stress];
    auto seq = ps[F::equivalent_stress];
    auto ep = ps[F::plastic_strain];
    auto D = ps[F::damage];
    auto dP = ps[F::bulking_pressure];
    const auto rho = ps[F::density];
    const auto d = ps[F::strain_rate];
#pragma omp parallel for schedule(static)
    for (std::size_t i = b; i < e; ++i) {
      JhState st{S[i], D[i], ep[i], dP[i]};
      const JhStep r = jh_return(p_, equivalent_strain_rate(d[i]), dt, rho[i], st);
      S[i] = st.S, D[i] = st.D, ep[i] = st.eps_p, dP[i] = st.dP_bulk;  // (E65)
      seq[i] = r.sigma_eq;
    }
  }

 private:
  JhParams p_;
  RiemannSpeed speed_;
};

}  // namespace

const std::vector<ParamSpec>& johnson_holmquist_param_specs() {
  const JhParams d;  // JH-2 B4C base with the Table I(c) curves
  static const std::vector<ParamSpec> specs = {
      {"G", "GPa", "shear modulus", d.G, 0.0, 1e4, true},
      {"sigma_i0", "GPa", "intact strength at P_i0 (Eq. 2)", d.intact.sigma0, 0.0, 1e3, true},
      {"sigma_imax", "GPa", "intact strength asymptote (Eq. 2)", d.intact.sigma_max, 0.0, 1e3,
       true},
      {"P_i0", "GPa", "end of the linear part of sigma_i (Eq. 2)", d.intact.P0, -1e3, 1e3, false},
      {"sigma_f0", "GPa", "failed strength at P_f0 (Eq. 2)", d.failed.sigma0, 0.0, 1e3, false},
      {"sigma_fmax", "GPa", "failed strength asymptote (Eq. 2)", d.failed.sigma_max, 0.0, 1e3,
       false},
      {"P_f0", "GPa", "end of the linear part of sigma_f (Eq. 2)", d.failed.P0, -1e3, 1e3, false},
      {"C", "1", "strain-rate constant (Eq. 4)", d.C, 0.0, 1.0, false},
      {"eps_dot0", "1/us", "strain-rate divider (Eq. 4; 1e-6 /us = 1 /s)", d.eps_dot0, 0.0, 1e6,
       true},
      {"beta", "1", "bulking: fraction of released elastic energy (JH-2, unconfirmed 1.0)", d.beta,
       0.0, 1.0, false},
      {"damage_law", "1", "0: JH-2 plastic strain (J9), 1: kinetic (J10)", 0.0, 0.0, 1.0, false},
      {"D1", "1", "JH-2 eps_p^f = D1 (P* + T*)^D2", d.D1, 0.0, 10.0, true},
      {"D2", "1", "JH-2 exponent", d.D2, 0.0, 10.0, false},
      {"eps_f_min", "1", "floor of eps_p^f", d.eps_f_min, 0.0, 10.0, false},
      {"HEL", "GPa", "JH-2 HEL (normalisation)", d.HEL, 0.0, 1e3, true},
      {"P_HEL", "GPa", "JH-2 pressure at the HEL (P* = P/P_HEL)", d.P_HEL, 0.0, 1e3, true},
      {"tau_f", "us", "kinetic-law failure time (J10)", d.tau_f, 0.0, 1e3, true},
      {"riemann_speed", "1", "solver's c: 0 c_L, 1 c_B, 2 damage-weighted (R3)", 0.0, 0.0, 2.0,
       false},
  };
  return specs;
}

std::unique_ptr<StrengthModel> make_johnson_holmquist(const ParamSet& p) {
  return std::make_unique<JohnsonHolmquistModel>(eos::jh_params_from(p),
                                                 speed_of(p.get_or("riemann_speed", 0.0)));
}

std::string check_johnson_holmquist(const ParamSet& p) {
  if (!p.has("K1") || !p.has("T_i"))
    return "strength 'johnson_holmquist' needs eos 'b4c_polynomial' (parameters 'K1', 'T_i')";
  const double law = p.get_or("damage_law", 0.0), rs = p.get_or("riemann_speed", 0.0);
  if (law != 0.0 && law != 1.0)
    return fmt::format("parameter 'damage_law' = {} must be 0 (JH-2) or 1 (kinetic)", law);
  if (rs != 0.0 && rs != 1.0 && rs != 2.0)
    return fmt::format("parameter 'riemann_speed' = {} must be 0, 1 or 2", rs);
  return validate(eos::jh_params_from(p));
}

}  // namespace csph::strength
