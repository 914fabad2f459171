// The strict deck parser (io/deck.hpp, docs/deck.md): round trip of the resolved deck, located
// error messages for each kind of bad input, --set, and a seeded mutation fuzz test.
//
// Seed corpus: tests/unit/deck_corpus/*.toml, kept as files for external fuzzers and embedded
// here through deck_corpus/corpus.inc (CMake gives tests no path to the source tree). After
// editing a .toml, regenerate corpus.inc with
//   for f in full shell sedov sod; do echo "{\"$f.toml\", R\"deck($(cat $f.toml)"; echo
//   ")deck\"},"; done
// (plus its header comment); DeckCorpus.FilesMatchEmbedded fails while they differ.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "csph/core/require.hpp"
#include "csph/io/deck.hpp"
#include "deck_testing.hpp"

namespace csph {
namespace {

struct Seed {
  const char* name;
  std::string_view text;
};
const Seed kCorpus[] = {
#include "deck_corpus/corpus.inc"
};

// Lines: 1 [run], 2 t_end, 3 cfl, 5 [materials.lead], 6 library, 8 [[bodies]], 9 material,
// 10 shape, 11 spacing.
constexpr std::string_view kBase = R"([run]
t_end = 1.0
cfl = 0.3

[materials.lead]
library = "pb_shell_paper"

[[bodies]]
material = "lead"
shape = { box = { lo = [0, 0, 0], hi = [1, 1, 1] } }
spacing = 0.1
)";

using decktest::with;

std::string error_of(std::string_view text, const std::vector<std::string>& sets = {}) {
  const std::string e = decktest::deck_error(text, sets);
  return e.empty() ? "(no error)" : e;
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

void expect_error(std::string_view text, const std::vector<std::string>& parts,
                  const std::vector<std::string>& sets = {}) {
  const std::string msg = error_of(text, sets);
  for (const auto& p : parts) EXPECT_HAS(msg, p);
}

// Every field of a configuration as tuples, for a field-by-field comparison (deck_path and the
// materials' `where` name the source and may differ).
auto v3(const Vec3& v) {
  return std::make_tuple(v.x, v.y, v.z);
}
auto tie_of(const RunSpec& r) {
  return std::make_tuple(r.t_end, r.cfl, r.kernel, r.riemann, r.h_factor, r.neighbor_skin,
                         r.dt_initial, r.dt_max, r.dt_min, r.dt_growth, r.density_change,
                         r.max_steps, r.threads, r.volume_consistency, r.continuity_gradient,
                         r.h_adapt, r.adapt.grow_below, r.adapt.shrink_above, r.adapt.max_scale,
                         r.adapt.rate);
}
auto tie_of(const OutputSpec& o) {
  return std::make_tuple(o.snapshot_times, o.snapshot_every, o.checkpoint_every,
                         o.checkpoint_every_minutes, o.progress_every_seconds, o.final_snapshot);
}
auto tie_of(const MaterialSpec& m) {
  return std::make_tuple(m.def.name, m.def.library, m.def.eos, m.def.source, m.def.params.values());
}
auto tie_of(const BodySpec& b) {
  const ShapeSpec& g = b.shape;
  return std::make_tuple(b.material, static_cast<int>(g.kind), v3(g.lo), v3(g.hi), v3(g.center),
                         g.radius, g.inner, g.outer, v3(g.axis), g.length, b.spacing, b.lattice,
                         v3(b.velocity), b.radial_velocity, v3(b.radial_center), b.density,
                         b.pressure, b.specific_energy);
}
auto tie_of(const BoundarySpec& b) {
  return std::make_tuple(static_cast<int>(b.kind), v3(b.normal), b.offset, b.axis, b.lo, b.hi);
}
auto tie_of(const EnergySourceSpec& e) {
  return std::make_tuple(v3(e.position), e.radius, e.energy);
}
auto tie_of(const ProbeSpec& p) {
  return std::make_tuple(p.name, p.kind, v3(p.position), p.fields, p.every);
}
template <class T>
void expect_same_list(const std::vector<T>& a, const std::vector<T>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(tie_of(a[k]), tie_of(b[k])) << "item " << k;
}

void expect_same(const SimulationConfig& a, const SimulationConfig& b) {
  EXPECT_EQ(std::tie(a.meta.title, a.meta.reference), std::tie(b.meta.title, b.meta.reference));
  EXPECT_EQ(tie_of(a.run), tie_of(b.run));
  EXPECT_EQ(tie_of(a.output), tie_of(b.output));
  expect_same_list(a.materials, b.materials);
  expect_same_list(a.bodies, b.bodies);
  expect_same_list(a.boundaries, b.boundaries);
  expect_same_list(a.energy_sources, b.energy_sources);
  expect_same_list(a.probes, b.probes);
  EXPECT_EQ(a.resolved_toml, b.resolved_toml);
}

TEST(Deck, FullDeckIsReadAndRoundTrips) {
  const SimulationConfig c = parse_deck(kCorpus[0].text, "full.toml");
  EXPECT_EQ(c.deck_path, "full.toml");
  EXPECT_EQ(c.meta.title, "Corpus: every section");
  EXPECT_EQ(c.run.t_end, 2.5);
  EXPECT_EQ(c.run.kernel, "cubic_spline");
  EXPECT_EQ(c.run.max_steps, 100000);
  EXPECT_EQ(c.run.threads, 4);
  EXPECT_EQ(c.output.snapshot_times, (std::vector<double>{0.5, 1.0, 2.0}));  // sorted
  EXPECT_FALSE(c.output.final_snapshot);
  ASSERT_EQ(c.materials.size(), 3u);  // file order
  EXPECT_EQ(c.material_id("lead"), 0);
  EXPECT_EQ(c.material_id("gas"), 1);
  EXPECT_EQ(c.material_id("cu"), 2);
  EXPECT_EQ(c.material_id("steel"), -1);
  const MaterialDef& pb = c.materials[0].def;
  EXPECT_EQ(pb.eos, "mie_gruneisen");
  EXPECT_EQ(pb.params.get("rho0"), 11.35);
  EXPECT_EQ(pb.params.get("gruneisen_q"), 1.0);  // override
  EXPECT_TRUE(pb.params.has("c_floor"));         // default filled
  EXPECT_EQ(c.materials[0].where, "full.toml:28 [materials.lead]");
  EXPECT_EQ(c.materials[1].def.params.get("rho0"), 0.001);
  ASSERT_EQ(c.bodies.size(), 4u);
  EXPECT_EQ(c.bodies[0].lattice, "fcc");
  EXPECT_EQ(c.bodies[0].shape.hi.z, 3.0);
  EXPECT_EQ(c.bodies[0].density, 11.4);
  EXPECT_EQ(c.bodies[1].shape.kind, ShapeSpec::Kind::sphere);
  EXPECT_EQ(c.bodies[1].pressure, 1e-4);
  EXPECT_FALSE(c.bodies[1].specific_energy);
  EXPECT_EQ(c.bodies[2].shape.kind, ShapeSpec::Kind::spherical_shell);
  EXPECT_EQ(c.bodies[2].radial_velocity, -1.0);
  EXPECT_EQ(c.bodies[3].shape.kind, ShapeSpec::Kind::cylinder);
  EXPECT_EQ(c.bodies[3].shape.axis.y, 1.0);  // normalised
  ASSERT_EQ(c.boundaries.size(), 2u);
  EXPECT_NEAR(c.boundaries[0].normal.x, std::sqrt(0.5), 1e-15);
  EXPECT_EQ(c.boundaries[1].kind, BoundarySpec::Kind::periodic);
  EXPECT_EQ(c.boundaries[1].axis, 2);
  ASSERT_EQ(c.probes.size(), 2u);
  EXPECT_EQ(c.probes[0].name, "centre");
  EXPECT_EQ(c.probes[1].name, "probe1");
  EXPECT_EQ(c.probes[1].fields, (std::vector<std::string>{"velocity", "pressure"}));

  const SimulationConfig again = parse_deck(c.resolved_toml, "full.toml");
  expect_same(c, again);
}

TEST(Deck, EveryCorpusDeckRoundTrips) {
  for (const auto& s : kCorpus) {
    SCOPED_TRACE(s.name);
    const SimulationConfig c = parse_deck(s.text, s.name);
    expect_same(c, parse_deck(c.resolved_toml, s.name));
  }
}

TEST(Deck, DefaultsAreFilled) {
  const SimulationConfig c = parse_deck(kBase, "test.toml");
  const RunSpec d;
  EXPECT_EQ(c.run.kernel, d.kernel);
  EXPECT_EQ(c.run.dt_max, d.dt_max);
  EXPECT_EQ(c.output.checkpoint_every_minutes, 15.0);
  EXPECT_TRUE(c.output.final_snapshot);
  EXPECT_EQ(c.bodies[0].lattice, "cubic");
  EXPECT_FALSE(c.bodies[0].density);
  EXPECT_EQ(c.materials[0].def.source, "shell-paper Table III [reference paper]");
  EXPECT_HAS(c.resolved_toml, "checkpoint_every_minutes = 15.0");
  EXPECT_HAS(c.resolved_toml, "c_floor = 0.1");
}

TEST(DeckErrors, UnknownKeyWithDidYouMean) {
  expect_error(with(kBase, "cfl = 0.3", "cfl = 0.3\nt_ned = 2"),
               {"test.toml:4:1: run.t_ned: unknown key", "did you mean 't_end'?"});
  expect_error(with(kBase, "[run]", "[rnu]"), {"test.toml:1:", "rnu", "did you mean 'run'?"});
  expect_error(std::string(kBase) + "\n[[detonator]]\nposition = [0, 0, 0]\n",
               {"test.toml:13:", "detonator: unknown key", "did you mean 'detonators'?"});
  expect_error(with(kBase, "spacing = 0.1", "spacing = 0.1\nlatice = \"hcp\""),
               {"test.toml:12:1: bodies.0.latice", "did you mean 'lattice'?"});
  // a material parameter: did-you-mean against the EOS's parameter specs
  expect_error(with(kBase, "library = \"pb_shell_paper\"", "library = \"pb_shell_paper\"\nrh0 = 1"),
               {"test.toml:7:1: materials.lead.rh0", "not a parameter of eos 'mie_gruneisen'",
                "did you mean 'rho0'?"});
}

TEST(DeckErrors, WrongType) {
  expect_error(with(kBase, "cfl = 0.3", "cfl = \"0.3\""),
               {"test.toml:3:7: run.cfl: expected a number, got string"});
  expect_error(with(kBase, "cfl = 0.3", "max_steps = 1.5"),
               {"test.toml:3:", "run.max_steps: expected an integer, got float"});
  expect_error(with(kBase, "spacing = 0.1", "spacing = 0.1\nvelocity = [1, 2]"),
               {"test.toml:12:", "bodies.0.velocity", "3 numbers"});
  expect_error(with(kBase, "spacing = 0.1", "spacing = 0.1\nvelocity = [1, \"a\", 2]"),
               {"test.toml:12:", "bodies.0.velocity", "expected a number, got string"});
  expect_error(with(kBase, "[[bodies]]", "[bodies]"),
               {"test.toml:8:", "bodies: expected an array of tables"});
}

TEST(DeckErrors, OutOfRange) {
  expect_error(with(kBase, "cfl = 0.3", "cfl = 1.5"),
               {"test.toml:3:7: run.cfl: must be in (0, 1], got 1.5"});
  expect_error(with(kBase, "t_end = 1.0", "t_end = -1"),
               {"test.toml:2:", "run.t_end: must be > 0"});
  expect_error(with(kBase, "spacing = 0.1", "spacing = 0"), {"test.toml:11:", "bodies.0.spacing"});
  expect_error(with(kBase, "cfl = 0.3", "cfl = nan"), {"test.toml:3:", "run.cfl: must be finite"});
  expect_error(with(kBase, "library = \"pb_shell_paper\"", "library = \"pb_shell_paper\"\nc0 = -1"),
               {"test.toml:7:", "materials.lead.c0: must be > 0"});
}

TEST(DeckErrors, ParallelKeys) {
  const std::string b = std::string(kBase) + "\n[parallel]\n";
  expect_error(b + "decomposition = \"rcb\"\n",
               {"test.toml:14:", "parallel.decomposition", "'rcb' is not one of 'vd3', 'static'"});
  expect_error(b + "load = \"seconds\"\n", {"parallel.load"});
  expect_error(b + "prebalance_iterations = -1\n", {"parallel.prebalance_iterations"});
  expect_error(b + "balance_iterations = 1.5\n", {"parallel.balance_iterations"});
  expect_error(b + "xi = 2\n", {"parallel.xi: must be in [0, 1], got 2"});
  expect_error(b + "i0 = 0\n", {"parallel.i0: must be in (0, 1]"});
  expect_error(b + "sigma = -0.1\n", {"parallel.sigma"});
  expect_error(b + "sgima = 0.2\n", {"parallel", "sgima"});
  const SimulationConfig c = parse_deck(b + "decomposition = \"static\"\nload = \"count\"\n"
                                            "prebalance_iterations = 5\nxi = 0.3\n",
                                        "test.toml");
  EXPECT_EQ(c.parallel.policy, "static");
  EXPECT_EQ(c.parallel.load, "count");
  EXPECT_EQ(c.parallel.prebalance_iterations, 5);
  EXPECT_EQ(c.parallel.xi, 0.3);
  const SimulationConfig d = parse_deck(c.resolved_toml, "used.toml");  // written back
  EXPECT_EQ(
      std::tie(d.parallel.policy, d.parallel.load, d.parallel.prebalance_iterations,
               d.parallel.balance_iterations, d.parallel.xi, d.parallel.i0, d.parallel.sigma),
      std::tie(c.parallel.policy, c.parallel.load, c.parallel.prebalance_iterations,
               c.parallel.balance_iterations, c.parallel.xi, c.parallel.i0, c.parallel.sigma));
}

TEST(DeckErrors, MissingRequired) {
  expect_error(with(kBase, "t_end = 1.0\n", ""), {"test.toml:1:1: run.t_end: required"});
  expect_error(with(kBase, "spacing = 0.1\n", ""), {"test.toml:8:", "bodies.0.spacing: required"});
  expect_error(with(kBase, "library = \"pb_shell_paper\"", "eos = \"mie_gruneisen\"\nrho0 = 2"),
               {"test.toml:5:", "materials.lead", "required parameter 'c0'"});
  expect_error(with(kBase, "library = \"pb_shell_paper\"", "rho0 = 2"),
               {"test.toml:5:", "materials.lead", "give 'library'"});
  expect_error(kBase.substr(0, kBase.find("[[bodies]]")), {"test.toml", "bodies: required"});
}

TEST(DeckErrors, BadShape) {
  const std::string_view box = "shape = { box = { lo = [0, 0, 0], hi = [1, 1, 1] } }";
  expect_error(with(kBase, box, "shape = { box = { lo = [0, 0, 0], hi = [1, 0, 1] } }"),
               {"test.toml:10:", "bodies.0.shape.box.hi: must exceed lo"});
  expect_error(with(kBase, box, "shape = { sphre = { center = [0, 0, 0], radius = 1 } }"),
               {"test.toml:10:", "bodies.0.shape.sphre", "did you mean 'sphere'?"});
  expect_error(
      with(kBase, box, "shape = { sphere = { center = [0, 0, 0], radius = 1 }, box = {} }"),
      {"test.toml:10:", "bodies.0.shape: give exactly one"});
  expect_error(
      with(kBase, box, "shape = { spherical_shell = { center = [0,0,0], inner = 2, outer = 1 } }"),
      {"test.toml:10:", "bodies.0.shape.spherical_shell.outer: must be > inner"});
  expect_error(
      with(kBase, box,
           "shape = { cylinder = { center = [0,0,0], radius = 1, axis = [0,0,0], length = 1 } }"),
      {"test.toml:10:", "bodies.0.shape.cylinder.axis: must be a nonzero vector"});
}

TEST(DeckErrors, UnknownMaterialAndLibrary) {
  expect_error(
      with(kBase, "material = \"lead\"", "material = \"led\""),
      {"test.toml:9:12: bodies.0.material: unknown material 'led'", "did you mean 'lead'?"});
  expect_error(with(kBase, "\"pb_shell_paper\"", "\"pb_shel_paper\""),
               {"test.toml:6:11: materials.lead.library: unknown library set 'pb_shel_paper'",
                "did you mean 'pb_shell_paper'?"});
  expect_error(
      with(kBase, "library = \"pb_shell_paper\"", "eos = \"mie_grueneisen\""),
      {"test.toml:6:", "materials.lead.eos: unknown eos", "did you mean 'mie_gruneisen'?"});
  expect_error(with(kBase, "library = \"pb_shell_paper\"",
                    "library = \"pb_shell_paper\"\neos = \"ideal_gas\""),
               {"test.toml:7:", "materials.lead.eos", "does not match library set"});
}

TEST(DeckErrors, OtherSections) {
  const std::string base(kBase);
  expect_error(base + "[[probes]]\nposition = [0, 0, 0]\nfields = [\"presure\"]\n",
               {"test.toml:14:", "probes.0.fields", "did you mean 'pressure'?"});
  expect_error(base + "[[probes]]\nposition = [0, 0, 0]\nfields = [\"velocity_half\"]\n",
               {"probes.0.fields", "not an output field"});
  expect_error(base +
                   "[[probes]]\nname = \"a\"\nposition = [0,0,0]\n[[probes]]\nname = "
                   "\"a\"\nposition = [0,0,0]\n",
               {"test.toml:16:", "probes.1.name", "used twice"});
  expect_error(base +
                   "[[boundaries]]\nkind = \"periodic\"\naxis = \"x\"\nlo = 0\nhi = 1\n"
                   "[[boundaries]]\nkind = \"periodic\"\naxis = \"x\"\nlo = 0\nhi = 2\n",
               {"test.toml:19:", "boundaries.1.axis", "already given"});
  expect_error(
      base + "[[boundaries]]\nkind = \"periodic\"\naxis = \"y\"\nlo = 0\nhi = 0.5\n",
      {"test.toml:16:", "boundaries.0.hi", "bodies.0 (material 'lead') spans [0, 1] along y",
       "outside the periodic box [0, 0.5]"});
  expect_error(base + "[[boundaries]]\nkind = \"periodic\"\naxis = \"z\"\nlo = 0.2\nhi = 1\n",
               {"boundaries.0.lo", "outside the periodic box"});
  expect_error(base + "[[boundaries]]\nkind = \"mirror\"\n", {"boundaries.0.kind", "'mirror'"});
  expect_error(base + "[[boundaries]]\nkind = \"symmetry\"\nnormal = [1, 0, 0]\naxis = \"x\"\n",
               {"test.toml:15:1: boundaries.0.axis: unknown key"});
  expect_error(with(kBase, "spacing = 0.1", "spacing = 0.1\npressure = 1\nspecific_energy = 1"),
               {"test.toml:13:", "bodies.0.specific_energy", "not both"});
  expect_error(base + "[[energy_sources]]\nposition = [0, 0, 0]\nradius = 0.1\nenergy = 0\n",
               {"test.toml:15:10: energy_sources.0.energy: must be > 0, got 0"});
  expect_error(
      with(kBase, "cfl = 0.3", "cfl = 0.3\nkernel = \"wendland_c3\""),
      {"test.toml:4:10: run.kernel: 'wendland_c3' is not one of", "did you mean 'wendland_c2'?"});
  expect_error(with(kBase, "cfl = 0.3", "cfl = 0.3 0.4"), {"test.toml:3:", "TOML syntax error"});
}

TEST(DeckSet, OverridesAddsAndIndexes) {
  const SimulationConfig c = parse_deck(
      kBase, "test.toml",
      {"run.cfl=0.5", "run.threads = 8", "bodies.0.spacing=0.05", "run.kernel=cubic_spline",
       "meta.title=\"a b\"", "probes.0.position=[1, 2, 3]", "output.snapshot_times=[3, 1]",
       "bodies.0.shape={sphere={center=[0,0,0],radius=2}}"});
  EXPECT_EQ(c.run.cfl, 0.5);
  EXPECT_EQ(c.run.threads, 8);
  EXPECT_EQ(c.bodies[0].spacing, 0.05);
  EXPECT_EQ(c.run.kernel, "cubic_spline");  // a bare string
  EXPECT_EQ(c.meta.title, "a b");           // creates [meta]
  ASSERT_EQ(c.probes.size(), 1u);           // creates [[probes]]
  EXPECT_EQ(c.probes[0].position.z, 3.0);
  EXPECT_EQ(c.output.snapshot_times, (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(c.bodies[0].shape.kind, ShapeSpec::Kind::sphere);
  expect_same(c, parse_deck(c.resolved_toml, "test.toml"));
}

TEST(DeckSet, BadSetIsRejected) {
  expect_error(kBase, {"test.toml: --set run.cfl=2: run.cfl: must be in (0, 1], got 2"},
               {"run.cfl=2"});
  expect_error(kBase, {"test.toml: --set run.cfll", "run.cfll: unknown key", "did you mean 'cfl'?"},
               {"run.cfll=0.2"});
  expect_error(kBase, {"test.toml: --set run.cfl", "expected key.path=value"}, {"run.cfl"});
  expect_error(kBase, {"test.toml: --set run..cfl=1", "bad key segment"}, {"run..cfl=1"});
  expect_error(kBase, {"test.toml: --set bodies.3.spacing=1", "out of range"},
               {"bodies.3.spacing=1"});
  expect_error(kBase, {"test.toml: --set run.cfl.x=1", "'run.cfl' is a float"}, {"run.cfl.x=1"});
  expect_error(kBase, {"test.toml: --set run.t_end=", "empty value"}, {"run.t_end="});
  expect_error(kBase, {"test.toml: --set bodies.x=1", "expected an index"}, {"bodies.x=1"});
  expect_error(kBase, {"test.toml: --set run.cfl", "expected a number, got string"},
               {"run.cfl=abc"});
  // An error in a table that --set created names the argument (it has no line).
  expect_error(kBase,
               {"test.toml: --set probes.0.every=2: probes.0.position: required 3-vector is "
                "missing"},
               {"probes.0.every=2"});
}

TEST(DeckSet, RestartTakesRunOutputAndMetaKeysOnly) {
  for (const char* ok : {"run.t_end=2", "output.snapshot_every=0.1", "meta.title=x", "run=1"})
    EXPECT_NO_THROW(check_restart_set(ok)) << ok;
  for (const char* no : {"bodies.0.spacing=0.05", "materials.lead.rho0=11", "boundaries.0.offset=1",
                         "energy_sources.0.energy=1", "probes.0.every=1", "detonators.0.time=1",
                         "packing.relax_steps=3", "model.x=1"}) {
    try {
      check_restart_set(no);
      ADD_FAILURE() << no << " accepted";
    } catch (const InputError& e) {
      const std::string key = std::string(no).substr(0, std::string(no).find('='));
      EXPECT_HAS(std::string(e.what()),
                 "--set " + std::string(no) + ": '" + key + "' cannot change on restart");
    }
  }
}

TEST(DeckSet, ApplySetDirectly) {
  toml::table t;
  apply_set(t, "a.b.c=1.5");
  apply_set(t, "a.list.0.x=\"s\"");
  apply_set(t, "a.list.1.x=bare words");
  EXPECT_EQ(t["a"]["b"]["c"].value<double>(), 1.5);
  EXPECT_EQ(t["a"]["list"][0]["x"].value<std::string>(), "s");
  EXPECT_EQ(t["a"]["list"][1]["x"].value<std::string>(), "bare words");
  EXPECT_EQ(t["a"]["b"]["c"].node()->source().path->c_str(), std::string("--set a.b.c=1.5"));
  // A table the path creates is located by the argument that created it.
  EXPECT_EQ(t["a"]["list"][1].node()->source().path->c_str(),
            std::string("--set a.list.1.x=bare words"));
  EXPECT_THROW(apply_set(t, "=1"), InputError);
  EXPECT_THROW(apply_set(t, "a.list.5.x=1"), InputError);
}

TEST(Deck, LoadDeckFromFile) {
  const auto path = std::filesystem::temp_directory_path() / "csph_test_deck.toml";
  std::ofstream(path) << kBase;
  const SimulationConfig c = load_deck(path.string(), {"run.t_end=3"});
  EXPECT_EQ(c.run.t_end, 3.0);
  EXPECT_EQ(c.deck_path, path.string());
  std::filesystem::remove(path);
  try {
    load_deck(path.string());
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), path.string());
  }
}

// E140: the time-step floor run.dt_min, default t_end / 1e10; a step limit below it is an error.
TEST(Deck, TimeStepFloor) {
  EXPECT_EQ(parse_deck(kBase, "test.toml").run.dt_min, 1.0 / 1e10);
  EXPECT_EQ(parse_deck(kBase, "test.toml", {"run.t_end=3"}).run.dt_min, 3.0 / 1e10);
  EXPECT_EQ(parse_deck(kBase, "test.toml", {"run.dt_min=1e-6"}).run.dt_min, 1e-6);
  const SimulationConfig c = parse_deck(kBase, "test.toml");
  EXPECT_EQ(parse_deck(c.resolved_toml, "again.toml").run.dt_min, c.run.dt_min);
  expect_error(kBase, {"--set run.dt_max", "must be >= run.dt_min", "1e-30"}, {"run.dt_max=1e-30"});
  expect_error(kBase, {"run.dt_min", "must be < run.t_end"}, {"run.dt_min=2"});
  expect_error(kBase, {"run.dt_min", "must be > 0"}, {"run.dt_min=0"});
  expect_error(with(kBase, "cfl = 0.3", "cfl = 0.3\ndt_min = 1e-3\ndt_initial = 1e-4"),
               {"test.toml:5:", "run.dt_initial", "must be 0 or >= run.dt_min"});
}

// E113: run.volume_consistency, off by default, round-trips through the resolved deck, and is
// refused with a summation density and out of its range.
TEST(Deck, VolumeConsistency) {
  EXPECT_EQ(parse_deck(kBase, "test.toml").run.volume_consistency, 0.0);
  const SimulationConfig c = parse_deck(kBase, "test.toml", {"run.volume_consistency=1"});
  EXPECT_EQ(c.run.volume_consistency, 1.0);
  EXPECT_EQ(parse_deck(c.resolved_toml, "again.toml").run.volume_consistency, 1.0);
  expect_error(kBase, {"run.volume_consistency", "must be 0 with run.continuity"},
               {"run.volume_consistency=1", "run.continuity=\"summation\""});
  expect_error(kBase, {"run.volume_consistency"}, {"run.volume_consistency=-1"});
}

TEST(Deck, ContinuityGradient) {
  EXPECT_EQ(parse_deck(kBase, "test.toml").run.continuity_gradient, "pair");
  const SimulationConfig c = parse_deck(kBase, "test.toml", {"run.continuity_gradient=\"own\""});
  EXPECT_EQ(c.run.continuity_gradient, "own");
  EXPECT_EQ(parse_deck(c.resolved_toml, "again.toml").run.continuity_gradient, "own");
  // Without the kernel-gradient correction it has nothing to act on: allowed (a sweep may set it).
  EXPECT_NO_THROW(parse_deck(kBase, "test.toml",
                             {"run.continuity_gradient=\"own\"", "run.kernel_correction=false"}));
  expect_error(kBase, {"run.continuity_gradient", "summation"},
               {"run.continuity_gradient=\"own\"", "run.continuity=\"summation\""});
  expect_error(kBase, {"run.continuity_gradient"}, {"run.continuity_gradient=\"mine\""});
}

TEST(Deck, AdaptiveSmoothing) {  // E115-E116
  const SimulationConfig d = parse_deck(kBase, "test.toml");
  EXPECT_EQ(d.run.h_adapt, "none");
  EXPECT_EQ(d.run.adapt.grow_below, 0.5);
  EXPECT_EQ(d.run.adapt.shrink_above, 0.8);
  EXPECT_EQ(d.run.adapt.max_scale, 2.0);
  EXPECT_EQ(d.run.adapt.rate, 0.05);
  const SimulationConfig c = parse_deck(kBase, "test.toml",
                                        {"run.h_adapt=\"shape\"", "run.h_adapt_band=[0.3, 0.9]",
                                         "run.h_adapt_max=1.5", "run.h_adapt_rate=0.1"});
  const SimulationConfig r = parse_deck(c.resolved_toml, "again.toml");
  for (const SimulationConfig* x : {&c, &r}) {
    EXPECT_EQ(x->run.h_adapt, "shape");
    EXPECT_EQ(x->run.adapt.grow_below, 0.3);
    EXPECT_EQ(x->run.adapt.shrink_above, 0.9);
    EXPECT_EQ(x->run.adapt.max_scale, 1.5);
    EXPECT_EQ(x->run.adapt.rate, 0.1);
  }
  expect_error(kBase, {"run.h_adapt", "shape"}, {"run.h_adapt=\"tensor\""});
  expect_error(kBase, {"run.h_adapt_band", "two shapes"}, {"run.h_adapt_band=[0.8, 0.5]"});
  expect_error(kBase, {"run.h_adapt_band", "two shapes"}, {"run.h_adapt_band=[0.5]"});
  expect_error(kBase, {"run.h_adapt_band"}, {"run.h_adapt_band=[0, 0.5]"});
  expect_error(kBase, {"run.h_adapt_max"}, {"run.h_adapt_max=0.9"});
  expect_error(kBase, {"run.h_adapt_rate"}, {"run.h_adapt_rate=0"});
  expect_error(
      kBase, {"run.h_adapt", "kernel moment"},
      {"run.h_adapt=\"shape\"", "run.kernel_correction=false", "run.reconstruction=\"none\""});
}

// A denormal component: scaled by the largest component, not by its overflowing reciprocal.
TEST(Deck, DenormalUnitVector) {
  const std::string d = with(kBase, "spacing = 0.1",
                             "spacing = 0.1\n\n[[boundaries]]\nkind = \"symmetry\"\nnormal = "
                             "[1e-320, 0, 0]\n");
  const SimulationConfig c = parse_deck(d, "test.toml");
  ASSERT_EQ(c.boundaries.size(), 1u);
  EXPECT_EQ(c.boundaries[0].normal.x, 1.0);
  EXPECT_EQ(c.boundaries[0].normal.y, 0.0);
  EXPECT_EQ(parse_deck(c.resolved_toml, "again.toml").boundaries[0].normal.x, 1.0);
}

TEST(DeckCorpus, FilesMatchEmbedded) {
  const auto dir = std::filesystem::path(__FILE__).parent_path() / "deck_corpus";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "source tree not found at " << dir;
  for (const auto& s : kCorpus) {
    std::ifstream in(dir / s.name);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(ss.str(), s.text) << s.name << " differs from deck_corpus/corpus.inc";
  }
}

// Seeded random byte and line mutations of the corpus: parse_deck returns or throws InputError
// (never another exception, never a crash); what it accepts, its resolved deck reads back the same.
std::string mutate(std::string s, std::mt19937& rng) {
  static const std::string chars = "[]{}=\".,#'\\\n -+_0123456789eEabxyz";
  static const char* values[] = {
      "-1",    "0",  "1e400", "nan",  "-inf",      "-0.0",      "99999999999999999999",
      "\"x\"", "[]", "{}",    "true", "[1, 2, 3]", "1979-05-27"};
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n; ++k) {
    std::vector<std::string> lines;
    std::stringstream ss(s);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    const std::size_t i = pick(s.size()), a = pick(lines.size()), b = pick(lines.size());
    switch (rng() % 8) {
      case 0:
        if (!s.empty()) s[i] = static_cast<char>(rng() % 256);
        continue;
      case 1:
        s.insert(i, 1, chars[pick(chars.size())]);
        continue;
      case 2:
        s.erase(i, 1 + pick(8));
        continue;
      case 3:
        if (!lines.empty()) lines.insert(lines.begin() + a, lines[b]);
        break;
      case 4:
        if (!lines.empty()) lines.erase(lines.begin() + a);
        break;
      case 5:
        if (!lines.empty()) std::swap(lines[a], lines[b]);
        break;
      case 6: {
        const auto eq = lines.empty() ? std::string::npos : lines[a].find("= ");
        if (eq != std::string::npos)
          lines[a] = lines[a].substr(0, eq + 2) + values[pick(std::size(values))];
        break;
      }
      default:
        s.resize(pick(s.size() + 1));
        continue;
    }
    s.clear();
    for (const auto& l : lines) s += l + "\n";
  }
  return s;
}

TEST(DeckFuzz, MutationsOnlyEverThrowInputError) {
  static const char* sets[] = {
      "run.cfl=0.5",      "bodies.0.spacing=-1",        "materials.x.eos=ideal_gas",
      "bodies.1.shape=1", "probes.0.position=[0,0,0]",  "run=3",
      "a..b=1",           "boundaries.0.kind=periodic", "output.snapshot_times.0=2"};
  std::mt19937 rng(20240611);
  int accepted = 0, rejected = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int iter = 0; iter < 4000; ++iter) {
    const std::string text = mutate(std::string(kCorpus[iter % std::size(kCorpus)].text), rng);
    std::vector<std::string> set;
    if (rng() % 4 == 0) set.push_back(sets[rng() % std::size(sets)]);
    try {
      const SimulationConfig c = parse_deck(text, "fuzz.toml", set);
      ++accepted;
      const SimulationConfig again = parse_deck(c.resolved_toml, "fuzz.toml");
      ASSERT_EQ(again.resolved_toml, c.resolved_toml) << text;
    } catch (const InputError& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("fuzz.toml", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "not an InputError: " << e.what() << "\n--- input:\n" << text;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 1000);
  EXPECT_LT(secs, 10.0);
  std::printf("fuzz: %d accepted, %d rejected in %.2f s\n", accepted, rejected, secs);
}

}  // namespace
}  // namespace csph
