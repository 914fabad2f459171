#include "csph/analysis/probes.hpp"

#include <fmt/format.h>

#include <limits>
#include <sstream>

namespace csph {

void ProbeSet::init(std::vector<ProbeDef> defs, const ParticleStore& ps) {
  defs_ = std::move(defs);
  ids_.assign(defs_.size(), -1);
  last_.assign(defs_.size(), -1e300);
  const auto x = ps[F::position];
  const auto id = ps[F::id];
  for (std::size_t p = 0; p < defs_.size(); ++p) {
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

void ProbeSet::sample(double t, const ParticleStore& ps, std::ostream& out, bool force) {
  bool due = force;
  for (std::size_t p = 0; p < defs_.size(); ++p) due = due || t >= last_[p] + defs_[p].every;
  if (!due || defs_.empty()) return;
  const auto id = ps[F::id];
  std::string row = fmt::format("{:.9g}", t);
  for (std::size_t p = 0; p < defs_.size(); ++p) {
    last_[p] = t;
    std::size_t idx = ps.n_owned();
    for (std::size_t i = 0; i < ps.n_owned(); ++i)
      if (id[i] == ids_[p]) {
        idx = i;
        break;
      }
    for (int f : defs_[p].fields) {
      const FieldSpec& s = kFieldTable[f];
      const int nc = components(s.type);
      const bool ok = idx < ps.n_owned() && ps.enabled(f);
      for (int c = 0; c < nc; ++c) {
        if (!ok) {
          row += ",nan";
          continue;
        }
        double val = 0;
        const void* base = ps.data(f);
        switch (s.type) {
          case FieldType::f64: val = static_cast<const double*>(base)[idx]; break;
          case FieldType::vec3: val = static_cast<const Vec3*>(base)[idx][c]; break;
          case FieldType::sym6: val = reinterpret_cast<const double*>(static_cast<const SymTensor3*>(base) + idx)[c]; break;
          case FieldType::i64: val = static_cast<double>(static_cast<const std::int64_t*>(base)[idx]); break;
          case FieldType::i32: val = static_cast<const std::int32_t*>(base)[idx]; break;
        }
        row += fmt::format(",{:.9g}", val);
      }
    }
  }
  out << row << '\n';
}

std::string ProbeSet::save_state() const {
  std::ostringstream s;
  s.precision(17);
  for (std::size_t p = 0; p < defs_.size(); ++p) s << ids_[p] << ' ' << last_[p] << ' ';
  return s.str();
}

void ProbeSet::load_state(const std::string& str) {
  std::istringstream s(str);
  for (std::size_t p = 0; p < defs_.size(); ++p) s >> ids_[p] >> last_[p];
}

}  // namespace csph
