// REFERENCES: shell-paper.txt Sec. III D, Eq. 19; physics-notes.md section 11 (body-fitted
// relaxation with a level-set surface term, SPHinXsys); docs/equations.md E81-E82;
// docs/packing.md.
// The relaxed bodies' points are moved together down the gradient of the kernel sum,
// step_i = kappa h^2 F_i with F_i = -sum_j V_j grad_i W_ij (E81): each particle moves away from
// where the kernel sum is high, so the sum flattens. Bodies that share a face are neighbours
// across it; where a body ends with nothing relaxed behind (a free face, a gap, a lattice body)
// the missing neighbours are supplied by the half-space integral of grad W beyond the face (E82),
// so the surface layer is not pushed out. Every particle is held at dx/2 inside each face of its
// body, so both layers at an interface sit dx/2 from the same surface. Images across symmetry
// and periodic planes are real neighbours. Forces are gathered per particle from a full list in
// a fixed order, so the result does not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "csph/core/interrupt.hpp"
#include "csph/neighbors/neighbor_list.hpp"
#include "csph/particles/halo.hpp"
#include "csph/physics/ghosts.hpp"
#include "csph/setup/packing.hpp"

namespace csph {

void full_neighbors(std::span<const Vec3> positions, std::size_t n_owned, double reach,
                    FullList& out) {
  const std::vector<double> radius(positions.size(), 0.5 * reach);
  NeighborList nl;
  build_neighbor_list(positions, radius, n_owned, nl);
  std::vector<std::int64_t> count(n_owned + 1, 0);
  for (std::size_t i = 0; i < n_owned; ++i)
    for (auto k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      ++count[i];
      const auto j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)]);
      if (j < n_owned) ++count[j];
    }
  out.offsets.assign(n_owned + 1, 0);
  for (std::size_t i = 0; i < n_owned; ++i) out.offsets[i + 1] = out.offsets[i] + count[i];
  out.index.resize(static_cast<std::size_t>(out.offsets[n_owned]));
  std::vector<std::int64_t> pos(out.offsets.begin(), out.offsets.end() - 1);
  for (std::size_t i = 0; i < n_owned; ++i)
    for (auto k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
      const std::int32_t j = nl.index[static_cast<std::size_t>(k)];
      out.index[static_cast<std::size_t>(pos[i]++)] = j;
      if (static_cast<std::size_t>(j) < n_owned)
        out.index[static_cast<std::size_t>(pos[static_cast<std::size_t>(j)]++)] =
            static_cast<std::int32_t>(i);
    }
}

