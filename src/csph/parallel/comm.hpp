#pragma once
// REFERENCES: design.md section 2 (the parallel layer); docs/parallel.md.
//
// The process group of a run. csph started without an MPI launcher makes no MPI call at all and
// runs as one process, as it always has; started by mpirun (or with CSPH_MPI=1) it initialises
// MPI (thread level funneled: only the master thread of each rank calls MPI) and the group is
// MPI_COMM_WORLD. Every collective below is called by every rank of the group, in the same order.
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace csph::par {

// Throws std::runtime_error naming `what` unless rc is MPI_SUCCESS (communicators use
// MPI_ERRORS_RETURN, so MPI errors come back as codes).
void check_mpi(int rc, const char* what);

class Comm {
 public:
  // Serial group of one process.
  Comm() = default;
  // A group over an MPI communicator (not owned).
  explicit Comm(MPI_Comm c);

  // MPI_Init_thread when launched by an MPI launcher; idempotent. finalize() is MPI_Finalize
  // (only if init() initialised MPI).
  static void init(int* argc, char*** argv);
  static void finalize();
  // The environment of mpirun / srun / hydra (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_SIZE, ...) or
  // CSPH_MPI=1.
  static bool launched_by_mpi();
  // The run's group: MPI_COMM_WORLD after init() under a launcher, else serial.
  static const Comm& world();

  bool is_mpi() const { return comm_ != MPI_COMM_NULL; }
  MPI_Comm raw() const { return comm_; }  // MPI_COMM_NULL when serial
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  void barrier() const;
  double sum(double v) const;
  double min(double v) const;
  double max(double v) const;
  std::int64_t sum(std::int64_t v) const;
  std::int64_t max(std::int64_t v) const;
  bool any(bool v) const;
  // Component-wise sums (the same length on every rank).
  void sum_in_place(std::vector<double>& v) const;
  void sum_in_place(std::vector<std::int64_t>& v) const;
  void min_in_place(std::vector<double>& v) const;
  void max_in_place(std::vector<double>& v) const;
  // Sum of v over the ranks below this one.
  std::int64_t exclusive_scan(std::int64_t v) const;
  std::vector<double> allgather(double v) const;
  std::vector<std::int64_t> allgather(std::int64_t v) const;
  // Every rank's vector, concatenated in rank order (lengths may differ).
  std::vector<double> allgatherv(const std::vector<double>& v) const;
  // Rank `from`'s string on every rank.
  std::string broadcast(const std::string& s, int from) const;
  // The minimum of v over the ranks and the lowest rank holding it.
  std::pair<double, int> argmin(double v) const;

  // Failure agreement: every rank passes its own failure message ("" when none); every rank gets
  // the message of the lowest failing rank ("" when none failed). One collective call, so that a
  // failure on one rank stops all of them at the same point instead of leaving the others waiting.
  std::string agree_failure(const std::string& mine) const;

  // Ends every rank now (MPI_Abort), for failures that cannot be agreed on.
  [[noreturn]] void abort(int code) const;

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace csph::par
