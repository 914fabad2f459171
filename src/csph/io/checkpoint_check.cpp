// A restart's checks of a checkpoint's values (checkpoint.hpp validate_checkpoint): a checkpoint
// is input, checked as strictly as a deck, before any of it is used.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "csph/core/require.hpp"
#include "csph/io/checkpoint.hpp"

namespace csph {

namespace {

std::string list(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "'" : ", '") + x + "'";
  return "[" + s + "]";
}

void check_particles(const std::string& path, const ParticleStore& ps, std::size_t n_materials) {
  const auto id = ps[F::id];
  const auto mat = ps[F::material];
  auto fail = [&](std::string_view field, std::size_t i, const std::string& what) {
    throw InputError(fmt::format("{}: dataset /particles/{}: particle {} (id {}): {}", path, field,
                                 i, id[i], what));
  };
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    if (id[i] < 0) fail("id", i, "a negative id");
    if (mat[i] < 0 || static_cast<std::size_t>(mat[i]) >= n_materials)
      fail("material", i,
           fmt::format("material id {} is not in [0, {}) (the stored deck's materials)", mat[i],
                       n_materials));
  }
  // Every floating-point value finite, whatever the field.
  for (int k = 0; k < kFieldCount; ++k) {
    const FieldSpec& s = kFieldTable[k];
    if (!ps.enabled(k) || s.type == FieldType::i64 || s.type == FieldType::i32) continue;
    const int c = components(s.type);
    const auto* v = static_cast<const double*>(ps.data(k));
    for (std::size_t i = 0; i < ps.n_owned(); ++i)
      for (int j = 0; j < c; ++j)
        if (!std::isfinite(v[i * static_cast<std::size_t>(c) + static_cast<std::size_t>(j)]))
          fail(s.name, i,
               fmt::format("{}{} is not finite", c > 1 ? fmt::format("component {} ", j) : "",
                           v[i * static_cast<std::size_t>(c) + static_cast<std::size_t>(j)]));
  }
  for (const FieldRef<double> f : {F::mass, F::density, F::smoothing_length}) {
    const auto v = ps[f];
    for (std::size_t i = 0; i < ps.n_owned(); ++i)
      if (!(v[i] > 0)) fail(kFieldTable[f.index].name, i, fmt::format("{} is not > 0", v[i]));
  }
  // Unique ids: probes, interface layers and the analysis follow particles by id.
  std::vector<std::size_t> order(ps.n_owned());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return id[a] < id[b] || (id[a] == id[b] && a < b);
  });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (id[order[k]] == id[order[k - 1]])
      fail("id", order[k], fmt::format("id {} is also particle {}'s", id[order[k]], order[k - 1]));
}

void check_state(const std::string& path, const LoadedCheckpoint& ck, double t_end) {
  auto fail = [&](const std::string& where, const std::string& what) {
    throw InputError(fmt::format("{}: {}: {}", path, where, what));
  };
  const double t = ck.meta.time;
  if (!std::isfinite(t) || t < 0)
    fail("attribute time", fmt::format("{} is not a finite time >= 0", t));
  if (const auto it = ck.state.scalars.find("time");
      it != ck.state.scalars.end() && it->second != t)
    fail("/state/scalars/time",
         fmt::format("{} differs from the root attribute time {}", it->second, t));
  if (!(t < t_end))
    fail("attribute time", fmt::format("the checkpoint's time {} us is not before run.t_end = {} "
                                       "us: nothing is left to run (a --set run.t_end must be "
                                       "later than the checkpoint)",
                                       t, t_end));
  if (ck.meta.step < 0) fail("attribute step", fmt::format("{} is negative", ck.meta.step));
  if (const auto it = ck.state.integers.find("step");
      it != ck.state.integers.end() && it->second != ck.meta.step)
    fail("/state/integers/step",
         fmt::format("{} differs from the root attribute step {}", it->second, ck.meta.step));
  for (const auto& [k, v] : ck.state.scalars)
    if (!std::isfinite(v)) fail("/state/scalars/" + k, fmt::format("{} is not finite", v));
  // Every integer of the state is a count or an index.
  for (const auto& [k, v] : ck.state.integers)
    if (v < 0) fail("/state/integers/" + k, fmt::format("{} is negative", v));
  if (const auto it = ck.state.scalars.find("dt");
      it != ck.state.scalars.end() && !(it->second > 0))
    fail("/state/scalars/dt", fmt::format("{} is not > 0", it->second));
}

}  // namespace

void validate_checkpoint(const std::string& path, const ParticleStore& ps,
                         const LoadedCheckpoint& ck, const std::vector<std::string>& materials,
                         double t_end) {
  if (ck.meta.material_names != materials)
    throw InputError(
        fmt::format("{}: dataset /materials/names {} does not match the stored deck's materials {}",
                    path, list(ck.meta.material_names), list(materials)));
  check_particles(path, ps, materials.size());
  check_state(path, ck, t_end);
}

}  // namespace csph
