#pragma once
// SoA particle storage driven by the field table (fields.hpp). Owned particles come first,
// ghosts (mirror images, periodic images, MPI halo) after them: [0, n_owned) then
// [n_owned, size()). Only halo columns (FieldSpec::halo) have ghost rows: the span of any other
// column has n_owned() elements, so code must not read a non-halo field at a ghost index. Generic
// operations (resize, permute, erase, ghost copy, byte packing) loop over the table, so a new field
// needs no code here.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <variant>
#include <vector>

#include "csph/core/require.hpp"
#include "csph/particles/fields.hpp"

namespace csph {

// Rigid map applied to a ghost: x' = R x + t for positions, v' = R v for vectors,
// S' = R S R^T for tensors. R is a reflection or the identity (periodic image).
struct GhostTransform {
  double r[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Vec3 t{};
  bool identity_rotation = true;

  Vec3 apply_point(const Vec3& x) const { return apply_vector(x) + t; }
  Vec3 apply_vector(const Vec3& v) const;
  // An axial vector (the spin, axial vector of skew grad v) maps as det(R) R w: a mirror flips it.
  Vec3 apply_axial(const Vec3& w) const;
  SymTensor3 apply_tensor(const SymTensor3& s) const;
  GhostTransform then(const GhostTransform& next) const;  // next o this

  static GhostTransform translation(const Vec3& t);
  static GhostTransform reflection(const Vec3& unit_normal, double offset);  // plane n.x = offset
};

class ParticleStore {
 public:
  using Column = std::variant<std::vector<double>, std::vector<Vec3>, std::vector<SymTensor3>,
                              std::vector<std::int64_t>, std::vector<std::int32_t>>;

  ParticleStore();

  // Fields with Presence::on_demand exist only once enabled (a material that needs them).
  void enable(int field);
  bool enabled(int field) const { return enabled_[field]; }
  template <class T>
  bool enabled(FieldRef<T> f) const {
    return enabled_[f.index];
  }

  std::size_t size() const { return n_total_; }
  std::size_t n_owned() const { return n_owned_; }
  std::size_t n_ghost() const { return n_total_ - n_owned_; }

  // Resize owned particles (drops all ghosts). New elements are zero.
  void resize_owned(std::size_t n);
  // Replace the ghost section by n_ghost default elements.
  void resize_ghosts(std::size_t n_ghost);

  // Rows a column holds: size() for a halo field, n_owned() for any other.
  std::size_t rows(int field) const { return kFieldTable[field].halo ? n_total_ : n_owned_; }

  template <class T>
  std::span<T> operator[](FieldRef<T> f) {
    CSPH_ASSERT(enabled_[f.index]);
    auto& v = std::get<std::vector<T>>(cols_[f.index]);
    return {v.data(), rows(f.index)};
  }
  template <class T>
  std::span<const T> operator[](FieldRef<T> f) const {
    CSPH_ASSERT(enabled_[f.index]);
    const auto& v = std::get<std::vector<T>>(cols_[f.index]);
    return {v.data(), rows(f.index)};
  }

  // Raw access for I/O: pointer to the first element, element type from the table.
  void* data(int field);
  const void* data(int field) const;

  // Reorder owned particles: new[i] = old[perm[i]] (perm.size() == n_owned). Drops ghosts.
  void permute_owned(std::span<const std::int32_t> perm);
  // Keep owned particles with keep[i] != 0, in order. Drops ghosts.
  void compact_owned(std::span<const std::uint8_t> keep);
  // For every halo field: ghost g (index >= n_owned) := transform(source[g - n_owned]).
  void fill_ghosts(std::span<const std::int32_t> source, std::span<const GhostTransform> transform,
                   std::span<const std::int32_t> transform_index);
  void fill_ghosts(std::span<const std::int32_t> source, std::span<const GhostTransform> transform,
                   std::span<const std::int32_t> transform_index, std::span<const int> fields);

  // Byte packing for MPI (migration, halo exchange), field-major over `fields` (table indices;
  // disabled ones are skipped): appends row rows[k] of each field to `out`, mapped by
  // transform[tindex[k]] when a transform is given (as fill_ghosts maps a ghost).
  void pack_rows(std::span<const int> fields, std::span<const std::int32_t> rows,
                 std::vector<std::byte>& out) const;
  void pack_rows(std::span<const int> fields, std::span<const std::int32_t> rows,
                 std::span<const GhostTransform> transform, std::span<const std::int32_t> tindex,
                 std::vector<std::byte>& out) const;
  // Reads `count` rows in the pack layout into rows [first, first + count) of each field (which
  // must exist); returns the bytes read.
  std::size_t unpack_rows(std::span<const int> fields, std::size_t first, std::size_t count,
                          const std::byte* in);
  std::vector<int> enabled_fields() const;  // every enabled column (migration)
  std::vector<int> halo_fields() const;     // every enabled halo column (halo exchange)

  // Bytes per particle slot over all enabled fields (memory report; a ghost slot holds only the
  // halo ones).
  std::size_t bytes_per_particle() const;
  std::size_t capacity_bytes() const;

 private:
  std::vector<Column> cols_;
  std::vector<bool> enabled_;
  std::size_t n_owned_ = 0, n_total_ = 0;
};

}  // namespace csph
