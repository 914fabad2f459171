#pragma once
// REFERENCES: physics-notes section 9 (VD3 steps 5, 6: migration, halo); docs/parallel.md.
//
// Moving particles between ranks. Both operations pack whole field-table columns
// (ParticleStore::pack_rows), so a new field needs nothing here:
//   migrate: owned rows whose owner changed go to their new rank with every enabled column;
//   RemoteHalo: ghost rows of remote owned particles (and of their symmetry/periodic images)
//     within the search radius of this rank's owned particles, re-sent at every evaluation,
//     already transformed by the sender.
#include <cstdint>
#include <span>
#include <vector>

#include "csph/parallel/comm.hpp"
#include "csph/parallel/decomposition.hpp"
#include "csph/particles/halo.hpp"

namespace csph::par {

struct MigrationStats {
  std::int64_t sent = 0, received = 0;
};

// Sends owned row i to rank dest[i] (dest.size() == n_owned) and appends the rows received
// (in rank order, each rank's rows in their order). Drops ghosts. Collective.
MigrationStats migrate(const Comm& c, ParticleStore& ps, std::span<const int> dest);

class RemoteHalo {
 public:
  // The send lists: owned particle s, under the identity and under each transform the local
  // boundary plan applies to it, goes to every other rank A whose owned bounding box, expanded
  // by R_s + R_A, contains its image (R = (1 + skin) h, R_A the largest of A's owned particles:
  // the pair criterion of the list). Collective (boxes all-gathered, counts all-to-all).
  // `dec` (optional) narrows the boxes by Decomposition::may_be_near.
  void build(const Comm& c, const ParticleStore& ps, const HaloPlan& local, double skin,
             const Decomposition* dec = nullptr);
  void clear();
  std::size_t size() const { return n_recv_; }              // remote ghosts on this rank
  std::size_t sent() const { return n_send_; }              // rows this rank sends per exchange
  const std::vector<int>& peers() const { return peers_; }  // ranks exchanged with
  // Fills the remote ghost rows [first, first + size()) of `fields` (halo columns) by
  // non-blocking sends and receives. Collective among peers.
  void exchange(const Comm& c, ParticleStore& ps, std::span<const int> fields,
                std::size_t first) const;

 private:
  struct Peer {
    int rank = 0;
    std::vector<std::int32_t> source, tindex;  // what goes to it
    std::size_t recv = 0, recv_at = 0;         // what comes from it, where in the ghost section
  };
  std::vector<Peer> p_;
  std::vector<GhostTransform> transforms_;  // [0] identity, then the local plan's
  std::vector<int> peers_;
  std::size_t n_recv_ = 0, n_send_ = 0;
  mutable std::vector<std::vector<std::byte>> send_, recv_;  // exchange() buffers, reused
};

}  // namespace csph::par