namespace {

std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in [-1, 1), a function of (seed, particle, component) only.
double jitter(std::uint64_t seed, std::size_t i, int c) {
  const std::uint64_t z = splitmix(splitmix(seed) ^ splitmix(3 * i + static_cast<unsigned>(c)));
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
}

// E82: C(d) = 2 pi int_d^{2h} z W(z) dz, the push of the half-space beyond a face at distance d.
template <class Kn>
std::vector<double> face_table(double h, int n) {
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
  const double dz = 2 * h / n;
  auto f = [&](double z) { return 2 * std::numbers::pi * z * Kn::w(z, h); };
  for (int k = n - 1; k >= 0; --k) {
    const double a = k * dz, b = a + dz;
    c[static_cast<std::size_t>(k)] =
        c[static_cast<std::size_t>(k) + 1] + dz / 6 * (f(a) + 4 * f(0.5 * (a + b)) + f(b));
  }
  return c;
}

void project(const Region& g, double dx, Vec3& p) {
  for (int it = 0; it < 4; ++it) {
    bool moved = false;
    for (const auto& f : g.faces) {
      const double e = f.phi(p) + (f.imaged ? 0.25 : 0.5) * dx;
      if (e > 0) p -= e * f.normal(p), moved = true;
    }
    if (!moved) return;
  }
}

// Tuned on the quarter shell (docs/packing.md): 150 iterations bring the rms step to ~2e-3 dx and
// the surface layers onto dx/2 to 0.02 dx; the heavy-ball term kMu halves the iterations of plain
// descent for the same layer offsets.
constexpr int kMaxIterations = 150;
constexpr double kTolerance = 5e-4;  // rms step per iteration, in spacings
constexpr double kKappa = 0.25;      // step = kKappa h^2 F (+ kMu times the last move)
constexpr double kMu = 0.8;
constexpr double kJitter = 0.1;  // start: lattice + uniform jitter of +-kJitter dx

// The other relaxed body behind face f at x, if any (then its particles are real neighbours and
// the face needs no E82 term).
bool shared_face(std::span<const RelaxBody> bodies, std::size_t self, const Surface& f,
                 const Vec3& x, double eps) {
  const Vec3 n = f.normal(x);
  const Vec3 q = x - (f.phi(x) - eps) * n;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (b != self && bodies[b].region->phi(q) < 0) return true;
  return false;
}

template <class Kn>
RelaxResult relax(std::span<const RelaxBody> bodies, std::span<const BoundarySpec> bounds,
                  std::uint64_t seed) {
  std::vector<Vec3> x;
  std::vector<std::uint32_t> body;
  double hmax = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const RelaxBody& rb = bodies[b];
    for (std::size_t i = 0; i < rb.x->size(); ++i) {
      const std::uint64_t s = splitmix(seed) ^ splitmix(0x5bd1e995ULL + b);
      Vec3 p =
          (*rb.x)[i] + (kJitter * rb.dx) * Vec3{jitter(s, i, 0), jitter(s, i, 1), jitter(s, i, 2)};
      project(*rb.region, rb.dx, p);
      x.push_back(p);
      body.push_back(static_cast<std::uint32_t>(b));
    }
    hmax = std::max(hmax, rb.h);
  }
  const std::size_t n = x.size();
  // Bodies that share a face (a point of one, stepped across its face, lies in the other) are
  // neighbours of each other; a gap, however thin, keeps them apart.
  const std::size_t nb = bodies.size();
  std::vector<char> touch(nb * nb, 0);
  for (std::size_t b = 0; b < nb; ++b) touch[b * nb + b] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = body[i];
    for (const auto& f : bodies[b].region->faces) {
      if (f.imaged || -f.phi(x[i]) >= bodies[b].dx) continue;
      const Vec3 q = x[i] - (f.phi(x[i]) - 1e-3 * bodies[b].dx) * f.normal(x[i]);
      for (std::size_t o = 0; o < nb; ++o)
        if (o != b && bodies[o].region->phi(q) < 0) touch[b * nb + o] = touch[o * nb + b] = 1;
    }
  }
  const double skin = 0.3 * hmax, reach = 2 * hmax + skin;
  const int nt = 512;
  std::vector<std::vector<double>> tables;
  std::vector<std::vector<const Surface*>> open(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    tables.push_back(face_table<Kn>(bodies[b].h, nt));
    for (const auto& f : bodies[b].region->faces)
      if (!f.imaged) open[b].push_back(&f);
  }
  auto face_push = [&](std::size_t b, double d) {
    const double h = bodies[b].h;
    if (d >= 2 * h) return 0.0;
    const double s = std::max(d, 0.0) / (2 * h) * nt;
    const auto k = std::min(static_cast<std::size_t>(s), static_cast<std::size_t>(nt - 1));
    const double t = s - static_cast<double>(k);
    return (1 - t) * tables[b][k] + t * tables[b][k + 1];
  };

  HaloPlan plan;
  FullList list;
  std::vector<Vec3> xa, xbuild, step(n), vel(n);
  std::vector<std::uint32_t> ba;
  std::vector<double> moved(n);
  auto place_ghosts = [&] {
    for (std::size_t k = 0; k < plan.size(); ++k)
      xa[n + k] = plan.transforms[static_cast<std::size_t>(plan.transform_index[k])].apply_point(
          x[static_cast<std::size_t>(plan.source[k])]);
  };
  auto rebuild = [&] {
    build_boundary_ghosts(bounds, x, reach, plan);
    xa.assign(x.begin(), x.end());
    xa.resize(n + plan.size());
    ba.assign(body.begin(), body.end());
    for (std::size_t k = 0; k < plan.size(); ++k)
      ba.push_back(body[static_cast<std::size_t>(plan.source[k])]);
    place_ghosts();
    full_neighbors(xa, n, reach, list);
    xbuild = x;
  };
  rebuild();
  RelaxResult res;
  for (int it = 0; it < kMaxIterations; ++it) {
    throw_if_interrupted("the packing relaxation");
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, norm2(x[i] - xbuild[i]));
    if (4 * worst > skin * skin)
      rebuild();
    else {
      std::copy(x.begin(), x.end(), xa.begin());
      place_ghosts();
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t b = body[i];
      const double hi = bodies[b].h, dx = bodies[b].dx;
      Vec3 F{};
      for (auto k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(list.index[static_cast<std::size_t>(k)]);
        if (!touch[b * nb + ba[j]]) continue;
        const Vec3 d = x[i] - xa[j];
        const RelaxBody& o = bodies[ba[j]];
        const double h = 0.5 * (hi + o.h), r2 = norm2(d);
        if (r2 > 0 && r2 < 4 * h * h) {
          const double r = std::sqrt(r2);
          F -= (o.dx * o.dx * o.dx * Kn::grad(r, h) / r) * d;
        }
      }
      for (const Surface* f : open[b]) {
        const double d = -f->phi(x[i]);
        if (d < 2 * hi && !shared_face(bodies, b, *f, x[i], 1e-3 * dx))
          F -= face_push(b, d) * f->normal(x[i]);
      }
      Vec3 s = kMu * vel[i] + (kKappa * hi * hi) * F;
      const double m = norm(s);
      if (m > 0.2 * dx) s = (0.2 * dx / m) * s;
      step[i] = s;
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 old = x[i];
      x[i] += step[i];
      project(*bodies[body[i]].region, bodies[body[i]].dx, x[i]);
      vel[i] = x[i] - old;
      moved[i] = norm2(x[i] - old) / (bodies[body[i]].dx * bodies[body[i]].dx);
    }
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += moved[i];
    res.iterations = it + 1;
    res.last_step = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    if (res.last_step < kTolerance) break;
  }
  for (std::size_t b = 0, i = 0; b < bodies.size(); ++b)
    for (auto& p : *bodies[b].x) p = x[i++];
  return res;
}

}  // namespace

RelaxResult relax_bodies(std::span<const RelaxBody> bodies, kernels::KernelKind kernel,
                         std::span<const BoundarySpec> bounds, std::uint64_t seed) {
  return kernels::dispatch(kernel,
                           [&](auto k) { return relax<decltype(k)>(bodies, bounds, seed); });
}

}  // namespace csph
