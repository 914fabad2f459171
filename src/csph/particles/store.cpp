#include "csph/particles/store.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace csph {

namespace {
ParticleStore::Column make_column(FieldType t) {
  switch (t) {
    case FieldType::f64:
      return std::vector<double>{};
    case FieldType::vec3:
      return std::vector<Vec3>{};
    case FieldType::sym6:
      return std::vector<SymTensor3>{};
    case FieldType::i64:
      return std::vector<std::int64_t>{};
    case FieldType::i32:
      return std::vector<std::int32_t>{};
  }
  return std::vector<double>{};
}
// The ghost copy of one element under its transform (fill_ghosts, pack_rows).
template <class T>
T map_element(const T& s, const GhostTransform& tr, Mapping map) {
  if constexpr (std::is_same_v<T, Vec3>) {
    return map == Mapping::point   ? tr.apply_point(s)
           : map == Mapping::axial ? tr.apply_axial(s)
                                   : tr.apply_vector(s);
  } else if constexpr (std::is_same_v<T, SymTensor3>) {
    return tr.apply_tensor(s);
  } else {
    return s;
  }
}
}  // namespace

Vec3 GhostTransform::apply_axial(const Vec3& w) const {
  if (identity_rotation) return w;
  const double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
                     r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) +
                     r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
  return det * apply_vector(w);
}

Vec3 GhostTransform::apply_vector(const Vec3& v) const {
  if (identity_rotation) return v;
  return {r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
          r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
          r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z};
}

SymTensor3 GhostTransform::apply_tensor(const SymTensor3& s) const {
  if (identity_rotation) return s;
  const double m[3][3] = {{s.xx, s.xy, s.zx}, {s.xy, s.yy, s.yz}, {s.zx, s.yz, s.zz}};
  double o[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) o[i][j] += r[i][k] * m[k][l] * r[j][l];
  return {o[0][0], o[1][1], o[2][2], o[0][1], o[1][2], o[2][0]};
}

GhostTransform GhostTransform::then(const GhostTransform& next) const {
  GhostTransform out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      out.r[i][j] = 0;
      for (int k = 0; k < 3; ++k) out.r[i][j] += next.r[i][k] * r[k][j];
    }
  out.t = next.apply_vector(t) + next.t;
  out.identity_rotation = identity_rotation && next.identity_rotation;
  return out;
}

GhostTransform GhostTransform::translation(const Vec3& t) {
  GhostTransform g;
  g.t = t;
  return g;
}

GhostTransform GhostTransform::reflection(const Vec3& n, double offset) {
  GhostTransform g;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g.r[i][j] = (i == j ? 1.0 : 0.0) - 2.0 * n[i] * n[j];
  g.t = (2.0 * offset) * n;
  g.identity_rotation = false;
  return g;
}

ParticleStore::ParticleStore() : enabled_(kFieldCount, false) {
  cols_.reserve(kFieldCount);
  for (int k = 0; k < kFieldCount; ++k) {
    cols_.push_back(make_column(kFieldTable[k].type));
    enabled_[k] = kFieldTable[k].presence == Presence::always;
  }
}

void ParticleStore::enable(int field) {
  if (enabled_[field]) return;
  enabled_[field] = true;
  std::visit([&](auto& v) { v.assign(rows(field), {}); }, cols_[field]);
}

void ParticleStore::resize_owned(std::size_t n) {
  n_owned_ = n;
  n_total_ = n;
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k]) std::visit([&](auto& v) { v.resize(n); }, cols_[k]);
}

void ParticleStore::resize_ghosts(std::size_t n_ghost) {
  n_total_ = n_owned_ + n_ghost;
  // Only halo columns have ghost rows; the others stay at the owned count (performance.md 3.0).
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k] && kFieldTable[k].halo)
      std::visit(
          [&](auto& v) {
            v.resize(n_owned_);
            v.resize(n_total_);
          },
          cols_[k]);
}

void* ParticleStore::data(int field) {
  return std::visit([](auto& v) -> void* { return v.data(); }, cols_[field]);
}
const void* ParticleStore::data(int field) const {
  return std::visit([](const auto& v) -> const void* { return v.data(); }, cols_[field]);
}

void ParticleStore::permute_owned(std::span<const std::int32_t> perm) {
  CSPH_REQUIRE(perm.size() == n_owned_, "permutation size must equal the owned count");
  // Scratch for one 8-byte component per particle, freed on return: a rebuild temporary like the
  // sort keys, not resident between rebuilds (performance.md 3.0).
  std::vector<std::uint64_t> scratch(n_owned_);
  for (int k = 0; k < kFieldCount; ++k) {
    if (!enabled_[k]) continue;
    // Gather through a scratch copy of the owned part and write back in place: the column keeps
    // its allocation (owned + ghosts), so a rebuild neither reallocates nor page-faults it. One
    // 4- or 8-byte component at a time, so the scratch holds 8 B per particle, not sizeof(T)
    // (48 B for a tensor column; performance.md section 3). Pure data movement: bitwise the same.
    std::visit(
        [&](auto& v) {
          using T = typename std::remove_reference_t<decltype(v)>::value_type;
          using U = std::conditional_t<sizeof(T) % 8 == 0, std::uint64_t, std::uint32_t>;
          static_assert(sizeof(T) % sizeof(U) == 0);
          constexpr std::size_t K = sizeof(T) / sizeof(U);
          U* tmp = reinterpret_cast<U*>(scratch.data());
          auto* w = reinterpret_cast<std::byte*>(v.data());
          for (std::size_t c = 0; c < K; ++c) {
            for (std::size_t i = 0; i < n_owned_; ++i)
              std::memcpy(&tmp[i], w + (i * K + c) * sizeof(U), sizeof(U));
            for (std::size_t i = 0; i < n_owned_; ++i)
              std::memcpy(w + (i * K + c) * sizeof(U), &tmp[perm[i]], sizeof(U));
          }
          v.resize(n_owned_);
        },
        cols_[k]);
  }
  n_total_ = n_owned_;
}

