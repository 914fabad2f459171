#pragma once
// REFERENCES: docs/equations.md (E113); docs/verification.md ("One default scheme").
// Volume consistency of the continuity density (run.volume_consistency = alpha > 0).
//
// The continuity density (E30) carries no memory of where the particles are, and at a shock the
// Riemann continuity leaves it a few per cent below the density of the particle arrangement
// (E47, E108). The kernel sum of the particle volumes V_j = m_j / rho_j,
//   S_i = V_i W(0, h_i) + sum_j V_j W(r_ij, h_ij),                                        (E113a)
// measures that consistency: it does not depend on the density, so it is the same across a
// material contact, and with h = h_factor (m/rho)^(1/3) it does not change when a lattice is
// compressed, but it rises with the volumes' excess over the arrangement. Where the support is
// full (no particle within it at a free surface, where G_j = h_j |sum_k V_k grad_j W_jk| is
// large), the density is relaxed towards the particle's own reference sum S_i^0 (its kernel sum the
// first time its support was full):
//   rho_i <- rho_i (S_i / S_i^0)^theta_i,   theta_i = min(1, alpha dt c_i / h_i).          (E113b)
// Mass, momentum and specific energy are untouched, so the conservation figures are too.
// Simulation::step leaves out the materials with a strength model (E113: the Taylor bar).
// With run.h_adapt, every h here is the unscaled h / s (E116a): the reference S_i^0 and the sums
// after it measure the arrangement with the same support (ghosts carry s for it).
#include <cstdint>
#include <span>
#include <vector>

#include "csph/kernels/kernels.hpp"
#include "csph/neighbors/neighbor_list.hpp"
#include "csph/particles/store.hpp"

namespace csph {

// A particle is at a free surface where G >= kFreeSurface. On a cubic lattice with the Wendland
// kernel at h_factor 1.2 a flat free surface gives 0.58, the layer below it 0.01, the interior 0;
// the particles at the front of the planar detonation reach about 0.1 (the volume jumps there).
// The support of a particle is full where neither it nor any particle within its support is at a
// free surface (E113): the layers below a surface see its particles, and their S follows the
// surface's motion.
inline constexpr double kFreeSurface = 0.3;

// S_i (E113a) of the owned particles into S, G_i into F::support_measure (owned rows), over the
// half neighbour list (owned + ghosts with current position, smoothing length, mass and density),
// the pair kernel at h_ij = (h_i + h_j)/2.
void compute_kernel_sums(ParticleStore& ps, const NeighborList& nl, kernels::KernelKind kernel,
                         std::vector<double>& S);

// full[i] = 1 where owned particle i and every particle within its support (owned or ghost; the
// ghosts' F::support_measure copied from their sources) have G < kFreeSurface.
void mark_full_support(const ParticleStore& ps, const NeighborList& nl,
                       std::vector<std::uint8_t>& full);

// The factor of E113b for one particle: (S / S0)^theta; 1 where S0 is not set (<= 0).
double volume_consistency_factor(double S, double S0, double theta);

// E113b on the owned particles with full support: sets the reference F::volume_reference the
// first time, relaxes the density after that. Returns the largest |factor - 1| applied.
double relax_volume_consistency(ParticleStore& ps, std::span<const double> S,
                                std::span<const std::uint8_t> full, double dt, double alpha);

}  // namespace csph
