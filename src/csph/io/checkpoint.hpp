#pragma once
// REFERENCES: design.md section 6 (checkpoints: a snapshot plus every evolved field and the
// integrator state; a restart on the same rank count continues bitwise).
//
// A checkpoint file has the snapshot layout (snapshot.hpp) with root attribute
// csph_file = "checkpoint", holds every enabled field whose role is evolved or rate in addition
// to the output fields, the neighbour-list build state (role list), and a group /state with three
// subgroups whose attributes are the maps of CheckpointState: /state/scalars (f64), /state/integers
// (i64), /state/strings (UTF-8 strings). Doubles are stored as native IEEE doubles, so they read
// back bit for bit. /state/rank_rows (i64, one row per writing rank) holds each rank's row count,
// so that a restart on the same rank count gives every rank back its own rows.
//
// Under MPI every rank calls both functions. The state maps must be the same on every rank (the
// file takes rank 0's values; their keys are checked): run-wide sums are reduced by the caller.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "csph/io/snapshot.hpp"

namespace csph {

struct CheckpointState {
  std::map<std::string, double> scalars;         // e.g. time, dt, next_snapshot_time
  std::map<std::string, std::int64_t> integers;  // e.g. step, next_id, snapshot_index
  std::map<std::string, std::string> strings;    // e.g. probe state as JSON text
};

// Atomic (path + ".tmp", then rename; parent directories are created). Throws RuntimeFailure.
void write_checkpoint(const std::string& path, const ParticleStore& ps, const SnapshotMeta& meta,
                      const CheckpointState& st, const par::Comm& comm = par::Comm());

struct LoadedCheckpoint {
  SnapshotMeta meta;
  CheckpointState state;
  std::vector<int> defaulted;  // enabled fields the file lacked, filled by checkpoint_default
};

// Reads a checkpoint into `ps`: resize_owned to the stored count, enables the on-demand fields
// present in the file and fills every field it holds. Throws InputError if the file is missing,
// unreadable, not a csph checkpoint, or lacks an evolved or rate field that is always present (or
// already enabled in `ps`) and has no checkpoint_default (snapshot.hpp). Under MPI each rank reads
// the rows of slab_of(global); by default its own rows when the writer had as many ranks
// (rank_rows), else the even split (even_slab). The state is read by every rank.
LoadedCheckpoint read_checkpoint(const std::string& path, ParticleStore& ps,
                                 const par::Comm& comm = par::Comm(),
                                 const SlabOf& slab_of = nullptr);

// A restart's checks of what read_checkpoint loaded, as strict as a deck's (checkpoint_check.cpp):
// /materials/names equals the deck's `materials`; per particle an id >= 0 and unique, a material
// id in [0, materials.size()), every floating-point value finite, mass, density and smoothing
// length > 0; the time (root attribute, equal to /state/scalars/time) finite, >= 0 and before
// `t_end`; the step >= 0 (equal to /state/integers/step); every state scalar finite, every state
// integer >= 0, dt > 0. Throws InputError naming `path`, the dataset or attribute and, for a
// particle, its index and id.
void validate_checkpoint(const std::string& path, const ParticleStore& ps,
                         const LoadedCheckpoint& ck, const std::vector<std::string>& materials,
                         double t_end);

}  // namespace csph