void ParticleStore::compact_owned(std::span<const std::uint8_t> keep) {
  CSPH_REQUIRE(keep.size() >= n_owned_, "keep mask too short");
  std::size_t n = 0;
  for (std::size_t i = 0; i < n_owned_; ++i) n += keep[i] ? 1 : 0;
  for (int k = 0; k < kFieldCount; ++k) {
    if (!enabled_[k]) continue;
    std::visit(
        [&](auto& v) {
          std::size_t w = 0;
          for (std::size_t i = 0; i < n_owned_; ++i)
            if (keep[i]) v[w++] = v[i];
          v.resize(n);
        },
        cols_[k]);
  }
  n_owned_ = n;
  n_total_ = n;
}

void ParticleStore::fill_ghosts(std::span<const std::int32_t> source,
                                std::span<const GhostTransform> transform,
                                std::span<const std::int32_t> transform_index) {
  std::vector<int> all;
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k] && kFieldTable[k].halo) all.push_back(k);
  fill_ghosts(source, transform, transform_index, all);
}

void ParticleStore::fill_ghosts(std::span<const std::int32_t> source,
                                std::span<const GhostTransform> transform,
                                std::span<const std::int32_t> transform_index,
                                std::span<const int> fields) {
  const std::size_t ng = source.size();
  // The plan's ghosts come first in the ghost section; MPI ghosts may follow them.
  CSPH_REQUIRE(n_total_ >= n_owned_ + ng, "ghost section shorter than the halo plan");
  // One parallel region for all fields; the columns are independent, so a thread goes on to the
  // next field without waiting (nowait) and there is one barrier in all. A halo copy is cheap per
  // element, and with few ghosts a region per field cost more than the copy.
#pragma omp parallel
  for (const int k : fields) {
    if (!enabled_[k]) continue;
    CSPH_ASSERT(kFieldTable[k].halo);  // a non-halo column has no ghost rows
    const Mapping map = kFieldTable[k].map;
    std::visit(
        [&](auto& v) {
#pragma omp for schedule(static) nowait
          for (std::size_t g = 0; g < ng; ++g) {
            v[n_owned_ + g] = map_element(v[source[g]], transform[transform_index[g]], map);
          }
        },
        cols_[k]);
  }
}

void ParticleStore::pack_rows(std::span<const int> fields, std::span<const std::int32_t> rows,
                              std::vector<std::byte>& out) const {
  pack_rows(fields, rows, {}, {}, out);
}

void ParticleStore::pack_rows(std::span<const int> fields, std::span<const std::int32_t> rows,
                              std::span<const GhostTransform> transform,
                              std::span<const std::int32_t> tindex,
                              std::vector<std::byte>& out) const {
  for (const int k : fields) {
    if (!enabled_[k]) continue;
    const Mapping map = kFieldTable[k].map;
    std::visit(
        [&](const auto& v) {
          using T = typename std::remove_reference_t<decltype(v)>::value_type;
          const std::size_t at = out.size();
          out.resize(at + rows.size() * sizeof(T));
          std::byte* w = out.data() + at;
          for (std::size_t r = 0; r < rows.size(); ++r) {
            const T& s = v[static_cast<std::size_t>(rows[r])];
            const T m = transform.empty() ? s : map_element(s, transform[tindex[r]], map);
            std::memcpy(w + r * sizeof(T), &m, sizeof(T));
          }
        },
        cols_[k]);
  }
}

std::size_t ParticleStore::unpack_rows(std::span<const int> fields, std::size_t first,
                                       std::size_t count, const std::byte* in) {
  std::size_t off = 0;
  for (const int k : fields) {
    if (!enabled_[k]) continue;
    std::visit(
        [&](auto& v) {
          using T = typename std::remove_reference_t<decltype(v)>::value_type;
          CSPH_REQUIRE(first + count <= v.size(), "unpack past the rows of a column");
          if (count > 0) std::memcpy(v.data() + first, in + off, count * sizeof(T));
          off += count * sizeof(T);
        },
        cols_[k]);
  }
  return off;
}

std::vector<int> ParticleStore::enabled_fields() const {
  std::vector<int> f;
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k]) f.push_back(k);
  return f;
}

std::vector<int> ParticleStore::halo_fields() const {
  std::vector<int> f;
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k] && kFieldTable[k].halo) f.push_back(k);
  return f;
}

std::size_t ParticleStore::bytes_per_particle() const {
  std::size_t b = 0;
  for (int k = 0; k < kFieldCount; ++k)
    if (enabled_[k]) b += element_bytes(kFieldTable[k].type);
  return b;
}

std::size_t ParticleStore::capacity_bytes() const {
  std::size_t b = 0;
  for (int k = 0; k < kFieldCount; ++k)
    b += std::visit([](const auto& v) { return v.capacity() * sizeof(v[0]); }, cols_[k]);
  return b;
}

}  // namespace csph
