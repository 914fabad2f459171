#pragma once
// Deck-level descriptions of what to fill with particles and the initial state.
#include <optional>
#include <string>
#include <vector>

#include "csph/core/vec3.hpp"

namespace csph {

struct ShapeSpec {
  enum class Kind { box, sphere, spherical_shell, cylinder };
  Kind kind = Kind::box;
  Vec3 lo{}, hi{};              // box
  Vec3 center{};                // sphere, spherical_shell, cylinder (centre of the axis segment)
  double radius = 0;            // sphere, cylinder
  double inner = 0, outer = 0;  // spherical_shell
  Vec3 axis{0, 0, 1};           // cylinder axis (unit)
  double length = 0;            // cylinder length
};

// A half-space that cuts a body: the body keeps normal.x >= offset.
struct ClipSpec {
  Vec3 normal{1, 0, 0};  // unit
  double offset = 0;
};

struct BodySpec {
  std::string material;  // name of a [materials.NAME] table
  ShapeSpec shape;
  std::vector<ClipSpec> clip;       // the body's own half-spaces (symmetry planes add theirs)
  std::string packing = "lattice";  // "lattice" | "relaxed" (setup/packing.hpp)
  std::string where;                // "FILE:LINE:COL" of the [[bodies]] table, for messages
  double spacing = 0;               // lattice spacing, mm
  std::string lattice = "cubic";    // "cubic" or "fcc"
  Vec3 velocity{};                  // uniform initial velocity, km/s
  double radial_velocity = 0;       // added v = radial_velocity * (x - center)/|x - center| (Noh)
  Vec3 radial_center{};
  std::optional<double> density;          // default: the material's rho0
  std::optional<double> pressure;         // initial pressure (sets e through the EOS)
  std::optional<double> specific_energy;  // or initial specific energy directly (default 0)
};

// [packing]: the relaxation of the bodies with packing = "relaxed" (setup/packing.hpp).
struct PackingSpec {
  long seed = 1;          // jitter of the start points
  std::string cache_dir;  // "" = $CSPH_CACHE_DIR, else ~/.cache/csph/packings
  bool cache = true;      // false: neither read nor write the cache
};

// Energy deposited at t = 0 into the particles within `radius` of `position`, kernel-weighted
// (Sedov). Energy in mg mm^2/us^2 = J.
struct EnergySourceSpec {
  Vec3 position{};
  double radius = 0;
  double energy = 0;
  std::string where;  // "FILE:LINE:COL: energy_sources.N" of its table, for messages
};

}  // namespace csph
