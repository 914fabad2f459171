// The EOS registry (design.md section 2: one explicit table per model family, no macros).
#include <cmath>

#include "csph/materials/eos.hpp"
#include "csph/materials/eos/b4c_polynomial.hpp"
#include "csph/materials/eos/ideal_gas.hpp"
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
        {"gruneisen_q", "1", "Gamma rho = Gamma0 rho0^q rho^(1-q); 0 = Eq. 17 as printed", 0.0,
         0.0, 1.0, false},
        {"c_floor", "1", "sound speed floor in tension, fraction of c0", 0.1, 0.0, 1.0, true},
        {"tension_limit", "GPa", "largest tension a contact carries (default: unlimited)", 1e300,
         0.0, 1e300, false}},
       &make_mie_gruneisen},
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
