// The deck's [materials.NAME] tables and its arrays of tables: [[bodies]], [[boundaries]],
// [[energy_sources]], [[probes]].
#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>

#include "csph/core/require.hpp"
#include "csph/io/deck_internal.hpp"
#include "csph/materials/eos.hpp"
#include "csph/materials/library.hpp"
#include "csph/materials/strength.hpp"
#include "csph/particles/fields.hpp"
#include "csph/setup/estimate.hpp"

namespace csph::deck {
namespace {

std::vector<std::string> keys_of(const toml::table& t) {
  std::vector<std::string> k;
  for (auto&& [key, v] : t) k.push_back(std::string(key.str()));
  return k;
}

// File order (line, column); nodes without a file position (from --set) last, by name.
std::uint64_t rank(const toml::source_region& r) {
  if (r.begin.line == 0 || (r.path && r.path->starts_with("--set "))) return UINT64_MAX;
  return (static_cast<std::uint64_t>(r.begin.line) << 32) | r.begin.column;
}

// A nonzero vector scaled to unit length (left as is when already unit to rounding, so that the
// resolved deck reads back bit for bit).
Vec3 unit_vector(const Table& t, std::string_view key, Vec3 v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0)) t.fail_at(key, "must be a nonzero vector");
  const double n = norm(v);
  if (std::isfinite(n) && std::abs(n - 1.0) <= 1e-14) return v;
  // Divided, not multiplied by 1/m: 1/m overflows to inf for a denormal m (1e-320 gave NaN).
  const Vec3 w{v.x / m, v.y / m, v.z / m};
  return (1.0 / norm(w)) * w;
}

MaterialSpec read_material(const std::string& file, const std::string& name,
                           const toml::node& node) {
  const std::string path = "materials." + name;
  const toml::table* tp = node.as_table();
  if (!tp)
    fail(file, node.source(), path, "expected a table [materials.NAME], got " + type_name(node));
  const Table pre(file, *tp, path, keys_of(*tp));
  const auto lib = pre.maybe_string("library");
  const auto eos = pre.maybe_string("eos");
  const LibrarySet* set = nullptr;
  if (lib) {
    set = find_library_set(*lib);
    if (!set) {
      std::vector<std::string> names;
      for (const auto& s : material_library()) names.push_back(s.name);
      pre.fail_at("library",
                  fmt::format("unknown library set '{}'{}", *lib, did_you_mean(*lib, names)));
    }
  }
  if (eos && !find_eos(*eos)) {
    std::vector<std::string> names;
    for (const auto& e : eos_registry()) names.push_back(e.name);
    pre.fail_at("eos", fmt::format("unknown eos '{}'{}", *eos, did_you_mean(*eos, names)));
  }
  if (!lib && !eos) pre.fail_here("give 'library' (a library set) or 'eos' (a model name)");
  if (set && eos && *eos != set->eos)
    pre.fail_at("eos", fmt::format("eos '{}' does not match library set '{}' (eos '{}')", *eos,
                                   *lib, set->eos));
  const std::string model = eos ? *eos : set->eos;
  // No `strength` key: the library set's own strength model, if it has one (the Table I B4C sets
  // carry johnson_holmquist); strength = "none" makes any material a fluid.
  std::optional<std::string> strength = pre.maybe_string("strength");
  if (strength && *strength != "none" && !find_strength(*strength)) {
    std::vector<std::string> names = {"none"};
    for (const auto& e : strength_registry()) names.push_back(e.name);
    pre.fail_at("strength", fmt::format("unknown strength model '{}'{}", *strength,
                                        did_you_mean(*strength, names)));
  }
  if (strength && *strength == "none")
    strength.reset();
  else if (!strength && lib && !library_default_strength(*lib).empty())
    strength = library_default_strength(*lib);
  const auto specs = material_param_specs(model, strength.value_or(""));
  std::vector<std::string> allowed = {"library", "eos", "strength"};
  for (const auto& s : specs) allowed.push_back(s.name);
  const bool explosive = model == "jwl_two_phase";  // the burn keys (docs/explosive.md)
  if (explosive) allowed.insert(allowed.end(), {"burn", "burn_width"});
  const Table t(file, *tp, path, allowed,
                strength
                    ? fmt::format("not a parameter of eos '{}' or strength '{}'", model, *strength)
                    : fmt::format("not a parameter of eos '{}' (no strength model)", model));

  std::vector<std::pair<std::string, double>> overrides;
  for (const auto& s : specs) {
    const auto v = t.maybe_number(s.name, kAny);
    if (!v) continue;
    const std::string why = check_param(s, *v);
    if (!why.empty())
      t.fail_at(s.name, fmt::format("{}, got {} ({}, {})", why, *v, s.description, s.unit));
    overrides.emplace_back(s.name, *v);
  }
  MaterialSpec m;
  if (explosive) {
    m.burn = t.choice("burn", m.burn, {"ignition_growth", "programmed"});
    m.burn_width = t.number("burn_width", m.burn_width, Range{0.0, 50.0, true, false});
  }
  const auto line = tp->source().begin.line;
  m.where = line > 0 && rank(tp->source()) != UINT64_MAX
                ? fmt::format("{}:{} [materials.{}]", file, line, name)
                : fmt::format("{} [materials.{}]", file, name);
  try {
    m.def = resolve_material(name, lib.value_or(""), eos.value_or(""), overrides, m.where,
                             strength.value_or(""));
  } catch (const InputError& e) {
    std::string msg = e.what();
    if (msg.starts_with(m.where + ": ")) msg = msg.substr(m.where.size() + 2);
    t.fail_here(msg);
  }
  return m;
}

}  // namespace

