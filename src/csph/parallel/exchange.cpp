// REFERENCES: physics-notes section 9 (VD3 steps 5, 6); docs/parallel.md (the halo criterion).
#include "csph/parallel/exchange.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace csph::par {
namespace {

std::vector<std::int64_t> alltoall(const Comm& c, const std::vector<std::int64_t>& send) {
  std::vector<std::int64_t> recv(send.size(), 0);
  check_mpi(MPI_Alltoall(send.data(), 1, MPI_INT64_T, recv.data(), 1, MPI_INT64_T, c.raw()),
            "MPI_Alltoall");
  return recv;
}

// Non-blocking point-to-point of byte buffers: send[r] to rank r, recv[r] (pre-sized) from r.
void exchange_bytes(const Comm& c, const std::vector<std::vector<std::byte>>& send,
                    std::vector<std::vector<std::byte>>& recv, int tag) {
  std::vector<MPI_Request> req;
  for (std::size_t r = 0; r < recv.size(); ++r)
    if (!recv[r].empty()) {
      req.emplace_back();
      check_mpi(MPI_Irecv(recv[r].data(), static_cast<int>(recv[r].size()), MPI_BYTE,
                          static_cast<int>(r), tag, c.raw(), &req.back()),
                "MPI_Irecv");
    }
  for (std::size_t r = 0; r < send.size(); ++r)
    if (!send[r].empty()) {
      req.emplace_back();
      check_mpi(MPI_Isend(send[r].data(), static_cast<int>(send[r].size()), MPI_BYTE,
                          static_cast<int>(r), tag, c.raw(), &req.back()),
                "MPI_Isend");
    }
  check_mpi(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE),
            "MPI_Waitall");
}

std::size_t row_bytes(const ParticleStore& ps, std::span<const int> fields) {
  std::size_t b = 0;
  for (const int k : fields)
    if (ps.enabled(k)) b += element_bytes(kFieldTable[k].type);
  return b;
}

}  // namespace

MigrationStats migrate(const Comm& c, ParticleStore& ps, std::span<const int> dest) {
  MigrationStats st;
  if (!c.is_mpi()) return st;
  const auto p = static_cast<std::size_t>(c.size());
  const std::size_t n = ps.n_owned();
  std::vector<std::vector<std::int32_t>> rows(p);
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    if (dest[i] != c.rank()) {
      rows[static_cast<std::size_t>(dest[i])].push_back(static_cast<std::int32_t>(i));
      keep[i] = 0;
      ++st.sent;
    }
  std::vector<std::int64_t> cnt(p, 0);
  for (std::size_t r = 0; r < p; ++r) cnt[r] = static_cast<std::int64_t>(rows[r].size());
  const std::vector<std::int64_t> in = alltoall(c, cnt);
  const std::vector<int> fields = ps.enabled_fields();
  const std::size_t rb = row_bytes(ps, fields);
  std::vector<std::vector<std::byte>> send(p), recv(p);
  for (std::size_t r = 0; r < p; ++r) {
    if (!rows[r].empty()) ps.pack_rows(fields, rows[r], send[r]);
    recv[r].resize(static_cast<std::size_t>(in[r]) * rb);
  }
  exchange_bytes(c, send, recv, 11);
  ps.compact_owned(keep);
  std::size_t at = ps.n_owned();
  for (std::size_t r = 0; r < p; ++r) st.received += in[r];
  ps.resize_owned(at + static_cast<std::size_t>(st.received));
  for (std::size_t r = 0; r < p; ++r) {
    const auto k = static_cast<std::size_t>(in[r]);
    if (k > 0) ps.unpack_rows(fields, at, k, recv[r].data());
    at += k;
  }
  return st;
}

void RemoteHalo::clear() {
  p_.clear();
  peers_.clear();
  transforms_.clear();
  n_recv_ = n_send_ = 0;
}

