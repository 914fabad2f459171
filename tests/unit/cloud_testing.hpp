#pragma once
// Helpers shared by the unit tests that build particle clouds by hand (test_hydro,
// test_pair_loop, test_solids, test_store_rows, test_summation, test_periodic_pairs,
// test_adaptive_h).
#include <random>
#include <vector>

#include "csph/neighbors/neighbor_list.hpp"
#include "csph/particles/store.hpp"

namespace csph::cloudtest {

// n random particles in the unit cube with two "materials" (an impedance contrast, every third
// particle heavy): position, velocity, mass, density, energy, pressure, sound speed, slope, floor
// and smoothing length.
inline void random_state(ParticleStore& ps, std::size_t n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> U(0, 1), V(-1, 1);
  ps.resize_owned(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool heavy = i % 3 == 0;
    ps[F::position][i] = {U(g), U(g), U(g)};
    ps[F::velocity][i] = {V(g), V(g), V(g)};
    ps[F::mass][i] = heavy ? 11.0 : 1.2;
    ps[F::density][i] = (heavy ? 11.0 : 1.2) * (1 + 0.2 * V(g));
    ps[F::specific_energy][i] = 3 + V(g);
    ps[F::pressure][i] = 5 + 4 * V(g);
    ps[F::sound_speed][i] = heavy ? 2.5 : 3.5 + V(g);
    ps[F::hugoniot_slope][i] = heavy ? 1.3 : 1.5;
    ps[F::pressure_floor][i] = -1e300;
    ps[F::smoothing_length][i] = 0.08 * (1 + 0.3 * U(g));
  }
}

// The half list of the owned particles over owned + ghosts with search radius h (so every pair
// inside the kernel support 2 h_ij is listed).
inline void list_within_h(const ParticleStore& ps, NeighborList& nl) {
  const auto h = ps[F::smoothing_length];
  const std::vector<double> r(h.begin(), h.begin() + static_cast<long>(ps.size()));
  build_neighbor_list(ps[F::position], r, ps.n_owned(), nl);
}

// An nx x ny x nz lattice at origin + (a dx, b dy, c dz), a outermost: rho 1, p 2, c 1, s 1.2, no
// tension floor, h = h_cell, the velocity v(x); and its half list within h.
template <class Velocity>
inline void lattice(ParticleStore& ps, NeighborList& nl, int nx, int ny, int nz, Vec3 d,
                    Vec3 origin, double h_cell, Velocity v) {
  ps.resize_owned(static_cast<std::size_t>(nx * ny * nz));
  std::size_t i = 0;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b)
      for (int c = 0; c < nz; ++c, ++i) {
        const Vec3 x{origin.x + a * d.x, origin.y + b * d.y, origin.z + c * d.z};
        ps[F::position][i] = x;
        ps[F::velocity][i] = v(x);
        ps[F::mass][i] = d.x * d.y * d.z;
        ps[F::density][i] = 1.0;
        ps[F::pressure][i] = 2.0;
        ps[F::sound_speed][i] = 1.0;
        ps[F::hugoniot_slope][i] = 1.2;
        ps[F::pressure_floor][i] = 0.0;
        ps[F::smoothing_length][i] = h_cell;
      }
  list_within_h(ps, nl);
}
}  // namespace csph::cloudtest
