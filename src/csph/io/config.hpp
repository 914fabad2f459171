#pragma once
// The resolved deck (design.md section 5). Parsed strictly by io/deck.cpp; every field here has
// a deck key documented in docs/deck.md.
#include <string>
#include <vector>

#include "csph/materials/material.hpp"
#include "csph/parallel/decomposition.hpp"
#include "csph/physics/adaptive_h.hpp"
#include "csph/physics/boundary.hpp"
#include "csph/setup/body.hpp"

namespace csph {

struct MetaSpec {
  std::string title;
  std::string reference;
};

struct RunSpec {
  double t_end = 0;                      // us (required)
  double cfl = 0.3;                      // Courant number of the time-step vote
  std::string kernel = "wendland_c2";    // "wendland_c2" | "cubic_spline"
  std::string riemann = "dukowicz";      // "dukowicz" | "acoustic"
  std::string reconstruction = "muscl";  // "muscl" | "none" (first order)
  bool kernel_correction = true;         // kernel-gradient correction of the pair terms (E37)
  std::string continuity = "riemann";    // "riemann" (u*, E30) | "mean" (E47) | "summation" (E80)
  double volume_consistency = 0;         // alpha of E113 (rho to the arrangement), 0: off
  double h_factor = 1.2;                 // h = h_factor * (m/rho)^(1/3)
  double neighbor_skin = 0.1;            // Verlet skin, fraction of h
  double dt_initial = 0;                 // 0: from the CFL vote
  double dt_max = 1e30;                  // us
  double dt_min = 0;                     // us: a vote below it stops the run (E140)
  double dt_growth = 1.25;               // dt_new <= dt_growth * dt_old
  double density_change = 0.05;          // |drho/rho| per step <= this
  long max_steps = 0;                    // 0: no limit
  int threads = 0;                       // 0: OpenMP default
  double escape_radius = 0;              // mm: particles beyond it are removed (E92), 0: off
  Vec3 escape_center{};                  // mm: centre of the escape sphere
  // The continuity's pair direction: "pair" (M_i^-1 + M_j^-1)/2 (E37) | "own" M_i^-1 (E37b).
  std::string continuity_gradient = "pair";
  // "none" | "shape": h_i scaled by s_i, which follows the shape of the kernel moment (E115-E116);
  // h_adapt_band, h_adapt_max and h_adapt_rate in `adapt`.
  std::string h_adapt = "none";
  AdaptiveH adapt;
};

struct OutputSpec {
  std::vector<double> snapshot_times;    // us
  double snapshot_every = 0;             // us, 0: off
  double checkpoint_every = 0;           // us of simulated time, 0: off
  double checkpoint_every_minutes = 15;  // wall-clock minutes, 0: off
  double progress_every_seconds = 2;     // live progress line interval
  bool final_snapshot = true;            // snapshot at t_end
};

struct ProbeSpec {
  std::string name;             // column prefix in probes.csv (default probe<N>)
  std::string kind = "tracer";  // "tracer": follows the particle nearest to position at t = 0
                                // "interface": averages the first layer of `material` at the
                                // plane through position with normal `normal` (VISAR-like)
  Vec3 position{};
  std::vector<std::string> fields = {"velocity", "pressure"};
  double every = 0;       // us between samples, 0: every step
  std::string material;   // interface: the window material
  Vec3 normal{1, 0, 0};   // interface: unit normal pointing into the window material
  double radius = 1e300;  // interface: lateral radius of the averaged patch, mm
  std::string where;      // "FILE:LINE:COL: probes.N" of its table, for messages
};

// [[detonators]]: at `time` the explosive particles within `radius` of `position` (the nearest
// one if none is that close: a point detonator) become products, lambda = 1 (docs/deck.md).
struct DetonatorSpec {
  Vec3 position{};    // mm, inside an explosive body
  double radius = 0;  // mm
  double time = 0;    // us, >= 0
  // It lights at least the explosive within min_radius_spacings local spacings (E98), so that the
  // lit products drive a self-sustaining detonation at any spacing; 0: exactly `radius`.
  double min_radius_spacings = 3.0;
  // An ignition-and-growth explosive within booster_radius (path length through the explosive)
  // burns as programmed burn from this detonator (E98), so that a CJ detonation leaves that
  // sphere at any spacing; 0: none.
  double booster_radius = 2.0;  // mm
  std::string where;            // "FILE:LINE:COL" of its table, for messages
};

// [model]: deck-wide shorthands, expanded while reading (the resolved deck has the expanded
// bodies and boundaries, not this table): the spacing of bodies that give none, and symmetry
// planes through the origin named by axis ("x": the plane x = 0, keeping x >= 0).
struct ModelSpec {
  double spacing = 0;                 // mm, 0: every body gives its own
  std::vector<std::string> symmetry;  // subset of "x", "y", "z"
};

struct MaterialSpec {
  MaterialDef def;
  // Explosives (eos jwl_two_phase): "ignition_growth" (Eq. 5 alone) or "programmed" (lambda =
  // max(programmed fraction from the lighting time, Eq. 5); docs/explosive.md, E95-E97).
  std::string burn = "ignition_growth";
  double burn_width = 2.0;  // spacings of front travel over which the programmed fraction rises
  // deck context for messages
  std::string where;
};

struct SimulationConfig {
  std::string deck_path;
  MetaSpec meta;
  ModelSpec model;
  RunSpec run;
  OutputSpec output;
  par::DecompositionOptions parallel;   // [parallel] (docs/parallel.md)
  std::vector<MaterialSpec> materials;  // index = material id
  std::vector<BodySpec> bodies;
  std::vector<BoundarySpec> boundaries;
  std::vector<EnergySourceSpec> energy_sources;
  std::vector<ProbeSpec> probes;
  std::vector<DetonatorSpec> detonators;
  PackingSpec packing;
  std::string resolved_toml;  // the resolved deck, defaults filled (used_deck.toml)

  int material_id(const std::string& name) const;
};

}  // namespace csph
