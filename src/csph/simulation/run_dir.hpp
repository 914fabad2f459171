#pragma once
// REFERENCES: docs/architecture.md section 8 (the run directory); issue 12 items 4, 10.
// The run directory belongs to one process: DIR/.csph.lock, held with flock(2) for the life of
// the process and holding its PID. A fresh run into a used directory first removes the earlier
// run's outputs (csph's own names only), so that a directory never holds a mixed series; a
// restart continues the series in place. Under MPI only the root rank touches the directory and
// the outcome is broadcast, so that every rank refuses together.
#include <cstdint>
#include <filesystem>
#include <string>

#include "csph/io/config.hpp"

namespace csph {

class RunDirLock {
 public:
  RunDirLock() = default;
  // Creates DIR if needed and takes its lock; throws InputError naming the holder's PID when
  // another process holds it (at once: no waiting).
  static RunDirLock acquire(const std::string& dir);
  RunDirLock(RunDirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunDirLock& operator=(RunDirLock&& o) noexcept;
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

// The outputs a run writes into its directory (snapshots/, checkpoints/, snapshots.xdmf,
// probes.csv, summary.json, log.txt, used_deck.toml) and those `csph analyze` adds (analysis/,
// figures/): removed before a fresh run. Returns how many entries were removed.
int clear_run_outputs(const std::string& dir);

// Bytes the run will write (E141): snapshots and checkpoints of n particles.
double estimate_output_bytes(const SimulationConfig& cfg, double n, double bytes_per_particle);
// Free bytes of the file system holding dir (-1 if unknown).
double free_bytes(const std::string& dir);

// Writes text to path (truncating); throws RuntimeFailure when it cannot be written in full.
void write_text_file(const std::filesystem::path& path, const std::string& text);
// fsync(2) of the file at path (its data reach the disk); false on error.
bool fsync_path(const std::string& path);
// Restart: cuts probes.csv to the `bytes` its checkpoint recorded (the rows up to the
// checkpoint, flushed and synced when it was written). False, leaving the file, when that is not
// possible (no length recorded, the file shorter or its header not `header`).
bool cut_probes_csv(const std::string& path, std::int64_t bytes, const std::string& header);

}  // namespace csph
