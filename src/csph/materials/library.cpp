// REFERENCES: shell-paper Table III (Pb, PMMA); physics-notes.md section 10 (compendium sets,
// with their trust labels; Steinberg G0, Y0 for the strength sets).
#include "csph/materials/library.hpp"

namespace csph {

const std::vector<LibrarySet>& material_library() {
  static const std::vector<LibrarySet> lib = {
      {"pb_shell_paper",
       "lead, Mie-Grueneisen, tensile failure at 1 GPa (Sec. IV D)",
       "mie_gruneisen",
       {{"rho0", 11.35}, {"c0", 2.58}, {"s", 1.26}, {"gamma0", 1.7}, {"cavitation_pressure", 1.0}},
       "shell-paper Table III [reference paper]"},
      {"pmma_shell_paper",
       "plexiglass, Mie-Grueneisen",
       "mie_gruneisen",
       {{"rho0", 1.19}, {"c0", 3.5}, {"s", 1.15}, {"gamma0", 0.97}},
       "shell-paper Table III [reference paper]"},
      {"cu_ofhc",
       "OFHC copper, Mie-Grueneisen",
       "mie_gruneisen",
       {{"rho0", 8.93}, {"c0", 3.94}, {"s", 1.489}, {"gamma0", 2.02}, {"gruneisen_q", 1.0}},
       "Steinberg UCRL-MA-106439 via Uintah SCG_CopperOFHC.xml [checked]"},
      {"al_6061",
       "aluminium 6061-T6, Mie-Grueneisen",
       "mie_gruneisen",
       {{"rho0", 2.703}, {"c0", 5.24}, {"s", 1.40}, {"gamma0", 1.97}, {"gruneisen_q", 1.0}},
       "Steinberg via Uintah SCG_Aluminum6061-T6.xml [checked]"},
      {"lif",
       "lithium fluoride [100], Mie-Grueneisen",
       "mie_gruneisen",
       {{"rho0", 2.638}, {"c0", 5.15}, {"s", 1.35}, {"gamma0", 1.69}, {"gruneisen_q", 1.0}},
       "Steinberg via Uintah SCG_LithiumFluoride.xml [checked]"},
      {"pb_steinberg",
       "lead, Mie-Grueneisen (linear term of Steinberg's fit)",
       "mie_gruneisen",
       {{"rho0", 11.34}, {"c0", 2.006}, {"s", 1.429}, {"gamma0", 2.74}, {"gruneisen_q", 1.0}},
       "Steinberg 1996 [unconfirmed]"},
      {"pmma_lasl",
       "PMMA, Mie-Grueneisen",
       "mie_gruneisen",
       {{"rho0", 1.186}, {"c0", 2.598}, {"s", 1.516}, {"gamma0", 0.97}, {"gruneisen_q", 1.0}},
       "Marsh, LASL Shock Hugoniot Data 1980 [unconfirmed]"},
      {"pbx9404_shell_paper",
       "PBX-9404, two-phase JWL with ignition and growth",
       "jwl_two_phase",
       {{"rho0", 1.842},
        {"Q", 5.39},
        {"solid_A", 6969.0},
        {"solid_B", -172.7},
        {"solid_R1", 7.8},
        {"solid_R2", 3.9},
        {"solid_omega", 0.8578},
        {"solid_cv", 1.360e-3},
        {"gas_A", 852.4},
        {"gas_B", 18.02},
        {"gas_R1", 4.6},
        {"gas_R2", 1.3},
        {"gas_omega", 0.38},
        {"gas_cv", 0.571e-3},
        {"ig_I", 44.0},
        {"ig_J", 0.126},
        {"ig_x", 2.0 / 9.0},
        {"ig_y", 2.0 / 9.0},
        {"ig_r", 4.0},
        {"ig_z", 1.6},
        {"riemann_c_solid", 2.319},
        {"riemann_s_solid", 1.447},
        {"riemann_c_gas", 6.502},
        {"riemann_s_gas", 1.19}},
       "shell-paper Table II and Eq. 5 (Lee-Tarver 1980 constants) [reference paper]"},
      // Boron carbide: JH-2 B4C base (rho0, K1-K3, T = T_i) with the shell paper's Table I strength
      // columns (a), (b), (c) (strength keys: B4C strength model, docs/strength.md).
      {"b4c_hard",
       "boron carbide, Table I(a) 'hard' (Vogler)",
       "b4c_polynomial",
       {{"rho0", 2.51}, {"K1", 233.0}, {"K2", -593.0}, {"K3", 2800.0}, {"T_i", 0.26}, {"T_f", 0.0}},
       "shell-paper Table I(a) [reference paper]; JH-2 B4C, Radioss /MAT/LAW79 [checked]"},
      {"b4c_soft",
       "boron carbide, Table I(b) 'soft' (Grady)",
       "b4c_polynomial",
       {{"rho0", 2.51}, {"K1", 233.0}, {"K2", -593.0}, {"K3", 2800.0}, {"T_i", 0.26}, {"T_f", 0.0}},
       "shell-paper Table I(b) [reference paper]; JH-2 B4C, Radioss /MAT/LAW79 [checked]"},
      {"b4c_adjusted",
       "boron carbide, Table I(c) adjusted (the paper's final set)",
       "b4c_polynomial",
       {{"rho0", 2.51}, {"K1", 233.0}, {"K2", -593.0}, {"K3", 2800.0}, {"T_i", 0.26}, {"T_f", 0.0}},
       "shell-paper Table I(c) [reference paper]; JH-2 B4C, Radioss /MAT/LAW79 [checked]"},
      {"ideal_gas_1.4",
       "diatomic ideal gas, gamma = 1.4, rho0 = 1",
       "ideal_gas",
       {{"rho0", 1.0}, {"gamma", 1.4}},
       "verification gas (Sod, Sedov)"},
      {"ideal_gas_5/3",
       "monatomic ideal gas, gamma = 5/3, rho0 = 1",
       "ideal_gas",
       {{"rho0", 1.0}, {"gamma", 5.0 / 3.0}},
       "verification gas (Noh)"},
  };
  return lib;
}

const LibrarySet* find_library_set(const std::string& name) {
  for (const auto& s : material_library())
    if (s.name == name) return &s;
  return nullptr;
}

// Elastic-perfectly-plastic values: Steinberg's G0 and Y0 (zero pressure, zero plastic strain;
// physics-notes section 10). Y0 is the initial yield; Steinberg's Y saturates at Ymax with work
// hardening, which von_mises does not model.
const std::vector<LibraryStrength>& strength_library() {
  static const std::vector<LibraryStrength> lib = {
      {"al_6061",
       "von_mises",
       {{"shear_modulus", 27.6}, {"yield_stress", 0.29}},
       "Steinberg G0, Y0 via Uintah SCG_Aluminum6061-T6.xml [checked]"},
      {"cu_ofhc",
       "von_mises",
       {{"shear_modulus", 47.7}, {"yield_stress", 0.12}},
       "Steinberg UCRL-MA-106439 G0, Y0 via Uintah SCG_CopperOFHC.xml [checked]"},
      {"lif",
       "von_mises",
       {{"shear_modulus", 49.0}, {"yield_stress", 0.36}},
       "Steinberg G0, Y0 via Uintah SCG_LithiumFluoride.xml [checked]"},
      // B4C: shell-paper Table I columns (a), (b), (c); G and the rest from the JH-2 base
      // (johnson_holmquist defaults; physics-notes 7.2). Damage by the explicit kinetic law (J10,
      // tau_f default): the paper's D "gradually changed from 0 to 1" (docs/strength.md sec. 4).
      {"b4c_hard",
       "johnson_holmquist",
       {{"sigma_i0", 6.7},
        {"sigma_imax", 14.3},
        {"P_i0", 2.3},
        {"sigma_f0", 5.0},
        {"sigma_fmax", 8.5},
        {"P_f0", 5.0},
        {"damage_law", 1.0}},
       "shell-paper Table I(a) [reference paper]; kinetic damage J10"},
      {"b4c_soft",
       "johnson_holmquist",
       {{"sigma_i0", 6.7},
        {"sigma_imax", 14.3},
        {"P_i0", 2.3},
        {"sigma_f0", 1.0},
        {"sigma_fmax", 2.0},
        {"P_f0", 2.0},
        {"damage_law", 1.0}},
       "shell-paper Table I(b) [reference paper]; kinetic damage J10"},
      {"b4c_adjusted",
       "johnson_holmquist",
       {{"sigma_i0", 10.0},
        {"sigma_imax", 14.3},
        {"P_i0", 6.0},
        {"sigma_f0", 1.0},
        {"sigma_fmax", 2.0},
        {"P_f0", 6.0},
        {"damage_law", 1.0}},
       "shell-paper Table I(c) [reference paper]; kinetic damage J10"},
  };
  return lib;
}

const LibraryStrength* find_library_strength(const std::string& set, const std::string& model) {
  for (const auto& s : strength_library())
    if (s.set == set && s.model == model) return &s;
  return nullptr;
}

}  // namespace csph
