// REFERENCES: docs/parallel.md (the process group).
#include "csph/parallel/comm.hpp"

#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace csph::par {
namespace {

bool g_initialised_here = false;
Comm g_world;

}  // namespace

void check_mpi(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI call failed: ") + what);
}

namespace {
void check(int rc, const char* what) {
  check_mpi(rc, what);
}
}  // namespace

Comm::Comm(MPI_Comm c) : comm_(c) {
  check(MPI_Comm_rank(c, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(c, &size_), "MPI_Comm_size");
}

bool Comm::launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  const char* f = std::getenv("CSPH_MPI");
  return f && std::strcmp(f, "1") == 0;
}

void Comm::init(int* argc, char*** argv) {
  int done = 0;
  MPI_Initialized(&done);
  if (!done) {
    if (!launched_by_mpi()) return;
    int provided = 0;
    check(MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    g_initialised_here = true;
  }
  // Errors come back as codes, so that check() can turn them into exceptions with a message.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  g_world = Comm(MPI_COMM_WORLD);
}

void Comm::finalize() {
  int fin = 0;
  MPI_Finalized(&fin);
  if (g_initialised_here && !fin) MPI_Finalize();
  g_initialised_here = false;
  g_world = Comm();
}

const Comm& Comm::world() {
  return g_world;
}

void Comm::barrier() const {
  if (is_mpi()) check(MPI_Barrier(comm_), "MPI_Barrier");
}

namespace {
template <class T>
T reduce(const Comm& c, T v, MPI_Datatype t, MPI_Op op) {
  if (!c.is_mpi()) return v;
  T out{};
  check(MPI_Allreduce(&v, &out, 1, t, op, c.raw()), "MPI_Allreduce");
  return out;
}
template <class T>
void reduce_vec(const Comm& c, std::vector<T>& v, MPI_Datatype t, MPI_Op op) {
  if (!c.is_mpi() || v.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), t, op, c.raw()),
        "MPI_Allreduce");
}
}  // namespace

double Comm::sum(double v) const {
  return reduce(*this, v, MPI_DOUBLE, MPI_SUM);
}
double Comm::min(double v) const {
  return reduce(*this, v, MPI_DOUBLE, MPI_MIN);
}
double Comm::max(double v) const {
  return reduce(*this, v, MPI_DOUBLE, MPI_MAX);
}
std::int64_t Comm::sum(std::int64_t v) const {
  return reduce(*this, v, MPI_INT64_T, MPI_SUM);
}
std::int64_t Comm::max(std::int64_t v) const {
  return reduce(*this, v, MPI_INT64_T, MPI_MAX);
}
bool Comm::any(bool v) const {
  return reduce(*this, v ? 1 : 0, MPI_INT, MPI_MAX) != 0;
}
void Comm::sum_in_place(std::vector<double>& v) const {
  reduce_vec(*this, v, MPI_DOUBLE, MPI_SUM);
}
void Comm::sum_in_place(std::vector<std::int64_t>& v) const {
  reduce_vec(*this, v, MPI_INT64_T, MPI_SUM);
}
void Comm::min_in_place(std::vector<double>& v) const {
  reduce_vec(*this, v, MPI_DOUBLE, MPI_MIN);
}
void Comm::max_in_place(std::vector<double>& v) const {
  reduce_vec(*this, v, MPI_DOUBLE, MPI_MAX);
}

std::int64_t Comm::exclusive_scan(std::int64_t v) const {
  if (!is_mpi()) return 0;
  std::int64_t out = 0;
  check(MPI_Exscan(&v, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "MPI_Exscan");
  return rank_ == 0 ? 0 : out;  // undefined on rank 0 by the standard
}

std::vector<double> Comm::allgather(double v) const {
  std::vector<double> out(static_cast<std::size_t>(size_), v);
  if (is_mpi())
    check(MPI_Allgather(&v, 1, MPI_DOUBLE, out.data(), 1, MPI_DOUBLE, comm_), "MPI_Allgather");
  return out;
}

std::vector<std::int64_t> Comm::allgather(std::int64_t v) const {
  std::vector<std::int64_t> out(static_cast<std::size_t>(size_), v);
  if (is_mpi())
    check(MPI_Allgather(&v, 1, MPI_INT64_T, out.data(), 1, MPI_INT64_T, comm_), "MPI_Allgather");
  return out;
}

std::vector<double> Comm::allgatherv(const std::vector<double>& v) const {
  if (!is_mpi()) return v;
  const auto n = allgather(static_cast<std::int64_t>(v.size()));
  std::vector<int> counts(n.size()), displs(n.size());
  std::int64_t total = 0;
  for (std::size_t r = 0; r < n.size(); ++r) {
    if (total + n[r] > std::numeric_limits<int>::max())
      throw std::runtime_error("allgatherv: more than 2^31 values");
    counts[r] = static_cast<int>(n[r]);
    displs[r] = static_cast<int>(total);
    total += n[r];
  }
  std::vector<double> out(static_cast<std::size_t>(total));
  check(MPI_Allgatherv(v.data(), static_cast<int>(v.size()), MPI_DOUBLE, out.data(), counts.data(),
                       displs.data(), MPI_DOUBLE, comm_),
        "MPI_Allgatherv");
  return out;
}

std::string Comm::broadcast(const std::string& s, int from) const {
  if (!is_mpi()) return s;
  std::int64_t n = rank_ == from ? static_cast<std::int64_t>(s.size()) : 0;
  check(MPI_Bcast(&n, 1, MPI_INT64_T, from, comm_), "MPI_Bcast");
  std::string out = rank_ == from ? s : std::string(static_cast<std::size_t>(n), '\0');
  if (n > 0) check(MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, from, comm_), "MPI_Bcast");
  return out;
}

std::pair<double, int> Comm::argmin(double v) const {
  if (!is_mpi()) return {v, 0};
  struct {
    double v;
    int r;
  } in{v, rank_}, out{};
  check(MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MINLOC, comm_), "MPI_Allreduce");
  return {out.v, out.r};
}

std::string Comm::agree_failure(const std::string& mine) const {
  if (!is_mpi()) return mine;
  const int me = mine.empty() ? size_ : rank_;
  int first = size_;
  check(MPI_Allreduce(&me, &first, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce");
  if (first == size_) return {};
  return broadcast(mine, first);
}

void Comm::abort(int code) const {
  if (is_mpi()) MPI_Abort(comm_, code);
  std::_Exit(code);
}

}  // namespace csph::par