void read_materials(const Table& root, SimulationConfig& c) {
  const toml::node* n = root.get("materials");
  if (!n) root.fail_missing("materials", "table (at least one [materials.NAME])");
  const toml::table* mt = n->as_table();
  if (!mt) root.fail_at("materials", "expected a table of [materials.NAME], got " + type_name(*n));
  if (mt->empty()) root.fail_at("materials", "at least one [materials.NAME] table is required");
  std::vector<std::pair<std::string, const toml::node*>> list;
  for (auto&& [k, v] : *mt) {
    const std::string name(k.str());
    if (!is_bare_key(name))
      fail(root.file(), k.source().begin.line ? k.source() : v.source(), "materials." + name,
           "a material name must be a bare key ([A-Za-z0-9_-])");
    list.emplace_back(name, &v);
  }
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
    return rank(a.second->source()) < rank(b.second->source());
  });
  for (const auto& [name, node] : list)
    c.materials.push_back(read_material(root.file(), name, *node));
}

void read_bodies(const Table& root, SimulationConfig& c) {
  if (!root.has("bodies")) root.fail_missing("bodies", "array of tables (at least one [[bodies]])");
  const auto list = root.tables("bodies");
  if (list.empty()) root.fail_at("bodies", "at least one [[bodies]] table is required");
  std::vector<std::string> materials;
  for (const auto& m : c.materials) materials.push_back(m.def.name);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Table b(root.file(), *list[i], fmt::format("bodies.{}", i),
                  {"material", "shape", "clip", "packing", "spacing", "lattice", "velocity",
                   "radial_velocity", "radial_center", "density", "pressure", "specific_energy"});
    BodySpec s;
    s.where = location(root.file(), list[i]->source());
    const auto mat = b.maybe_string("material");
    if (!mat) b.fail_missing("material", "string");
    if (c.material_id(*mat) < 0)
      b.fail_at("material", fmt::format("unknown material '{}' (no [materials.{}] table){}", *mat,
                                        *mat, did_you_mean(*mat, materials)));
    s.material = *mat;

    const std::vector<std::string> kinds = {"box", "sphere", "spherical_shell", "cylinder"};
    const Table sh = b.table("shape", kinds);
    if (sh.raw().size() != 1)
      sh.fail_here(fmt::format(
          "give exactly one of box, sphere, spherical_shell, cylinder (got {})", sh.raw().size()));
    ShapeSpec& g = s.shape;
    if (sh.has("box")) {
      const Table k = sh.table("box", {"lo", "hi"});
      g.kind = ShapeSpec::Kind::box;
      g.lo = k.vec3("lo");
      g.hi = k.vec3("hi");
      for (int d = 0; d < 3; ++d)
        if (!(g.lo[d] < g.hi[d]))
          k.fail_at("hi", fmt::format("must exceed lo in every component (lo = {}, hi = {})",
                                      toml_vec3(g.lo), toml_vec3(g.hi)));
    } else if (sh.has("sphere")) {
      const Table k = sh.table("sphere", {"center", "radius"});
      g.kind = ShapeSpec::Kind::sphere;
      g.center = k.vec3("center");
      g.radius = k.number("radius", kPositive);
    } else if (sh.has("spherical_shell")) {
      const Table k = sh.table("spherical_shell", {"center", "inner", "outer"});
      g.kind = ShapeSpec::Kind::spherical_shell;
      g.center = k.vec3("center");
      g.inner = k.number("inner", kNonNegative);
      g.outer = k.number("outer", kPositive);
      if (!(g.outer > g.inner))
        k.fail_at("outer", fmt::format("must be > inner = {}, got {}", g.inner, g.outer));
    } else {
      const Table k = sh.table("cylinder", {"center", "radius", "axis", "length"});
      g.kind = ShapeSpec::Kind::cylinder;
      g.center = k.vec3("center");
      g.radius = k.number("radius", kPositive);
      g.axis = unit_vector(k, "axis", k.vec3("axis", g.axis));
      g.length = k.number("length", kPositive);
    }
    const auto clips = b.tables("clip");
    for (std::size_t k = 0; k < clips.size(); ++k) {
      const Table q(root.file(), *clips[k], fmt::format("bodies.{}.clip.{}", i, k),
                    {"normal", "offset"});
      ClipSpec cs;
      cs.normal = unit_vector(q, "normal", q.vec3("normal"));
      cs.offset = q.number("offset", 0.0, kAny);
      s.clip.push_back(cs);
    }
    s.packing = b.choice("packing", s.packing, {"lattice", "relaxed"});
    if (c.model.spacing > 0 && !b.has("spacing"))
      s.spacing = c.model.spacing;  // [model] spacing: one key sets the resolution
    else if (!b.has("spacing"))
      b.fail_missing("spacing", "number (mm; or a deck-wide [model] spacing)");
    else
      s.spacing = b.number("spacing", kPositive);
    s.lattice = b.choice("lattice", s.lattice, {"cubic", "fcc"});
    s.velocity = b.vec3("velocity", s.velocity);
    s.radial_velocity = b.number("radial_velocity", 0.0, kAny);
    s.radial_center = b.vec3("radial_center", s.radial_center);
    s.density = b.maybe_number("density", kPositive);
    s.pressure = b.maybe_number("pressure", kAny);
    s.specific_energy = b.maybe_number("specific_energy", kNonNegative);
    if (s.pressure && s.specific_energy)
      b.fail_at("specific_energy", "give pressure or specific_energy, not both");
    c.bodies.push_back(s);
  }
}

