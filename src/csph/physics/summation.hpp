#pragma once
// REFERENCES: Monaghan, Rep. Prog. Phys. 68, 1703 (2005), Eq. 2.3 (density by kernel summation);
// docs/equations.md (E80); docs/verification.md (Sod shock tube: why the Sod deck uses it).
// Density by kernel summation over the half neighbour list (owned + ghosts, ghost positions
// current), with the pair kernel at h_ij = (h_i + h_j)/2 as in the pair loop:
//   rho_i = m_i W(0, h_i) + sum_j m_j W(r_ij, h_ij)
// Writes rho_i of the owned particles into `out` (size n_owned).
#include <vector>

#include "csph/kernels/kernels.hpp"
#include "csph/neighbors/neighbor_list.hpp"
#include "csph/particles/store.hpp"

namespace csph {

void compute_summation_density(const ParticleStore& ps, const NeighborList& nl,
                               kernels::KernelKind kernel, std::vector<double>& out);

}  // namespace csph
