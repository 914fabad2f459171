#pragma once
// REFERENCES: design.md section 2 ("one field table") and section 6 (snapshot layout).
//
// The field table: one row per per-particle quantity. It drives storage, snapshot output,
// checkpoints (every evolved and rate field), halo copies to ghosts (symmetry planes, periodic
// images, MPI neighbours) and migration. Adding a field is one row here (plus, for code that uses
// it by name, a handle below).
#include <array>
#include <cstdint>
#include <string_view>

#include "csph/core/vec3.hpp"

namespace csph {

enum class FieldType : std::uint8_t { f64, vec3, sym6, i64, i32 };

// evolved: state integrated in time (in checkpoints). rate: time derivatives the integrator reuses
// across a step boundary (in checkpoints). derived: recomputed from evolved state. scratch: lives
// within a step only. list: neighbour-list build state carried across steps (in checkpoints, so
// that a restart continues with the same list; optional when a checkpoint is read). carried:
// scratch that the next step reads before recomputing it (in checkpoints, so that a restart
// continues bitwise; optional when a checkpoint is read).
enum class Role : std::uint8_t { evolved, rate, derived, scratch, list, carried };

// Which particles carry the field: all of them, or only those whose material asks for it.
enum class Presence : std::uint8_t { always, on_demand };

// halo: the field is read at neighbour (possibly ghost) indices by the gradients or the pair loop,
// so ghosts carry it; only halo columns have ghost rows (store.hpp). id and specific_energy are
// not read there (the EOS runs on owned particles; ghosts copy pressure and sound speed).

// How a vec3 field maps onto a ghost under its rigid transform x' = R x + t (GhostTransform):
// plain v' = R v (velocities, gradients), point x' = R x + t (position), axial w' = det(R) R w
// (the spin, axial vector of skew grad v: a mirror flips it). Tensors map as R S R^T, scalars
// are copied.
enum class Mapping : std::uint8_t { plain, point, axial };

struct FieldSpec {
  std::string_view name;
  std::string_view unit;
  FieldType type;
  Role role;
  Presence presence;
  bool halo;    // copied to ghost particles before the pair loop
  bool output;  // written to snapshots
  Mapping map;  // how a ghost gets it from its source (vec3 fields)
  std::string_view description;
  constexpr bool is_position() const { return map == Mapping::point; }
};

namespace field_table_detail {
using enum FieldType;
using enum Role;
using enum Presence;
using enum Mapping;
// clang-format off
inline constexpr FieldSpec table[] = {
  // name                 unit      type  role     presence   halo   output map    description
  {"id",                  "1",      i64,  evolved, always,    false, true,  plain, "global particle id, unique for the run"},
  {"material",            "1",      i32,  evolved, always,    true,  true,  plain, "material index into /materials"},
  {"position",            "mm",     vec3, evolved, always,    true,  true,  point, "particle position"},
  {"velocity",            "km/s",   vec3, evolved, always,    true,  true,  plain, "velocity"},
  {"mass",                "mg",     f64,  evolved, always,    true,  true,  plain, "particle mass"},
  {"density",             "g/cm^3", f64,  evolved, always,    true,  true,  plain, "mass density"},
  {"specific_energy",     "MJ/kg",  f64,  evolved, always,    false, true,  plain, "specific internal energy"},
  {"pressure",            "GPa",    f64,  derived, always,    true,  true,  plain, "pressure (positive in compression)"},
  {"sound_speed",         "km/s",   f64,  derived, always,    true,  true,  plain, "Eulerian sound speed used by the contact solver"},
  {"hugoniot_slope",      "1",      f64,  derived, always,    true,  false, plain, "slope s of Us = c + s up used by the Dukowicz solver"},
  {"pressure_floor",      "GPa",    f64,  derived, always,    true,  false, plain, "lowest contact pressure the particle sustains (0: no tension; -T: tensile limit)"},
  {"smoothing_length",    "mm",     f64,  derived, always,    true,  true,  plain, "smoothing length h (kernel support 2h)"},
  {"temperature",         "K",      f64,  derived, on_demand, false, true,  plain, "temperature, where the EOS defines one"},
  {"deviatoric_stress",   "GPa",    sym6, evolved, on_demand, true,  true,  plain, "deviatoric stress S (xx yy zz xy yz zx), sigma = -p I + S"},
  {"equivalent_stress",   "GPa",    f64,  derived, on_demand, false, true,  plain, "von Mises equivalent stress sqrt(3/2 S:S)"},
  {"plastic_strain",      "1",      f64,  evolved, on_demand, false, true,  plain, "equivalent plastic strain"},
  {"damage",              "1",      f64,  evolved, on_demand, true,  true,  plain, "damage D in [0, 1]"},
  {"bulking_pressure",    "GPa",    f64,  evolved, on_demand, false, true,  plain, "JH-2 bulking pressure dP >= 0 (B4C, E61)"},
  {"tensile_failed",      "1",      i32,  evolved, on_demand, false, true,  plain, "1 once failed in tension (cavitation, spall): no tension after (E63)"},
  {"reaction_progress",   "1",      f64,  evolved, on_demand, true,  true,  plain, "explosive product mass fraction lambda in [0, 1]"},
  {"he_solid_volume",     "cm^3/g", f64,  evolved, on_demand, false, false, plain, "explosive: solid specific volume v_s of the last P-T equilibrium (warm start, eta of Eq. 5)"},
  {"he_gas_volume",       "cm^3/g", f64,  evolved, on_demand, false, false, plain, "explosive: product specific volume v_g of the last P-T equilibrium (warm start)"},
  {"lighting_time",       "us",     f64,  evolved, on_demand, false, true,  plain, "programmed burn: lighting time t_l, shortest path through the explosive from the detonators over D_CJ (E95); -1 where none"},
  {"reaction_time",       "us",     f64,  evolved, on_demand, false, true,  plain, "explosive: the time lambda first reached 1/2 (end of that step; the detonation's arrival for csph analyze); -1 before"},
  {"volume_reference",    "1",      f64,  evolved, on_demand, false, false, plain, "volume consistency (E113): the particle's kernel sum of volumes S the first time its support was full; 0 before"},
  {"smoothing_scale",     "1",      f64,  evolved, on_demand, true,  true,  plain, "adaptive smoothing length (E116): h = h_factor s (m/rho)^(1/3), s in [1, run.h_adapt_max]"},
  {"acceleration",        "km/s/us",vec3, rate,    always,    false, false, plain, "dv/dt from the pair loop"},
  {"density_rate",        "g/cm^3/us", f64, rate,  always,    false, false, plain, "drho/dt from the pair loop"},
  {"energy_rate",         "MJ/kg/us", f64, rate,   always,    false, false, plain, "de/dt from the pair loop"},
  {"deviatoric_stress_rate", "GPa/us", sym6, rate,  on_demand, false, false, plain, "Jaumann rate dS/dt of the deviatoric stress (strength models)"},
  {"support_measure",     "1",      f64,  scratch, on_demand, true,  false, plain, "volume consistency (E113): G = h |sum_j V_j grad_i W_ij|, the first moment of the kernel support; >= 0.3 at a free surface (kFreeSurface)"},
  {"moment_shape",        "1",      f64,  scratch, on_demand, false, false, plain, "adaptive smoothing (E115): lambda_min / lambda_max of the kernel moment M, from the gradients"},
  {"kernel_correction",   "1",      sym6, scratch, always,    true,  false, plain, "inverse kernel moment matrix M^-1 (kernel-gradient correction)"},
  {"pressure_gradient",   "GPa/mm", vec3, scratch, always,    true,  false, plain, "corrected SPH gradient of p (reconstruction)"},
  {"strain_rate",         "1/us",   sym6, carried, always,    true,  false, plain, "sym(grad v), corrected SPH gradient (reconstruction, strength); the strength models' predicted-state returns read the last evaluation's (E66, E100)"},
  {"spin",                "1/us",   vec3, scratch, on_demand, true,  false, axial, "axial vector of skew(grad v) (Jaumann rate; strength models only)"},
  {"signal_speed",        "km/s",   f64,  scratch, always,    false, false, plain, "largest pair signal speed, for the time-step vote"},
  {"velocity_half",       "km/s",   vec3, scratch, always,    false, false, plain, "v at the half step (integrator)"},
  {"density_half",        "g/cm^3", f64,  scratch, always,    false, false, plain, "rho at the half step (integrator)"},
  {"position_build",      "mm",     vec3, list,    always,    false, false, plain, "position at the last neighbour-list build"},
  {"smoothing_length_build", "mm",  f64,  list,    always,    false, false, plain, "h at the last neighbour-list build"},
  {"energy_half",         "MJ/kg",  f64,  scratch, always,    false, false, plain, "e at the half step (integrator)"},
  {"stress_half",         "GPa",    sym6, scratch, on_demand, false, false, plain, "S at the half step (integrator, strength models)"},
};
// clang-format on
}  // namespace field_table_detail

inline constexpr auto& kFieldTable = field_table_detail::table;
inline constexpr int kFieldCount = static_cast<int>(std::size(kFieldTable));

consteval int field_index(std::string_view name) {
  for (int k = 0; k < kFieldCount; ++k)
    if (kFieldTable[k].name == name) return k;
  throw "unknown field name";  // a compile error when evaluated in a constant expression
}

// Runtime lookup by name (deck, analysis); -1 if unknown.
int find_field(std::string_view name);

// Typed handles so that code reads store[F::density][i] with the element type checked at compile
// time.
template <class T>
struct FieldRef {
  int index;
};

template <class T>
consteval FieldType field_type_of();
template <>
consteval FieldType field_type_of<double>() {
  return FieldType::f64;
}
template <>
consteval FieldType field_type_of<Vec3>() {
  return FieldType::vec3;
}
template <>
consteval FieldType field_type_of<SymTensor3>() {
  return FieldType::sym6;
}
template <>
consteval FieldType field_type_of<std::int64_t>() {
  return FieldType::i64;
}
template <>
consteval FieldType field_type_of<std::int32_t>() {
  return FieldType::i32;
}

template <class T>
consteval FieldRef<T> field(std::string_view name) {
  const int k = field_index(name);
  if (kFieldTable[k].type != field_type_of<T>()) throw "field type mismatch";
  return FieldRef<T>{k};
}

namespace F {
inline constexpr auto id = field<std::int64_t>("id");
inline constexpr auto material = field<std::int32_t>("material");
inline constexpr auto position = field<Vec3>("position");
inline constexpr auto velocity = field<Vec3>("velocity");
inline constexpr auto mass = field<double>("mass");
inline constexpr auto density = field<double>("density");
inline constexpr auto specific_energy = field<double>("specific_energy");
inline constexpr auto pressure = field<double>("pressure");
inline constexpr auto sound_speed = field<double>("sound_speed");
inline constexpr auto hugoniot_slope = field<double>("hugoniot_slope");
inline constexpr auto pressure_floor = field<double>("pressure_floor");
inline constexpr auto smoothing_length = field<double>("smoothing_length");
inline constexpr auto temperature = field<double>("temperature");
inline constexpr auto deviatoric_stress = field<SymTensor3>("deviatoric_stress");
inline constexpr auto equivalent_stress = field<double>("equivalent_stress");
inline constexpr auto plastic_strain = field<double>("plastic_strain");
inline constexpr auto damage = field<double>("damage");
inline constexpr auto bulking_pressure = field<double>("bulking_pressure");
inline constexpr auto tensile_failed = field<std::int32_t>("tensile_failed");
inline constexpr auto reaction_progress = field<double>("reaction_progress");
inline constexpr auto he_solid_volume = field<double>("he_solid_volume");
inline constexpr auto he_gas_volume = field<double>("he_gas_volume");
inline constexpr auto lighting_time = field<double>("lighting_time");
inline constexpr auto reaction_time = field<double>("reaction_time");
inline constexpr auto volume_reference = field<double>("volume_reference");
inline constexpr auto smoothing_scale = field<double>("smoothing_scale");
inline constexpr auto acceleration = field<Vec3>("acceleration");
inline constexpr auto density_rate = field<double>("density_rate");
inline constexpr auto energy_rate = field<double>("energy_rate");
inline constexpr auto deviatoric_stress_rate = field<SymTensor3>("deviatoric_stress_rate");
inline constexpr auto support_measure = field<double>("support_measure");
inline constexpr auto moment_shape = field<double>("moment_shape");
inline constexpr auto kernel_correction = field<SymTensor3>("kernel_correction");
inline constexpr auto pressure_gradient = field<Vec3>("pressure_gradient");
inline constexpr auto strain_rate = field<SymTensor3>("strain_rate");
inline constexpr auto spin = field<Vec3>("spin");
inline constexpr auto signal_speed = field<double>("signal_speed");
inline constexpr auto velocity_half = field<Vec3>("velocity_half");
inline constexpr auto density_half = field<double>("density_half");
inline constexpr auto position_build = field<Vec3>("position_build");
inline constexpr auto smoothing_length_build = field<double>("smoothing_length_build");
inline constexpr auto energy_half = field<double>("energy_half");
inline constexpr auto stress_half = field<SymTensor3>("stress_half");
}  // namespace F

int components(FieldType t);  // doubles or integers per particle: 1, 3 or 6
std::size_t element_bytes(FieldType t);

}  // namespace csph
