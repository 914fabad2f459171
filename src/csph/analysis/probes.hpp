#pragma once
// Probes: tracer probes follow the particle nearest to their position at t = 0 and record the
// requested fields in DIR/probes.csv (first column time_us, one column per field component).
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "csph/particles/store.hpp"

namespace csph {

struct ProbeDef {
  std::string name;
  Vec3 position{};
  std::vector<int> fields;  // field-table indices
  double every = 0;
};

class ProbeSet {
 public:
  // Chooses the tracked particle of each probe (nearest owned particle to its position).
  void init(std::vector<ProbeDef> defs, const ParticleStore& ps);
  bool empty() const { return defs_.empty(); }
  std::string header() const;
  // Appends one row if any probe is due at time t (force: always).
  void sample(double t, const ParticleStore& ps, std::ostream& out, bool force = false);
  // Tracked ids and last sample times, for checkpoints.
  std::string save_state() const;
  void load_state(const std::string& s);

 private:
  std::vector<ProbeDef> defs_;
  std::vector<std::int64_t> ids_;
  std::vector<double> last_;
};

}  // namespace csph
