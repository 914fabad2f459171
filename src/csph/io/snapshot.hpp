#pragma once
// REFERENCES: design.md section 6 (snapshot HDF5 layout).
//
// A snapshot file:
//   /                root attributes time (us, f64), step (i64), n_particles (i64),
//                    csph_version, csph_git, deck (resolved deck text), csph_file ("snapshot" or
//                    "checkpoint"), csph_format (i64, layout version)
//   /particles/NAME  one dataset per written field: f64 -> {N}, vec3 -> {N, 3},
//                    sym6 -> {N, 6} (xx yy zz xy yz zx), i64 -> int64 {N}, i32 -> int32 {N};
//                    string attributes "unit" and "description"
//   /materials/names material names, index = material id (variable-length UTF-8 strings)
// Only owned particles [0, n_owned) are written; ghosts never are.
//
// Under MPI (a par::Comm with is_mpi()) every rank of the group makes the call: the file is one
// parallel HDF5 file of the same layout, rank r's owned rows at offset = the sum of n_owned over
// the ranks below r (docs/parallel.md, I/O). A reading rank gets a contiguous slab of the rows.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "csph/io/hdf5_file.hpp"
#include "csph/parallel/comm.hpp"
#include "csph/particles/store.hpp"

namespace csph {

struct SnapshotMeta {
  double time = 0;  // us
  std::int64_t step = 0;
  std::vector<std::string> material_names;  // index = material id
  std::string deck_toml;                    // resolved deck, stored as root attribute "deck"
};

// Writes every enabled field with output = true, atomically (path + ".tmp", then rename; parent
// directories are created). Throws RuntimeFailure on a write failure (on every rank under MPI).
// `meta` must be the same on every rank.
void write_snapshot(const std::string& path, const ParticleStore& ps, const SnapshotMeta& meta,
                    const par::Comm& comm = par::Comm());

// The rows a reading rank takes from a file of `global` rows (offset, local, global).
using SlabOf = std::function<h5::RowSlab(std::uint64_t global)>;
// The even split: rank r of p reads a contiguous block, the first global % p ranks one row more.
h5::RowSlab even_slab(std::uint64_t global, int rank, int size);

// Reads a snapshot (or checkpoint) written by write_snapshot into `ps`: resize_owned to this rank's
// rows (serial: all; under MPI: slab_of(global), by default even_slab), enables on-demand fields
// present in the file and fills every field the file holds (fields it lacks are zero). Throws
// InputError for a missing, unreadable or non-csph file.
SnapshotMeta read_snapshot(const std::string& path, ParticleStore& ps,
                           const par::Comm& comm = par::Comm(), const SlabOf& slab_of = nullptr);

// Shared by snapshots and checkpoints; not for other callers.
namespace io_detail {

enum class FileKind { snapshot, checkpoint };
inline constexpr std::int64_t kFormatVersion = 1;

// Whether field `k` goes into a file of this kind (if enabled): output fields for snapshots,
// output plus every evolved, rate and list field for checkpoints.
bool writes_field(int k, FileKind kind);

// The value an evolved field takes when a checkpoint lacks it, for fields added after
// checkpoints existed (reaction_time, lighting_time: -1; smoothing_scale: 1); none for the
// others, which a checkpoint must hold when they are enabled.
std::optional<double> checkpoint_default(int k);

// Root attributes, /particles and, serially, /materials into an open file (under MPI the root
// adds /materials with write_materials after the parallel close: a variable-length string list).
void write_particle_file(h5::File& f, const ParticleStore& ps, const SnapshotMeta& meta,
                         FileKind kind);
void write_materials(h5::File& f, const SnapshotMeta& meta);

// Reads the root attributes, /particles (the rows of slab_of(n), all when serial and null) and
// /materials. With `as_checkpoint`, the file must be a checkpoint and hold every evolved and rate
// field that is always present or enabled in `ps`, except those with a checkpoint_default: they
// are filled with it, and their indices appended to `defaulted` (if given).
SnapshotMeta read_particle_file(const h5::File& f, ParticleStore& ps, bool as_checkpoint,
                                const SlabOf& slab_of = nullptr,
                                std::vector<int>* defaulted = nullptr);

}  // namespace io_detail
}  // namespace csph
