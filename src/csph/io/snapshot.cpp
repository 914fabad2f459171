#include "csph/io/snapshot.hpp"

#include <algorithm>
#include <type_traits>

#include "csph/version.hpp"

namespace csph {

// The raw-pointer I/O below relies on these being packed doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>);
static_assert(sizeof(SymTensor3) == 6 * sizeof(double) && std::is_standard_layout_v<SymTensor3>);

namespace io_detail {

namespace {

h5::Elem elem_of(FieldType t) {
  switch (t) {
    case FieldType::i64:
      return h5::Elem::i64;
    case FieldType::i32:
      return h5::Elem::i32;
    default:
      return h5::Elem::f64;
  }
}

const char* kind_name(FileKind kind) {
  return kind == FileKind::checkpoint ? "checkpoint" : "snapshot";
}

}  // namespace

bool writes_field(int k, FileKind kind) {
  const FieldSpec& s = kFieldTable[k];
  if (s.output) return true;
  return kind == FileKind::checkpoint && (s.role == Role::evolved || s.role == Role::rate ||
                                          s.role == Role::list || s.role == Role::carried);
}

std::optional<double> checkpoint_default(int k) {
  // Evolved fields that checkpoints did not always hold. -1 is each one's "none" value: no
  // arrival recorded yet, no lighting time (the particle burns by its own model).
  if (k == F::reaction_time.index || k == F::lighting_time.index) return -1.0;
  if (k == F::smoothing_scale.index) return 1.0;  // E116: a restart with run.h_adapt switched on
  return std::nullopt;
}

void write_particle_file(h5::File& f, const ParticleStore& ps, const SnapshotMeta& meta,
                         FileKind kind) {
  const std::uint64_t n = ps.n_owned();
  // Serial: this process owns all rows. Under MPI: offset = exclusive scan of n_owned (E130),
  // global = its sum, and the same calls made collectively.
  const h5::RowSlab slab = f.rows_in_rank_order(n);

  f.write_attr(f.root(), "csph_file", std::string(kind_name(kind)));
  f.write_attr(f.root(), "csph_format", kFormatVersion);
  f.write_attr(f.root(), "csph_version", std::string(build::version));
  f.write_attr(f.root(), "csph_git", std::string(build::git));
  f.write_attr(f.root(), "time", meta.time);
  f.write_attr(f.root(), "step", meta.step);
  f.write_attr(f.root(), "n_particles", static_cast<std::int64_t>(slab.global));
  f.write_attr(f.root(), "deck", meta.deck_toml);

  const h5::Id particles = f.create_group(f.root(), "particles");
  for (int k = 0; k < kFieldCount; ++k) {
    if (!ps.enabled(k) || !writes_field(k, kind)) continue;
    const FieldSpec& s = kFieldTable[k];
    const std::string name(s.name);
    const h5::Id d =
        f.write_rows(particles, name, elem_of(s.type), components(s.type), ps.data(k), slab);
    f.write_attr(d, "unit", std::string(s.unit));
    f.write_attr(d, "description", std::string(s.description));
  }

  if (!f.parallel()) write_materials(f, meta);
}

void write_materials(h5::File& f, const SnapshotMeta& meta) {
  const h5::Id materials = f.create_group(f.root(), "materials");
  f.write_strings(materials, "names", meta.material_names);
}

SnapshotMeta read_particle_file(const h5::File& f, ParticleStore& ps, bool as_checkpoint,
                                const SlabOf& slab_of, std::vector<int>* defaulted) {
  if (!f.has_attr(f.root(), "csph_file")) f.fail("not a csph snapshot or checkpoint");
  const std::string file_kind = f.read_attr_string(f.root(), "csph_file");
  if (as_checkpoint && file_kind != "checkpoint")
    f.fail("not a csph checkpoint (csph_file = '" + file_kind + "')");
  if (file_kind != "checkpoint" && file_kind != "snapshot")
    f.fail("unknown csph file kind '" + file_kind + "'");
  if (const auto v = f.read_attr_i64(f.root(), "csph_format"); v != kFormatVersion)
    f.fail("unsupported csph file format " + std::to_string(v) + " (this build reads " +
           std::to_string(kFormatVersion) + ")");

  SnapshotMeta meta;
  meta.time = f.read_attr_f64(f.root(), "time");
  meta.step = f.read_attr_i64(f.root(), "step");
  meta.deck_toml = f.read_attr_string(f.root(), "deck");
  const std::int64_t n = f.read_attr_i64(f.root(), "n_particles");
  if (n < 0) f.fail("negative n_particles");

  const h5::Id particles = f.open_group(f.root(), "particles");
  // First pass: check every dataset, enable on-demand fields the file holds, so that the store
  // is only resized once everything is known to be readable.
  std::vector<bool> present(kFieldCount, false);
  std::vector<int> fill;  // enabled fields the checkpoint lacks that take their default
  for (int k = 0; k < kFieldCount; ++k) {
    const FieldSpec& s = kFieldTable[k];
    const std::string name(s.name);
    const h5::DatasetInfo info = f.dataset_info(particles, name);
    if (!info.exists) {
      const bool required = s.role == Role::evolved || s.role == Role::rate;
      if (as_checkpoint && required && ps.enabled(k)) {
        if (!checkpoint_default(k)) f.fail("checkpoint lacks required field '" + name + "'");
        fill.push_back(k);
      }
      continue;
    }
    const bool want_float = elem_of(s.type) == h5::Elem::f64;
    const std::size_t want_size = s.type == FieldType::i32 ? 4 : 8;
    if ((want_float ? !info.is_float : !info.is_integer) || info.type_size != want_size)
      f.fail("field '" + name + "' has the wrong element type (want " +
             (want_float ? "float" : "integer") + " of " + std::to_string(want_size) + " bytes)");
    const int c = components(s.type);
    const std::vector<std::uint64_t> dims =
        c == 1 ? std::vector<std::uint64_t>{std::uint64_t(n)}
               : std::vector<std::uint64_t>{std::uint64_t(n), std::uint64_t(c)};
    if (info.dims != dims)
      f.fail("field '" + name + "' does not have " + std::to_string(n) + " rows of " +
             std::to_string(c));
    present[k] = true;
  }

  const auto global = static_cast<std::uint64_t>(n);
  const h5::RowSlab slab = slab_of        ? slab_of(global)
                           : f.parallel() ? even_slab(global, f.comm().rank(), f.comm().size())
                                          : h5::RowSlab::serial(global);
  if (slab.global != global || slab.offset + slab.local > global)
    f.fail("cannot read rows [" + std::to_string(slab.offset) + ", " +
           std::to_string(slab.offset + slab.local) + ") of " + std::to_string(n));
  for (int k = 0; k < kFieldCount; ++k)
    if (present[k]) ps.enable(k);
  ps.resize_owned(0);  // so that fields the file lacks are zero, not left-over values
  ps.resize_owned(static_cast<std::size_t>(slab.local));
  for (int k : fill) {
    double* v = static_cast<double*>(ps.data(k));
    std::fill(v, v + slab.local * components(kFieldTable[k].type), *checkpoint_default(k));
  }
  if (defaulted) defaulted->insert(defaulted->end(), fill.begin(), fill.end());
  for (int k = 0; k < kFieldCount; ++k) {
    if (!present[k]) continue;
    const FieldSpec& s = kFieldTable[k];
    f.read_rows(particles, std::string(s.name), elem_of(s.type), components(s.type), ps.data(k),
                slab);
  }

  const h5::Id materials = f.open_group(f.root(), "materials");
  meta.material_names = f.read_strings(materials, "names");
  return meta;
}

}  // namespace io_detail

h5::RowSlab even_slab(std::uint64_t global, int rank, int size) {
  const auto p = static_cast<std::uint64_t>(size), r = static_cast<std::uint64_t>(rank);
  const std::uint64_t base = global / p, extra = global % p;
  return {r * base + std::min(r, extra), base + (r < extra ? 1 : 0), global};
}

void write_snapshot(const std::string& path, const ParticleStore& ps, const SnapshotMeta& meta,
                    const par::Comm& comm) {
  h5::write_atomically(
      path,
      [&](h5::File& f) {
        io_detail::write_particle_file(f, ps, meta, io_detail::FileKind::snapshot);
      },
      comm, [&](h5::File& f) { io_detail::write_materials(f, meta); });
}

SnapshotMeta read_snapshot(const std::string& path, ParticleStore& ps, const par::Comm& comm,
                           const SlabOf& slab_of) {
  const h5::File f = h5::File::open_read(path, comm);
  SnapshotMeta meta;
  f.guard([&] { meta = io_detail::read_particle_file(f, ps, false, slab_of); });
  return meta;
}

}  // namespace csph
