#include "csph/analysis/probes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "csph/core/require.hpp"

namespace csph {

std::vector<std::int64_t> interface_layer(const ProbeDef& d, const ParticleStore& ps) {
  const auto x = ps[F::position];
  const auto id = ps[F::id];
  const auto mat = ps[F::material];
  const auto m = ps[F::mass];
  const auto rho = ps[F::density];
  const Vec3 n = d.normal;
  auto lateral_ok = [&](const Vec3& r, double dn) {
    return norm2(r - dn * n) <= d.radius * d.radius;
  };
  double dmin = std::numeric_limits<double>::infinity(), dx = 0;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    if (mat[i] != d.material) continue;
    const Vec3 r = x[i] - d.position;
    const double dn = dot(r, n);
    if (dn >= 0 && dn < dmin && lateral_ok(r, dn)) dmin = dn, dx = std::cbrt(m[i] / rho[i]);
  }
  std::vector<std::int64_t> ids;
  if (!std::isfinite(dmin)) return ids;
  for (std::size_t i = 0; i < ps.n_owned(); ++i) {
    if (mat[i] != d.material) continue;
    const Vec3 r = x[i] - d.position;
    const double dn = dot(r, n);
    if (dn >= dmin - 1e-12 && dn < dmin + 0.5 * dx && lateral_ok(r, dn)) ids.push_back(id[i]);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

void ProbeSet::init(std::vector<ProbeDef> defs, const ParticleStore& ps) {
  defs_ = std::move(defs);
  ids_.assign(defs_.size(), -1);
  layer_.assign(defs_.size(), {});
  last_.assign(defs_.size(), -1e300);
  const auto x = ps[F::position];
  const auto id = ps[F::id];
  for (std::size_t p = 0; p < defs_.size(); ++p) {
    if (defs_[p].interface) {
      layer_[p] = interface_layer(defs_[p], ps);
      if (layer_[p].empty())
        throw InputError(fmt::format(
            "{}{}probe '{}' (kind interface): no particle of its material lies on the window "
            "side (x - position).normal >= 0 within radius",
            defs_[p].where, defs_[p].where.empty() ? "" : ": ", defs_[p].name));
      continue;
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < ps.n_owned(); ++i) {
      const double d = norm2(x[i] - defs_[p].position);
      if (d < best) best = d, ids_[p] = id[i];
    }
  }
}

std::string ProbeSet::header() const {
  std::string h = "time_us";
  static const char* comp3[] = {"x", "y", "z"};
  static const char* comp6[] = {"xx", "yy", "zz", "xy", "yz", "zx"};
  for (const auto& d : defs_)
    for (int f : d.fields) {
      const FieldSpec& s = kFieldTable[f];
      const int nc = components(s.type);
      for (int c = 0; c < nc; ++c) {
        h += fmt::format(",{}_{}", d.name, s.name);
        if (nc == 3) h += fmt::format("_{}", comp3[c]);
        if (nc == 6) h += fmt::format("_{}", comp6[c]);
      }
    }
  return h;
}

void ProbeSet::sample(double t, const ParticleStore& ps, std::ostream& out, bool force,
                      const par::Comm& comm) {
  bool due = force;
  for (std::size_t p = 0; p < defs_.size(); ++p) due = due || t >= last_[p] + defs_[p].every;
  if (!due || defs_.empty()) return;
  // Per column: the sum over this rank's particles of the probe and their count; a distributed
  // run sums both over the ranks, so each value comes from the rank(s) holding the particles.
  std::vector<double> sum, cnt;
  for (std::size_t p = 0; p < defs_.size(); ++p) {
    last_[p] = t;
    if (defs_[p].interface)
      layer_sums(p, ps, sum, cnt);
    else
      tracer_sums(p, ps, sum, cnt);
  }
  if (comm.is_mpi()) {
    comm.sum_in_place(sum);
    comm.sum_in_place(cnt);
  }
  std::string row = fmt::format("{:.9g}", t);
  for (std::size_t k = 0; k < sum.size(); ++k)
    row += cnt[k] > 0 ? fmt::format(",{:.9g}", cnt[k] == 1 ? sum[k] : sum[k] / cnt[k]) : ",nan";
  if (comm.root()) out << row << '\n';
}

void ProbeSet::tracer_sums(std::size_t p, const ParticleStore& ps, std::vector<double>& sum,
                           std::vector<double>& cnt) const {
  const auto id = ps[F::id];
  std::size_t idx = ps.n_owned();
  for (std::size_t i = 0; i < ps.n_owned(); ++i)
    if (id[i] == ids_[p]) {
      idx = i;
      break;
    }
  for (int f : defs_[p].fields) {
    const bool ok = idx < ps.n_owned() && ps.enabled(f);
    for (int c = 0; c < components(kFieldTable[f].type); ++c) {
      sum.push_back(ok ? component(ps, f, idx, c) : 0.0);
      cnt.push_back(ok ? 1.0 : 0.0);
    }
  }
}

double ProbeSet::component(const ParticleStore& ps, int f, std::size_t idx, int c) {
  const void* base = ps.data(f);
  switch (kFieldTable[f].type) {
    case FieldType::f64:
      return static_cast<const double*>(base)[idx];
    case FieldType::vec3:
      return static_cast<const Vec3*>(base)[idx][c];
    case FieldType::sym6:
      return reinterpret_cast<const double*>(static_cast<const SymTensor3*>(base) + idx)[c];
    case FieldType::i64:
      return static_cast<double>(static_cast<const std::int64_t*>(base)[idx]);
    case FieldType::i32:
      return static_cast<const std::int32_t*>(base)[idx];
  }
  return 0;
}

// Sum of each field component over the particles of the layer still present.
void ProbeSet::layer_sums(std::size_t p, const ParticleStore& ps, std::vector<double>& sum,
                          std::vector<double>& cnt) const {
  const auto id = ps[F::id];
  const auto& layer = layer_[p];
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < ps.n_owned(); ++i)
    if (std::binary_search(layer.begin(), layer.end(), id[i])) idx.push_back(i);
  for (int f : defs_[p].fields) {
    const bool ok = !idx.empty() && ps.enabled(f);
    for (int c = 0; c < components(kFieldTable[f].type); ++c) {
      double s = 0;
      if (ok)
        for (std::size_t i : idx) s += component(ps, f, i, c);
      sum.push_back(s);
      cnt.push_back(ok ? static_cast<double>(idx.size()) : 0.0);
    }
  }
}

std::string ProbeSet::save_state() const {
  std::ostringstream s;
  s.precision(17);
  for (std::size_t p = 0; p < defs_.size(); ++p) {
    s << ids_[p] << ' ' << last_[p] << ' ';
    if (defs_[p].interface) {
      s << layer_[p].size() << ' ';
      for (auto i : layer_[p]) s << i << ' ';
    }
  }
  return s.str();
}

void ProbeSet::load_state(const std::string& str) {
  std::istringstream s(str);
  auto bad = [&](std::size_t p, const std::string& what) {
    return InputError(fmt::format("probe {} '{}': {}", p, defs_[p].name, what));
  };
  for (std::size_t p = 0; p < defs_.size(); ++p) {
    if (!(s >> ids_[p] >> last_[p]) || ids_[p] < -1 || !std::isfinite(last_[p]))
      throw bad(p, "expected a tracked id >= -1 and a finite last sample time");
    if (defs_[p].interface) {
      std::size_t n = 0;
      // Each id takes two characters at least: a count beyond that is damage, not a layer.
      if (!(s >> n) || n == 0 || n > str.size() / 2)
        throw bad(p, "expected the interface layer's particle count");
      layer_[p].assign(n, 0);
      for (auto& i : layer_[p])
        if (!(s >> i)) throw bad(p, fmt::format("expected {} layer particle ids", n));
      if (!std::is_sorted(layer_[p].begin(), layer_[p].end()))
        throw bad(p, "the layer's ids are not sorted");
    }
  }
  if (!(s >> std::ws).eof())
    throw InputError(fmt::format("text after the state of the deck's {} probes", defs_.size()));
}

}  // namespace csph
