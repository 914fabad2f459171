#pragma once
// REFERENCES: physics-notes.md section 6 (reconstruction at the contact, kernel-gradient
// correction); docs/equations.md (E34).
// Corrected SPH gradients of pressure and velocity for every owned particle:
//   M_i   = sum_j V_j r_ij |W'| e (x) e                    (moment matrix, = I in the continuum)
//   grad p_i = M_i^-1 sum_j V_j (p_j - p_i) |W'| e             (exact for linear fields)
//   L_i   = [sum_j V_j (v_j - v_i) (x) |W'| e] M_i^-1         (L_ab = d v_a / d x_b)
// with V_j = m_j / rho_j and gW at h_ij = (h_i + h_j)/2. Where M is ill-conditioned (free
// surfaces, isolated particles) the uncorrected sums are used. Writes kernel_correction,
// pressure_gradient, strain_rate = sym(L), where the store has it (strength runs) spin (axial
// vector of skew(L)) and, where the store has it (run.h_adapt), moment_shape = the E115 shape of
// M. Without a spin column the owned rows of acceleration serve as scratch and
// are left holding garbage: compute_pair_rates, which follows, overwrites them. image_source as
// for compute_pair_rates: a pair across a periodic face is evaluated once.
#include <cstdint>
#include <span>

#include "csph/neighbors/neighbor_list.hpp"
#include "csph/physics/pair_loop.hpp"

namespace csph {

void compute_gradients(ParticleStore& ps, const NeighborList& nl, kernels::KernelKind kernel,
                       PairWorkspace& ws, const ImageMap& image_source = {});

}  // namespace csph
