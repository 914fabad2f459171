// The EOS registry (design.md section 2: one explicit table per model family, no macros).
#include <cmath>
#include <tuple>
#include <utility>

#include "csph/materials/eos.hpp"
#include "csph/materials/eos/b4c_polynomial.hpp"
#include "csph/materials/eos/ideal_gas.hpp"
#include "csph/materials/eos/jwl_two_phase.hpp"
#include "csph/materials/eos/mie_gruneisen.hpp"

namespace csph {

namespace {

// Binds a point-wise law to the model interface; update() stays in EosModel (one virtual call
// per particle is cheap next to the pair loop).
template <class Law>
class PointwiseEos final : public EosModel {
 public:
  explicit PointwiseEos(Law law) : law_(law) {}
  double reference_density() const override { return law_.rho0; }
  EosResult eval(double rho, double e) const override { return law_.eval(rho, e); }
  double energy_from_pressure(double rho, double p) const override {
    return law_.energy_from_pressure(rho, p);
  }
  bool energy_nonnegative() const override { return Law::energy_nonnegative; }
  bool tension_needs_expansion() const override {
    if constexpr (requires { Law::tension_needs_expansion; })
      return Law::tension_needs_expansion;
    else
      return false;
  }

 private:
  Law law_;
};

std::unique_ptr<EosModel> make_ideal_gas(const ParamSet& p) {
  eos::IdealGas g;
  g.gamma = p.get("gamma");
  g.rho0 = p.get("rho0");
  return std::make_unique<PointwiseEos<eos::IdealGas>>(g);
}

std::unique_ptr<EosModel> make_mie_gruneisen(const ParamSet& p) {
  eos::MieGruneisen m;
  m.rho0 = p.get("rho0");
  m.c0 = p.get("c0");
  m.s = p.get("s");
  m.gamma0 = p.get("gamma0");
  m.q = p.get("gruneisen_q");
  m.c_floor = p.get("c_floor");
  m.tension_limit = p.get("tension_limit");
  return std::make_unique<PointwiseEos<eos::MieGruneisen>>(m);
}

// Two-phase JWL with ignition and growth (PBX-9404 defaults, shell-paper Table II and Eq. 5).
std::unique_ptr<EosModel> make_jwl_two_phase(const ParamSet& p) {
  eos::JwlTwoPhaseOptions o;
  explosive::Pbx9404& x = o.set;
  x.rho0 = p.get("rho0");
  x.Q = p.get("Q");
  for (auto [k, pre] : {std::pair{&x.solid, "solid_"}, std::pair{&x.gas, "gas_"}}) {
    const std::string s(pre);
    *k = {p.get(s + "A"),  p.get(s + "B"),     p.get(s + "R1"),
          p.get(s + "R2"), p.get(s + "omega"), p.get(s + "cv")};
  }
  x.rate = {p.get("ig_I"), p.get("ig_J"), p.get("ig_x"),
            p.get("ig_y"), p.get("ig_r"), p.get("ig_z")};
  x.riemann_solid = {p.get("riemann_c_solid"), p.get("riemann_s_solid")};
  x.riemann_gas = {p.get("riemann_c_gas"), p.get("riemann_s_gas")};
  o.riemann_c_thermo = p.get("riemann_c_thermo") != 0.0;
  o.tension_limit = p.get("tension_limit");
  o.ig_tol = p.get("ig_tol");
  return std::make_unique<eos::JwlTwoPhaseEos>(o);
}

std::vector<ParamSpec> jwl_two_phase_specs() {
  const explosive::Pbx9404 d;
  std::vector<ParamSpec> v = {
      {"rho0", "g/cm^3", "solid reference density (both JWLs are normalised by it)", d.rho0, 0.0,
       1e3, true},
      {"Q", "MJ/kg", "heat of reaction (Eq. 7: e0_g = -rho0 Q)", d.Q, 0.0, 1e3, false}};
  for (auto [k, pre, what] : {std::tuple{&d.solid, "solid_", "unreacted solid"},
                              std::tuple{&d.gas, "gas_", "products"}}) {
    const std::string s(pre), w(what);
    v.push_back({s + "A", "GPa", "JWL A, " + w, k->A, -1e6, 1e6, false});
    v.push_back({s + "B", "GPa", "JWL B, " + w, k->B, -1e6, 1e6, false});
    v.push_back({s + "R1", "1", "JWL R1, " + w, k->R1, 0.0, 100.0, true});
    v.push_back({s + "R2", "1", "JWL R2, " + w, k->R2, 0.0, 100.0, true});
    v.push_back({s + "omega", "1", "JWL Grueneisen omega, " + w, k->omega, 0.0, 10.0, true});
    v.push_back({s + "cv", "MJ/(kg K)", "specific heat c_v, " + w, k->cv, 0.0, 1.0, true});
  }
  const explosive::IgnitionGrowthParams& r = d.rate;
  v.insert(
      v.end(),
      {{"ig_I", "1/us", "Eq. 5 ignition coefficient I", r.I, 0.0, 1e6, false},
       {"ig_J", "1/us GPa^-z", "Eq. 5 growth coefficient", r.J, 0.0, 1e6, false},
       {"ig_x", "1", "Eq. 5 exponent of (1 - lambda)", r.x, 0.0, 1.0, false},
       {"ig_y", "1", "Eq. 5 exponent of lambda (2/9 paper, 2/3 Lee-Tarver)", r.y, 0.0, 1.0, false},
       {"ig_r", "1", "Eq. 5 exponent of the compression eta", r.r, 0.0, 20.0, false},
       {"ig_z", "1", "Eq. 5 exponent of the pressure", r.z, 0.0, 10.0, false},
       {"riemann_c_solid", "km/s", "Eq. 14 c_s (unreacted Us-up intercept)", d.riemann_solid.c, 0.0,
        100.0, true},
       {"riemann_s_solid", "1", "Eq. 15 s_s (unreacted Us-up slope)", d.riemann_solid.s, 0.0, 10.0,
        true},
       {"riemann_c_gas", "km/s", "Eq. 14 c_g = c_CJ", d.riemann_gas.c, 0.0, 100.0, true},
       {"riemann_s_gas", "1", "Eq. 15 s_g = (omega_g + 2)/2", d.riemann_gas.s, 0.0, 10.0, true},
       {"riemann_c_thermo", "1", "1: c = max(Eq. 14, isentropic mixture c) (E72); 0: Eq. 14 alone",
        1.0, 0.0, 1.0, false},
       {"removal_pressure", "GPa",
        "fully reacted gas below this pressure is removed at a rebuild (0: never; E75, E91)", 1.0,
        0.0, 1e3, false},
       {"tension_limit", "GPa", "largest tension a contact carries (0: none)", 0.0, 0.0, 1e300,
        false},
       {"ig_tol", "1", "local error tolerance of the Eq. 5 sub-cycling", 1e-8, 1e-14, 1e-2,
        false}});
  return v;
}

const ParamSpec kRho0{"rho0", "g/cm^3", "reference density", std::nullopt, 0.0, 1e3, true};

}  // namespace

const std::vector<EosEntry>& eos_registry() {
  static const std::vector<EosEntry> table = {
      {"ideal_gas",
       "ideal gas p = (gamma-1) rho e",
       "physics-notes sec. 4",
       {kRho0, {"gamma", "1", "ratio of specific heats", 1.4, 1.0, 10.0, true}},
       &make_ideal_gas},
      {"mie_gruneisen",
       "Mie-Grueneisen with linear Us-up Hugoniot reference",
       "shell-paper Eqs. 17-18",
       {kRho0,
        {"c0", "km/s", "bulk sound speed of the Us-up fit", std::nullopt, 0.0, 100.0, true},
        {"s", "1", "Us-up slope", std::nullopt, 0.0, 10.0, true},
        {"gamma0", "1", "Grueneisen coefficient", std::nullopt, 0.0, 10.0, false},
        {"gruneisen_q", "1", "Gamma rho = Gamma0 rho0^q rho^(1-q); 0 = Eq. 17 as printed", 0.0, 0.0,
         1.0, false},
        {"c_floor", "1", "sound speed floor in tension, fraction of c0", 0.1, 0.0, 1.0, true},
        {"tension_limit", "GPa", "largest tension a contact carries (default: unlimited)", 1e300,
         0.0, 1e300, false}},
       &make_mie_gruneisen},
      {"jwl_two_phase",
       "two-phase JWL (solid + products in P-T equilibrium) with ignition and growth",
       "shell-paper Sec. III B, Eqs. 5-15, Table II", jwl_two_phase_specs(), &make_jwl_two_phase},
      {"b4c_polynomial",
       "boron carbide: JH-2 polynomial EOS with bulking pressure and damage-dependent tensile "
       "limit T(D) (history fields from the B4C strength model)",
       "shell-paper Sec. III A; JH-2 (physics-notes 7.2); E60-E62",
       {{"rho0", "g/cm^3", "reference density", 2.51, 0.0, 1e3, true},
        {"K1", "GPa", "bulk modulus (linear EOS coefficient)", 233.0, 0.0, 1e5, true},
        {"K2", "GPa", "quadratic EOS coefficient", -593.0, -1e6, 1e6, false},
        {"K3", "GPa", "cubic EOS coefficient", 2800.0, 0.0, 1e7, false},
        {"T_i", "GPa", "tensile pressure limit, intact (JH-2 T)", 0.26, 0.0, 1e3, false},
        {"T_f", "GPa", "tensile pressure limit, failed (T -> T_f at D = 1)", 0.0, 0.0, 1e3, false},
        {"p_fit_max", "GPa", "upper end of the Us-up fit giving the solver's s", 40.0, 0.0, 1e4,
         true},
        {"s_min", "1", "floor of the solver's s", 0.1, 0.0, 10.0, true}},
       &eos::make_b4c_polynomial,
       &eos::validate_b4c_eos},
  };
  return table;
}

const EosEntry* find_eos(const std::string& name) {
  for (const auto& e : eos_registry())
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace csph
