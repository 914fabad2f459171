#pragma once
// Probes: tracer probes follow the particle nearest to their position at t = 0 and record the
// requested fields in DIR/probes.csv (first column time_us, one column per field component).
// Interface probes (VISAR-like) follow the first layer of particles of one material at a planar
// interface, chosen at t = 0, and record the average of the fields over that layer.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "csph/parallel/comm.hpp"
#include "csph/particles/store.hpp"

namespace csph {

struct ProbeDef {
  std::string name;
  Vec3 position{};
  std::vector<int> fields;  // field-table indices
  double every = 0;
  // Interface probes (kind "interface"): material id >= 0, layer = particles of that material
  // with (x - position).n within layer_fraction * spacing of the smallest such distance >= 0,
  // and lateral distance from position <= radius.
  bool interface = false;
  int material = -1;
  Vec3 normal{1, 0, 0};
  double radius = 1e300;
  std::string where;  // the deck's "FILE:LINE:COL: probes.N", for messages
};

// Ids of the interface layer of `d` in `ps` (sorted); empty if no particle qualifies.
std::vector<std::int64_t> interface_layer(const ProbeDef& d, const ParticleStore& ps);

class ProbeSet {
 public:
  // Chooses the tracked particle of each probe (nearest owned particle to its position).
  void init(std::vector<ProbeDef> defs, const ParticleStore& ps);
  bool empty() const { return defs_.empty(); }
  std::string header() const;
  // Appends one row if any probe is due at time t (force: always). Distributed: collective; the
  // values come from the ranks that own the probes' particles, the root writes the row.
  void sample(double t, const ParticleStore& ps, std::ostream& out, bool force = false,
              const par::Comm& comm = par::Comm());
  // Tracked ids and last sample times, for checkpoints. load_state parses strictly (one entry
  // per probe of init(), nothing after) and throws InputError naming the probe.
  std::string save_state() const;
  void load_state(const std::string& s);

 private:
  static double component(const ParticleStore& ps, int f, std::size_t idx, int c);
  void tracer_sums(std::size_t p, const ParticleStore& ps, std::vector<double>& sum,
                   std::vector<double>& cnt) const;
  void layer_sums(std::size_t p, const ParticleStore& ps, std::vector<double>& sum,
                  std::vector<double>& cnt) const;
  std::vector<ProbeDef> defs_;
  std::vector<std::int64_t> ids_;
  std::vector<std::vector<std::int64_t>> layer_;  // interface probes: the layer's ids (sorted)
  std::vector<double> last_;
};

}  // namespace csph