void read_boundaries(const Table& root, SimulationConfig& c) {
  // [model] symmetry: coordinate planes through the origin, before the deck's own boundaries.
  for (const auto& a : c.model.symmetry) {
    BoundarySpec s;
    s.kind = BoundarySpec::Kind::symmetry;
    s.normal = Vec3{};
    s.normal[a[0] - 'x'] = 1.0;
    s.name = fmt::format("model.symmetry '{}'", a);
    c.boundaries.push_back(s);
  }
  const auto list = root.tables("boundaries");
  std::vector<int> periodic_at(3, -1);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = fmt::format("boundaries.{}", i);
    const Table pre(root.file(), *list[i], path, keys_of(*list[i]));
    const std::string kind = pre.choice("kind", std::nullopt, {"symmetry", "periodic"});
    BoundarySpec s;
    s.where = location(root.file(), list[i]->source());
    s.name = path;
    if (kind == "symmetry") {
      const Table b(root.file(), *list[i], path, {"kind", "normal", "offset", "clip"});
      s.kind = BoundarySpec::Kind::symmetry;
      s.normal = unit_vector(b, "normal", b.vec3("normal"));
      s.offset = b.number("offset", 0.0, kAny);
      s.clip = b.boolean("clip", s.clip);
      // The same plane twice would mirror the first plane's images back onto their sources.
      for (const BoundarySpec& q : c.boundaries)
        if (q.kind == BoundarySpec::Kind::symmetry && norm(q.normal - s.normal) < 1e-12 &&
            std::abs(q.offset - s.offset) <= 1e-12 * (1.0 + std::abs(s.offset)))
          b.fail_at("normal",
                    fmt::format("the same symmetry plane as {} (normal = {}, offset = {})", q.name,
                                toml_vec3(q.normal), q.offset));
    } else {
      const Table b(root.file(), *list[i], path, {"kind", "axis", "lo", "hi"});
      s.kind = BoundarySpec::Kind::periodic;
      const std::string axis = b.choice("axis", std::nullopt, {"x", "y", "z"});
      s.axis = axis[0] - 'x';
      s.lo = b.number("lo", kAny);
      s.hi = b.number("hi", kAny);
      if (!(s.hi > s.lo)) b.fail_at("hi", fmt::format("must be > lo = {}, got {}", s.lo, s.hi));
      if (periodic_at[s.axis] >= 0)
        b.fail_at("axis", fmt::format("a periodic pair along {} is already given (boundaries.{})",
                                      axis, periodic_at[s.axis]));
      periodic_at[s.axis] = static_cast<int>(i);
      // A body reaching outside the periodic box would be wrapped onto its own image.
      const double tol = 1e-9 * (s.hi - s.lo);
      for (std::size_t j = 0; j < c.bodies.size(); ++j) {
        const auto [a, z] = shape_extent(c.bodies[j].shape, s.axis);
        if (a < s.lo - tol || z > s.hi + tol)
          b.fail_at(a < s.lo - tol ? "lo" : "hi",
                    fmt::format("bodies.{} (material '{}') spans [{}, {}] along {}, outside the "
                                "periodic box [{}, {}]",
                                j, c.bodies[j].material, a, z, axis, s.lo, s.hi));
      }
    }
    c.boundaries.push_back(s);
  }
}