void RemoteHalo::build(const Comm& c, const ParticleStore& ps, const HaloPlan& local, double skin,
                       const Decomposition* dec) {
  clear();
  if (!c.is_mpi()) return;
  const auto p = static_cast<std::size_t>(c.size());
  const auto me = static_cast<std::size_t>(c.rank());
  const std::size_t n = ps.n_owned();
  const auto x = ps[F::position];
  const auto h = ps[F::smoothing_length];
  // Owned bounding boxes and largest search radius of all ranks (an empty rank: lo = +inf,
  // hi = -inf, contains nothing).
  std::vector<double> box(7 * p, 0.0);
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], x[i][a]), hi[a] = std::max(hi[a], x[i][a]);
    rmax = std::max(rmax, (1.0 + skin) * h[i]);
  }
  for (int a = 0; a < 3; ++a)
    box[7 * me + static_cast<std::size_t>(a)] = lo[a],
                 box[7 * me + 3 + static_cast<std::size_t>(a)] = hi[a];
  box[7 * me + 6] = rmax;
  c.sum_in_place(box);
  transforms_ =
      local.transforms.empty() ? std::vector<GhostTransform>{GhostTransform{}} : local.transforms;
  std::vector<Peer> all(p);
  const auto consider = [&](std::int32_t s, std::int32_t t) {
    const Vec3 y =
        transforms_[static_cast<std::size_t>(t)].apply_point(x[static_cast<std::size_t>(s)]);
    const double rs = (1.0 + skin) * h[static_cast<std::size_t>(s)];
    for (std::size_t r = 0; r < p; ++r) {
      if (r == me) continue;
      const double* b = &box[7 * r];
      const double radius = rs + b[6];
      bool in = true;
      for (int a = 0; a < 3 && in; ++a) in = y[a] >= b[a] - radius && y[a] <= b[3 + a] + radius;
      if (in && dec) in = dec->may_be_near(y, static_cast<int>(r), radius);
      if (in) all[r].source.push_back(s), all[r].tindex.push_back(t);
    }
  };
  for (std::size_t i = 0; i < n; ++i) consider(static_cast<std::int32_t>(i), 0);
  for (std::size_t g = 0; g < local.size(); ++g)
    consider(local.source[g], local.transform_index[g]);
  std::vector<std::int64_t> cnt(p, 0);
  for (std::size_t r = 0; r < p; ++r) cnt[r] = static_cast<std::int64_t>(all[r].source.size());
  const std::vector<std::int64_t> in = alltoall(c, cnt);
  for (std::size_t r = 0; r < p; ++r) {
    if (cnt[r] == 0 && in[r] == 0) continue;
    all[r].rank = static_cast<int>(r);
    all[r].recv = static_cast<std::size_t>(in[r]);
    all[r].recv_at = n_recv_;
    n_recv_ += all[r].recv;
    n_send_ += all[r].source.size();
    peers_.push_back(static_cast<int>(r));
    p_.push_back(std::move(all[r]));
  }
}

void RemoteHalo::exchange(const Comm& c, ParticleStore& ps, std::span<const int> fields,
                          std::size_t first) const {
  if (!c.is_mpi()) return;
  const auto p = static_cast<std::size_t>(c.size());
  const std::size_t rb = row_bytes(ps, fields);
  // The buffers live with the plan: this runs at every halo point of every step.
  // Only this plan's peers may hold bytes (exchange_bytes sends every non-empty buffer).
  send_.resize(p), recv_.resize(p);
  for (std::size_t r = 0; r < p; ++r) send_[r].clear(), recv_[r].clear();
  for (const Peer& q : p_) {
    const auto r = static_cast<std::size_t>(q.rank);
    if (!q.source.empty()) ps.pack_rows(fields, q.source, transforms_, q.tindex, send_[r]);
    recv_[r].resize(q.recv * rb);
  }
  exchange_bytes(c, send_, recv_, 12);
  for (const Peer& q : p_)
    if (q.recv > 0)
      ps.unpack_rows(fields, first + q.recv_at, q.recv,
                     recv_[static_cast<std::size_t>(q.rank)].data());
}

}  // namespace csph::par
