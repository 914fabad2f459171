#pragma once
// REFERENCES: physics-notes section 9 (VD3: Egorova, Dyachkov, Parshikov, Zhakhovsky, CPC 234,
// 112, 2019, as read from the MDcraft and zephyr implementations); shell paper Sec. III D;
// docs/parallel.md; docs/equations.md E120-E124.
//
// Which rank owns which part of space. One interface, two policies chosen by the deck
// ([parallel] decomposition): "static", a recursive coordinate bisection by particle counts
// computed once at start-up, and "vd3", Voronoi cells of one generator per rank that move toward
// their more loaded neighbours at each rebuild. The owner of a point is a pure function of the
// decomposition's state, and that state is the same on every rank.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "csph/core/vec3.hpp"
#include "csph/parallel/comm.hpp"

namespace csph::par {

struct DecompositionOptions {
  std::string policy = "vd3";      // "vd3" | "static"
  std::string load = "time";       // "time": measured compute seconds; "count": owned particles
  int prebalance_iterations = 30;  // VD3 iterations on particle counts before the first step
  int balance_iterations = 1;      // VD3 iterations at each neighbour-list rebuild
  double xi = 0.2;                 // shift gain (E121)
  double i0 = 0.01;                // imbalance scale of f(I) = I / (I + I0) (E121)
  double sigma = 0.25;             // centroidal relaxation weight (E122)
};

class Decomposition {
 public:
  virtual ~Decomposition() = default;
  virtual std::string name() const = 0;
  // Start-up: every rank holds all particles `x` (the same on every rank); sets the partition
  // from the particle counts (prebalancing for VD3). No communication.
  virtual void initialize(std::span<const Vec3> x, double search_radius) = 0;
  // At a rebuild: this rank's owned positions and its load (seconds or count). Collective.
  virtual void rebalance(const Comm& c, std::span<const Vec3> owned_x, double load,
                         double search_radius) = 0;
  virtual int owner(const Vec3& x) const = 0;
  // False only if y is certainly farther than rs from every point `rank` owns (narrows the
  // halo; the default knows nothing).
  virtual bool may_be_near(const Vec3& /*y*/, int /*rank*/, double /*rs*/) const { return true; }
  int ranks() const { return ranks_; }

 protected:
  explicit Decomposition(int ranks) : ranks_(ranks) {}
  int ranks_;
};

std::unique_ptr<Decomposition> make_decomposition(const DecompositionOptions& opt, int ranks);

// Static recursive coordinate bisection (RCB) by counts: the ranks [r0, r1) split into
// floor(n/2) and the rest, the particles at the matching count quantile of the longest axis of
// their bounding box.
class RcbDecomposition final : public Decomposition {
 public:
  explicit RcbDecomposition(int ranks) : Decomposition(ranks) {}
  std::string name() const override { return "static"; }
  void initialize(std::span<const Vec3> x, double search_radius) override;
  void rebalance(const Comm&, std::span<const Vec3>, double, double) override {}
  int owner(const Vec3& x) const override;
  // The particle centroid of each part (VD3 starts from them).
  std::vector<Vec3> centroids(std::span<const Vec3> x) const;

 private:
  struct Node {
    int axis = -1;  // -1: leaf
    double cut = 0;
    int left = -1, right = -1, rank = 0;
  };
  int build(std::vector<Vec3>& pts, std::size_t b, std::size_t e, int r0, int r1);
  std::vector<Node> nodes_;
};

// VD3: owner = nearest generator (E120); generators shift toward more loaded Voronoi neighbours
// (E121) with centroidal relaxation (E122).
class Vd3Decomposition final : public Decomposition {
 public:
  Vd3Decomposition(int ranks, const DecompositionOptions& opt) : Decomposition(ranks), opt_(opt) {}
  std::string name() const override { return "vd3"; }
  void initialize(std::span<const Vec3> x, double search_radius) override;
  void rebalance(const Comm& c, std::span<const Vec3> owned_x, double load,
                 double search_radius) override;
  int owner(const Vec3& x) const override;
  // y is within rs of the cell of `rank` only if it is within rs of each of the cell's
  // bisector half-spaces (E120).
  bool may_be_near(const Vec3& y, int rank, double rs) const override;

  const std::vector<Vec3>& generators() const { return g_; }
  void set_generators(std::vector<Vec3> g) { g_ = std::move(g); }

  // Per-rank sums one iteration needs: load, particle count, position sum, and the neighbour
  // flags (row i: the ranks j whose bisector with i lies within the search radius of one of
  // i's particles). Adds this rank's (or, at start-up, every rank's) particles.
  struct Sums {
    std::vector<double> load, count, sum_x;  // P, P, 3P
    std::vector<double> near;                // P * P
  };
  Sums make_sums() const;
  void add_particles(Sums& s, int rank, std::span<const Vec3> x, double search_radius) const;
  // One VD3 step from the (all-reduced) sums: the same new generators on every rank.
  void step(const Sums& s);

 private:
  DecompositionOptions opt_;
  std::vector<Vec3> g_;
};

}  // namespace csph::par
