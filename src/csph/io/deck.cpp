// The strict deck parser: [meta], [run], [output], the entry point and SimulationConfig helpers.
// Materials, bodies and the other arrays of tables are in deck_sections.cpp; the resolved deck
// writer in deck_emit.cpp; --set in deck_set.cpp; the checked reader in deck_reader.cpp.
#include "csph/io/deck.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "csph/core/require.hpp"
#include "csph/io/deck_internal.hpp"

namespace csph {

int SimulationConfig::material_id(const std::string& name) const {
  for (std::size_t k = 0; k < materials.size(); ++k)
    if (materials[k].def.name == name) return static_cast<int>(k);
  return -1;
}

namespace {

using deck::kAny;
using deck::kNonNegative;
using deck::kPositive;
using deck::Range;
using deck::Table;

void read_meta(const Table& root, SimulationConfig& c) {
  if (!root.has("meta")) return;
  const Table t = root.table("meta", {"title", "reference"});
  c.meta.title = t.string("title", "");
  c.meta.reference = t.string("reference", "");
}

void read_model(const Table& root, SimulationConfig& c) {
  if (!root.has("model")) return;
  const Table t = root.table("model", {"spacing", "symmetry"});
  c.model.spacing = t.number("spacing", 0.0, kPositive);
  if (!t.has("symmetry")) return;
  const auto planes = t.strings("symmetry");
  for (const auto& a : planes.value_or(std::vector<std::string>{})) {
    if (a != "x" && a != "y" && a != "z")
      t.fail_at("symmetry", fmt::format("'{}' is not an axis: give planes as \"x\", \"y\", \"z\"{}",
                                        a, deck::did_you_mean(a, {"x", "y", "z"})));
    if (std::count(planes->begin(), planes->end(), a) > 1)
      t.fail_at("symmetry", fmt::format("the plane '{}' is given twice", a));
  }
  c.model.symmetry = *planes;
}

// E140: the default time-step floor is t_end / kMaxStepsAtFloor.
constexpr double kMaxStepsAtFloor = 1e10;

void read_run(const Table& root, SimulationConfig& c) {
  const Table t = root.table("run", {"t_end",          "cfl",
                                     "kernel",         "riemann",
                                     "reconstruction", "kernel_correction",
                                     "continuity",     "volume_consistency",
                                     "h_factor",       "neighbor_skin",
                                     "dt_initial",     "dt_max",
                                     "dt_min",         "dt_growth",
                                     "density_change", "max_steps",
                                     "threads",        "escape_radius",
                                     "escape_center",  "continuity_gradient",
                                     "h_adapt",        "h_adapt_band",
                                     "h_adapt_max",    "h_adapt_rate"});
  RunSpec& r = c.run;
  r.t_end = t.number("t_end", kPositive);
  r.cfl = t.number("cfl", r.cfl, Range{0.0, 1.0, true, false});
  r.kernel = t.choice("kernel", r.kernel, {"wendland_c2", "cubic_spline"});
  r.riemann = t.choice("riemann", r.riemann, {"dukowicz", "acoustic"});
  r.reconstruction = t.choice("reconstruction", r.reconstruction, {"muscl", "none"});
  r.kernel_correction = t.boolean("kernel_correction", r.kernel_correction);
  r.continuity = t.choice("continuity", r.continuity, {"riemann", "mean", "summation"});
  r.continuity_gradient =
      t.choice("continuity_gradient", r.continuity_gradient, {"pair", "own"});  // E37b
  if (r.continuity_gradient == "own" && r.continuity == "summation")
    t.fail_at("continuity_gradient",
              "\"own\" needs a continuity equation (not run.continuity = \"summation\")");
  r.volume_consistency = t.number("volume_consistency", r.volume_consistency,
                                  Range{0.0, 3.0});  // E113: 10 is unstable
  if (r.volume_consistency > 0 && r.continuity == "summation")
    t.fail_at("volume_consistency",
              "must be 0 with run.continuity = \"summation\" (the density is the kernel sum "
              "there)");
  r.h_factor = t.number("h_factor", r.h_factor, Range{0.8, 3.0});
  r.h_adapt = t.choice("h_adapt", r.h_adapt, {"none", "shape"});  // E115-E116
  if (const auto band = t.numbers("h_adapt_band", Range{0.0, 1.0, true, true}); !band.empty()) {
    if (band.size() != 2 || !(band[0] < band[1]))
      t.fail_at("h_adapt_band",
                fmt::format("must be two shapes [grow below, shrink above] with 0 < first < "
                            "second < 1, got {} value(s)",
                            band.size()));
    r.adapt.grow_below = band[0], r.adapt.shrink_above = band[1];
  }
  r.adapt.max_scale = t.number("h_adapt_max", r.adapt.max_scale, Range{1.0, 3.0});
  r.adapt.rate = t.number("h_adapt_rate", r.adapt.rate, Range{0.0, 0.5, true, false});
  if (r.h_adapt != "none" && !r.kernel_correction && r.reconstruction == "none")
    t.fail_at("h_adapt",
              "needs the kernel moment of the corrected gradients: run.kernel_correction = true "
              "or run.reconstruction = \"muscl\"");
  r.neighbor_skin = t.number("neighbor_skin", r.neighbor_skin, Range{0.0, 1.0});
  r.dt_initial = t.number("dt_initial", r.dt_initial, kNonNegative);
  r.dt_max = t.number("dt_max", r.dt_max, kPositive);
  // E140: the floor below which the run would need more than kMaxStepsAtFloor steps.
  r.dt_min = t.number("dt_min", r.t_end / kMaxStepsAtFloor, kPositive);
  r.dt_growth = t.number("dt_growth", r.dt_growth, Range{1.0, 2.0});
  r.density_change = t.number("density_change", r.density_change, Range{0.0, 0.5, true, false});
  r.max_steps = t.integer("max_steps", r.max_steps, 0, LONG_MAX);
  r.threads = static_cast<int>(t.integer("threads", r.threads, 0, 4096));
  r.escape_radius = t.number("escape_radius", r.escape_radius, kNonNegative);
  r.escape_center = t.vec3("escape_center", r.escape_center);
  if (r.dt_initial > r.dt_max)
    t.fail_at("dt_initial",
              fmt::format("must be <= run.dt_max = {}, got {}", r.dt_max, r.dt_initial));
  if (r.dt_min >= r.t_end)
    t.fail_at("dt_min", fmt::format("must be < run.t_end = {:.6g}, got {:.6g}", r.t_end, r.dt_min));
  if (r.dt_max < r.dt_min)
    t.fail_at("dt_max", fmt::format("must be >= run.dt_min = {:.6g} (every step would be below "
                                    "the floor: more than t_end / dt_min steps), got {:.6g}",
                                    r.dt_min, r.dt_max));
  if (r.dt_initial > 0 && r.dt_initial < r.dt_min)
    t.fail_at("dt_initial", fmt::format("must be 0 or >= run.dt_min = {:.6g}, got {:.6g}", r.dt_min,
                                        r.dt_initial));
}

void read_output(const Table& root, SimulationConfig& c) {
  if (!root.has("output")) return;
  const Table t = root.table(
      "output", {"snapshot_times", "snapshot_every", "checkpoint_every", "checkpoint_every_minutes",
                 "progress_every_seconds", "final_snapshot"});
  OutputSpec& o = c.output;
  o.snapshot_times = t.numbers("snapshot_times", kNonNegative);
  std::sort(o.snapshot_times.begin(), o.snapshot_times.end());
  o.snapshot_every = t.number("snapshot_every", o.snapshot_every, kNonNegative);
  o.checkpoint_every = t.number("checkpoint_every", o.checkpoint_every, kNonNegative);
  o.checkpoint_every_minutes =
      t.number("checkpoint_every_minutes", o.checkpoint_every_minutes, kNonNegative);
  o.progress_every_seconds =
      t.number("progress_every_seconds", o.progress_every_seconds, kPositive);
  o.final_snapshot = t.boolean("final_snapshot", o.final_snapshot);
}

// [parallel]: the domain decomposition of a distributed run (docs/parallel.md, E120-E124).
void read_parallel(const Table& root, SimulationConfig& c) {
  if (!root.has("parallel")) return;
  const Table t = root.table("parallel", {"decomposition", "load", "prebalance_iterations",
                                          "balance_iterations", "xi", "i0", "sigma"});
  par::DecompositionOptions& p = c.parallel;
  p.policy = t.choice("decomposition", p.policy, {"vd3", "static"});
  p.load = t.choice("load", p.load, {"time", "count"});
  p.prebalance_iterations =
      static_cast<int>(t.integer("prebalance_iterations", p.prebalance_iterations, 0, 100000));
  p.balance_iterations =
      static_cast<int>(t.integer("balance_iterations", p.balance_iterations, 0, 100));
  p.xi = t.number("xi", p.xi, Range{0.0, 1.0});
  p.i0 = t.number("i0", p.i0, Range{0.0, 1.0, true, false});
  p.sigma = t.number("sigma", p.sigma, Range{0.0, 1.0});
}

// Limits checked before toml++ parses (its recursive descent overflows the stack on a few
// thousand nested arrays or dotted-key segments): size, line length, bracket nesting and dotted
// key depth, outside strings and comments.
constexpr std::size_t kMaxDeckBytes = 16u << 20;
constexpr std::size_t kMaxLine = 65536;
constexpr int kMaxNesting = 32;
constexpr int kMaxKeyDepth = 32;

void check_limits(std::string_view text, const std::string& source) {
  if (text.size() > kMaxDeckBytes)
    throw InputError(fmt::format("{}: the deck is {} bytes; at most {} are read", source,
                                 text.size(), kMaxDeckBytes));
  std::size_t line = 1, col = 0;
  int depth = 0, dots = 0;
  char quote = 0;
  bool comment = false, value = false;  // value: after '=' on this line (dots there are numbers)
  for (char ch : text) {
    ++col;
    if (ch == '\n') {
      ++line, col = 0, comment = false, value = depth > 0, dots = 0;
      if (quote == '"' || quote == '\'') quote = 0;  // single-line strings end here
      continue;
    }
    if (col > kMaxLine)
      throw InputError(
          fmt::format("{}:{}: a line longer than {} characters", source, line, kMaxLine));
    if (comment) continue;
    if (quote) {
      if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '#')
      comment = true;
    else if (ch == '"' || ch == '\'')
      quote = ch;
    else if (ch == '=')
      value = true;
    else if (ch == '.' && !value && ++dots > kMaxKeyDepth)
      throw InputError(
          fmt::format("{}:{}: a key of more than {} dotted segments", source, line, kMaxKeyDepth));
    else if ((ch == '[' || ch == '{') && ++depth > kMaxNesting)
      throw InputError(fmt::format("{}:{}:{}: arrays or tables nested deeper than {}", source, line,
                                   col, kMaxNesting));
    else if ((ch == ']' || ch == '}') && depth > 0)
      --depth;
  }
}

}  // namespace

SimulationConfig parse_deck(std::string_view text, const std::string& source_name,
                            const std::vector<std::string>& sets) {
  check_limits(text, source_name);
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name,
                                 e.source().begin.line, e.source().begin.column, e.description()));
  }
  for (const auto& s : sets) {
    try {
      apply_set(root, s);
    } catch (const InputError& e) {
      throw InputError(source_name + ": " + e.what());
    }
  }

  SimulationConfig c;
  c.deck_path = source_name;
  const Table top(source_name, root, "",
                  {"meta", "model", "run", "output", "materials", "bodies", "boundaries",
                   "energy_sources", "probes", "detonators", "packing", "parallel"});
  read_meta(top, c);
  read_model(top, c);
  read_run(top, c);
  read_output(top, c);
  read_parallel(top, c);
  deck::read_materials(top, c);
  // E80 sums m W over every neighbour whatever its material: a fluid scheme (docs/deck.md).
  if (c.run.continuity == "summation")
    for (const auto& m : c.materials)
      if (!m.def.strength.empty())
        throw InputError(fmt::format(
            "{}: strength model '{}' cannot run with run.continuity = \"summation\" (E80, "
            "for fluids); use \"riemann\" or \"mean\"",
            m.where, m.def.strength));
  deck::read_bodies(top, c);
  deck::read_boundaries(top, c);
  deck::read_packing(top, c);
  deck::read_energy_sources(top, c);
  deck::read_probes(top, c);
  deck::read_detonators(top, c);
  c.resolved_toml = deck::emit_resolved(c);
  return c;
}

SimulationConfig load_deck(const std::string& path, const std::vector<std::string>& sets) {
  // A FIFO would block and /dev/zero never ends: only regular files, read up to the size limit.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + (std::filesystem::exists(path, ec)
                                 ? ": not a regular file (a deck is a TOML file)"
                                 : ": cannot open the deck file (no such file)"));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxDeckBytes)
    throw InputError(
        fmt::format("{}: the deck is {} bytes; at most {} are read", path, size, kMaxDeckBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the deck file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the deck file");
  return parse_deck(ss.str(), path, sets);
}

}  // namespace csph
