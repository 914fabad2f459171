// The resolved deck (used_deck.toml): every key with its value, defaults filled in, material
// parameters fully resolved. parse_deck reads it back to the same configuration.
#include <fmt/format.h>

#include "csph/io/deck_internal.hpp"

namespace csph::deck {
namespace {

void kv(std::string& out, std::string_view key, const std::string& value,
        std::string_view comment = {}) {
  out += fmt::format("{} = {}", key, value);
  if (!comment.empty()) out += fmt::format("  # {}", comment);
  out += '\n';
}

std::string num(double v) {
  return toml_number(v);
}

std::string shape_text(const ShapeSpec& g) {
  using K = ShapeSpec::Kind;
  switch (g.kind) {
    case K::box:
      return fmt::format("{{ box = {{ lo = {}, hi = {} }} }}", toml_vec3(g.lo), toml_vec3(g.hi));
    case K::sphere:
      return fmt::format("{{ sphere = {{ center = {}, radius = {} }} }}", toml_vec3(g.center),
                         num(g.radius));
    case K::spherical_shell:
      return fmt::format("{{ spherical_shell = {{ center = {}, inner = {}, outer = {} }} }}",
                         toml_vec3(g.center), num(g.inner), num(g.outer));
    case K::cylinder:
      return fmt::format("{{ cylinder = {{ center = {}, radius = {}, axis = {}, length = {} }} }}",
                         toml_vec3(g.center), num(g.radius), toml_vec3(g.axis), num(g.length));
  }
  return {};
}

}  // namespace

std::string emit_resolved(const SimulationConfig& c) {
  std::string o;
  o += fmt::format("# Resolved deck from {} (defaults filled in). Units: mm, us, mg, km/s, GPa.\n",
                   toml_quote(c.deck_path));
  o += "\n[meta]\n";
  kv(o, "title", toml_quote(c.meta.title));
  kv(o, "reference", toml_quote(c.meta.reference));

  const RunSpec& r = c.run;
  o += "\n[run]\n";
  kv(o, "t_end", num(r.t_end), "us");
  kv(o, "cfl", num(r.cfl));
  kv(o, "kernel", toml_quote(r.kernel));
  kv(o, "riemann", toml_quote(r.riemann));
  kv(o, "reconstruction", toml_quote(r.reconstruction),
     "muscl: limited linear states at the contact");
  kv(o, "kernel_correction", r.kernel_correction ? "true" : "false",
     "pair gradients with (M_i^-1 + M_j^-1)/2");
  kv(o, "continuity", toml_quote(r.continuity),
     "riemann: u* (E30); mean: pair-mean velocity (E47); summation: sum m W (E80)");
  kv(o, "continuity_gradient", toml_quote(r.continuity_gradient),
     "pair: (M_i^-1 + M_j^-1)/2 (E37); own: each side's M^-1 in the continuity only (E37b)");
  kv(o, "volume_consistency", num(r.volume_consistency),
     "alpha of E113: continuity density relaxed to the particle arrangement, 0: off");
  kv(o, "h_factor", num(r.h_factor));
  kv(o, "h_adapt", toml_quote(r.h_adapt),
     "none | shape: h scaled by s, following the moment (E116)");
  kv(o, "h_adapt_band", fmt::format("[{}, {}]", num(r.adapt.grow_below), num(r.adapt.shrink_above)),
     "s grows below the first shape lambda_min/lambda_max (E115), shrinks above the second");
  kv(o, "h_adapt_max", num(r.adapt.max_scale), "largest s");
  kv(o, "h_adapt_rate", num(r.adapt.rate), "s changes by the factor 1 + rate per step");
  kv(o, "neighbor_skin", num(r.neighbor_skin), "fraction of h");
  kv(o, "dt_initial", num(r.dt_initial), "us, 0: from the CFL vote");
  kv(o, "dt_max", num(r.dt_max), "us");
  kv(o, "dt_min", num(r.dt_min), "us: a smaller step stops the run (E140)");
  kv(o, "dt_growth", num(r.dt_growth));
  kv(o, "density_change", num(r.density_change));
  kv(o, "max_steps", fmt::format("{}", r.max_steps), "0: no limit");
  kv(o, "threads", fmt::format("{}", r.threads), "0: OpenMP default");
  kv(o, "escape_radius", num(r.escape_radius), "mm, 0: off (E92)");
  kv(o, "escape_center", toml_vec3(r.escape_center), "mm");

  const OutputSpec& out = c.output;
  o += "\n[output]\n";
  std::string times;
  for (double t : out.snapshot_times) times += (times.empty() ? "" : ", ") + num(t);
  kv(o, "snapshot_times", "[" + times + "]", "us");
  kv(o, "snapshot_every", num(out.snapshot_every), "us, 0: off");
  kv(o, "checkpoint_every", num(out.checkpoint_every), "us, 0: off");
  kv(o, "checkpoint_every_minutes", num(out.checkpoint_every_minutes), "wall clock, 0: off");
  kv(o, "progress_every_seconds", num(out.progress_every_seconds));
  kv(o, "final_snapshot", out.final_snapshot ? "true" : "false");

  const par::DecompositionOptions& par = c.parallel;
  o += "\n[parallel]\n";
  kv(o, "decomposition", toml_quote(par.policy), "vd3: dynamic Voronoi (E120-E122); static: RCB");
  kv(o, "load", toml_quote(par.load), "time: measured compute seconds; count: particles");
  kv(o, "prebalance_iterations", fmt::format("{}", par.prebalance_iterations), "vd3, at start");
  kv(o, "balance_iterations", fmt::format("{}", par.balance_iterations), "vd3, per rebuild");
  kv(o, "xi", num(par.xi), "E121");
  kv(o, "i0", num(par.i0), "E121");
  kv(o, "sigma", num(par.sigma), "E122");

  for (const auto& m : c.materials) {
    o += fmt::format("\n[materials.{}]\n", m.def.name);
    if (!m.def.library.empty()) kv(o, "library", toml_quote(m.def.library));
    kv(o, "eos", toml_quote(m.def.eos));
    if (!m.def.strength.empty())
      kv(o, "strength", toml_quote(m.def.strength));
    else if (!library_default_strength(m.def.library).empty())
      kv(o, "strength", toml_quote("none"), "fluid: the set's strength model turned off");
    for (const auto& [k, v] : m.def.params.values()) kv(o, k, num(v));
    if (m.def.eos == "jwl_two_phase") {
      kv(o, "burn", toml_quote(m.burn));
      kv(o, "burn_width", num(m.burn_width), "spacings");
    }
  }

  for (const auto& b : c.bodies) {
    o += "\n[[bodies]]\n";
    kv(o, "material", toml_quote(b.material));
    kv(o, "shape", shape_text(b.shape), "mm");
    if (!b.clip.empty()) {
      std::string cl;
      for (const auto& q : b.clip)
        cl += fmt::format("{}{{ normal = {}, offset = {} }}", cl.empty() ? "" : ", ",
                          toml_vec3(q.normal), num(q.offset));
      kv(o, "clip", "[" + cl + "]", "keeps normal.x >= offset");
    }
    kv(o, "packing", toml_quote(b.packing));
    kv(o, "spacing", num(b.spacing), "mm");
    kv(o, "lattice", toml_quote(b.lattice));
    kv(o, "velocity", toml_vec3(b.velocity), "km/s");
    kv(o, "radial_velocity", num(b.radial_velocity), "km/s");
    kv(o, "radial_center", toml_vec3(b.radial_center), "mm");
    if (b.density) kv(o, "density", num(*b.density), "g/cm^3");
    if (b.pressure) kv(o, "pressure", num(*b.pressure), "GPa");
    if (b.specific_energy) kv(o, "specific_energy", num(*b.specific_energy), "MJ/kg");
  }

  for (const auto& b : c.boundaries) {
    o += "\n[[boundaries]]\n";
    if (b.kind == BoundarySpec::Kind::symmetry) {
      kv(o, "kind", toml_quote("symmetry"));
      kv(o, "normal", toml_vec3(b.normal));
      kv(o, "offset", num(b.offset), "mm");
      kv(o, "clip", b.clip ? "true" : "false", "cut every body at the plane");
    } else {
      kv(o, "kind", toml_quote("periodic"));
      kv(o, "axis", toml_quote(std::string(1, static_cast<char>('x' + b.axis))));
      kv(o, "lo", num(b.lo), "mm");
      kv(o, "hi", num(b.hi), "mm");
    }
  }

  {
    o += "\n[packing]\n";
    kv(o, "seed", fmt::format("{}", c.packing.seed));
    kv(o, "cache", c.packing.cache ? "true" : "false");
    kv(o, "cache_dir", toml_quote(c.packing.cache_dir),
       "\"\": $CSPH_CACHE_DIR or ~/.cache/csph/packings");
  }

  for (const auto& e : c.energy_sources) {
    o += "\n[[energy_sources]]\n";
    kv(o, "position", toml_vec3(e.position), "mm");
    kv(o, "radius", num(e.radius), "mm");
    kv(o, "energy", num(e.energy), "J = mg mm^2/us^2");
  }

  for (const auto& p : c.probes) {
    o += "\n[[probes]]\n";
    kv(o, "name", toml_quote(p.name));
    kv(o, "kind", toml_quote(p.kind));
    kv(o, "position", toml_vec3(p.position), "mm");
    std::string f;
    for (const auto& s : p.fields) f += (f.empty() ? "" : ", ") + toml_quote(s);
    kv(o, "fields", "[" + f + "]");
    kv(o, "every", num(p.every), "us, 0: every step");
    if (p.kind == "interface") {
      kv(o, "material", toml_quote(p.material));
      kv(o, "normal", toml_vec3(p.normal));
      kv(o, "radius", num(p.radius), "mm");
    }
  }
  emit_detonators(c, o);
  return o;
}

}  // namespace csph::deck