void read_packing(const Table& root, SimulationConfig& c) {
  if (!root.has("packing")) return;
  const Table t = root.table("packing", {"seed", "cache", "cache_dir"});
  PackingSpec& p = c.packing;
  p.seed = t.integer("seed", p.seed, 0, LONG_MAX);
  p.cache = t.boolean("cache", p.cache);
  p.cache_dir = t.string("cache_dir", p.cache_dir);
}

void read_energy_sources(const Table& root, SimulationConfig& c) {
  const auto list = root.tables("energy_sources");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Table b(root.file(), *list[i], fmt::format("energy_sources.{}", i),
                  {"position", "radius", "energy"});
    EnergySourceSpec s;
    s.where = fmt::format("{}: energy_sources.{}", location(root.file(), list[i]->source()), i);
    s.position = b.vec3("position");
    s.radius = b.number("radius", kPositive);
    s.energy = b.number("energy", kPositive);
    c.energy_sources.push_back(s);
  }
}

void read_probes(const Table& root, SimulationConfig& c) {
  const auto list = root.tables("probes");
  std::vector<std::string> outputs;
  for (const auto& f : kFieldTable)
    if (f.output) outputs.emplace_back(f.name);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Table pre(root.file(), *list[i], fmt::format("probes.{}", i), keys_of(*list[i]));
    const std::string kind = pre.choice("kind", std::string("tracer"), {"tracer", "interface"});
    std::vector<std::string> keys = {"name", "kind", "position", "fields", "every"};
    if (kind == "interface") keys.insert(keys.end(), {"material", "normal", "radius"});
    const Table b(root.file(), *list[i], fmt::format("probes.{}", i), keys);
    ProbeSpec s;
    s.where = fmt::format("{}: probes.{}", location(root.file(), list[i]->source()), i);
    s.name = b.string("name", fmt::format("probe{}", i));
    if (!is_bare_key(s.name)) b.fail_at("name", "must be a non-empty name of [A-Za-z0-9_-]");
    for (std::size_t j = 0; j < i; ++j)
      if (c.probes[j].name == s.name) {
        if (b.has("name")) b.fail_at("name", fmt::format("probe name '{}' is used twice", s.name));
        b.fail_here(fmt::format("the default name '{}' is taken: give a name", s.name));
      }
    s.kind = kind;
    s.position = b.vec3("position");
    if (kind == "interface") {
      const auto mat = b.maybe_string("material");
      if (!mat) b.fail_missing("material", "string (the window material of the interface)");
      std::vector<std::string> names;
      for (const auto& m : c.materials) names.push_back(m.def.name);
      if (c.material_id(*mat) < 0)
        b.fail_at("material",
                  fmt::format("unknown material '{}'{}", *mat, did_you_mean(*mat, names)));
      s.material = *mat;
      s.normal = unit_vector(b, "normal", b.vec3("normal", s.normal));
      s.radius = b.number("radius", s.radius, kPositive);
    }
    if (auto f = b.strings("fields")) s.fields = *f;
    if (s.fields.empty()) b.fail_at("fields", "give at least one field");
    for (std::size_t j = 0; j < s.fields.size(); ++j) {
      const std::string& f = s.fields[j];
      const int k = find_field(f);
      if (k < 0 || !kFieldTable[k].output)
        b.fail_at("fields",
                  fmt::format("'{}' is not an output field{}", f, did_you_mean(f, outputs)));
      if (kFieldTable[k].presence == Presence::on_demand) {  // carried by some material?
        bool carried = false;
        for (const auto& m : c.materials) {
          const auto req = Material(m.def).required_fields();
          carried = carried || std::find(req.begin(), req.end(), k) != req.end();
        }
        if (!carried)
          b.fail_at("fields", fmt::format("'{}' is not carried by any material of this deck (it "
                                          "needs a model that provides it, e.g. a strength model)",
                                          f));
      }
      if (std::find(s.fields.begin(), s.fields.begin() + static_cast<std::ptrdiff_t>(j), f) !=
          s.fields.begin() + static_cast<std::ptrdiff_t>(j))
        b.fail_at("fields", fmt::format("field '{}' is listed twice", f));
    }
    s.every = b.number("every", s.every, kNonNegative);
    c.probes.push_back(s);
  }
}

}  // namespace csph::deck
