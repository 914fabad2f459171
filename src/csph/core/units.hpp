#pragma once
// Internal unit system (design.md section 1): mm, us, mg. Derived: km/s, g/cm^3, GPa, MJ/kg, K.
// The constants convert SI input to internal units: value_internal = value_SI * factor.
namespace csph::units {

inline constexpr double m_per_s = 1e-3;     // 1 m/s = 1e-3 km/s (mm/us)
inline constexpr double kg_per_m3 = 1e-3;   // 1 kg/m^3 = 1e-3 g/cm^3 (mg/mm^3)
inline constexpr double pascal = 1e-9;      // 1 Pa = 1e-9 GPa
inline constexpr double J_per_kg = 1e-6;    // 1 J/kg = 1e-6 MJ/kg (mm^2/us^2)
inline constexpr double J_per_gK = 1e-3;    // 1 J/(g K) = 1e-3 MJ/(kg K)
inline constexpr double per_second = 1e-6;  // 1 1/s = 1e-6 1/us

}  // namespace csph::units
