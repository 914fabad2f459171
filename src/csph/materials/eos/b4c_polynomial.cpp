// REFERENCES: shell-paper Sec. III A; physics-notes.md sections 7.2, 7.4; docs/strength.md (J5,
// J6, J8, R1-R2); docs/equations.md (E60-E62).
// The B4C polynomial EOS bound to the model interface. Its pressure is history-dependent (damage
// D and bulking pressure dP_bulk), so update() reads those fields; eval() is the intact state.
#include "csph/materials/eos/b4c_polynomial.hpp"

#include <fmt/format.h>

#include "csph/particles/fields.hpp"

namespace csph::eos {

strength::JhParams jh_params_from(const ParamSet& p) {
  strength::JhParams j;
  auto get = [&](const char* k, double& v) { v = p.get_or(k, v); };
  get("rho0", j.rho0);
  get("K1", j.K1);
  get("K2", j.K2);
  get("K3", j.K3);
  get("T_i", j.intact.T);
  get("T_f", j.failed.T);
  get("G", j.G);
  get("sigma_i0", j.intact.sigma0);
  get("sigma_imax", j.intact.sigma_max);
  get("P_i0", j.intact.P0);
  get("sigma_f0", j.failed.sigma0);
  get("sigma_fmax", j.failed.sigma_max);
  get("P_f0", j.failed.P0);
  get("C", j.C);
  get("eps_dot0", j.eps_dot0);
  get("beta", j.beta);
  get("D1", j.D1);
  get("D2", j.D2);
  get("eps_f_min", j.eps_f_min);
  get("HEL", j.HEL);
  get("P_HEL", j.P_HEL);
  get("tau_f", j.tau_f);
  j.damage_law = p.get_or("damage_law", 0.0) >= 0.5 ? strength::DamageLaw::kinetic
                                                    : strength::DamageLaw::jh2_plastic_strain;
  return j;
}

std::string validate_b4c_eos(const ParamSet& p) {
  const strength::JhParams j = jh_params_from(p);
  if (j.K2 < 0 && !(j.K3 > 0 && j.K1 - j.K2 * j.K2 / (3.0 * j.K3) > 0))
    return fmt::format(
        "parameter 'K2' = {} makes dP/dmu <= 0 for some mu > 0 (need K2^2 < 3 K1 K3)", j.K2);
  if (!(j.failed.T <= j.intact.T))
    return fmt::format("parameter 'T_f' = {} must be <= T_i = {} (failed weaker than intact)",
                       j.failed.T, j.intact.T);
  return {};
}

namespace {

class B4cPolynomialEos final : public EosModel {
 public:
  explicit B4cPolynomialEos(B4cPolynomial law) : law_(law) {}
  double reference_density() const override { return law_.jh.rho0; }
  EosResult eval(double rho, double /*e*/) const override { return law_.eval_state(rho, 0, 0); }
  // No energy term: any e is consistent with a given (rho, p).
  double energy_from_pressure(double, double) const override { return 0.0; }
  std::vector<int> required_fields() const override {
    return {F::damage.index, F::bulking_pressure.index};
  }
  void update(ParticleStore& ps, std::size_t b, std::size_t e) const override {
    const auto rho = ps[F::density];
    const auto D = ps[F::damage];
    const auto dP = ps[F::bulking_pressure];
    auto p = ps[F::pressure];
    auto c = ps[F::sound_speed];
    auto s = ps[F::hugoniot_slope];
    auto pf = ps[F::pressure_floor];
#pragma omp parallel for schedule(static)
    for (std::size_t i = b; i < e; ++i) {
      const EosResult r = law_.eval_state(rho[i], D[i], dP[i]);
      p[i] = r.p;
      c[i] = r.c;
      s[i] = r.s;
      pf[i] = r.p_floor;
    }
  }

 private:
  B4cPolynomial law_;
};

}  // namespace

std::unique_ptr<EosModel> make_b4c_polynomial(const ParamSet& p) {
  B4cPolynomial law;
  law.jh = jh_params_from(p);
  strength::RiemannParams rp;
  rp.p_fit_max = p.get_or("p_fit_max", rp.p_fit_max);
  rp.s_min = p.get_or("s_min", rp.s_min);
  law.s = strength::riemann_slope(law.jh, rp);
  return std::make_unique<B4cPolynomialEos>(law);
}

}  // namespace csph::eos
