#pragma once
// REFERENCES: physics-notes.md section 2 (contact-SPH equations, pair notation, conservation);
// Parshikov & Medin, J. Comput. Phys. 180, 358 (2002); docs/equations.md (E30-E33).
// For every pair (i, j) of the half list, with e = (x_j - x_i)/r, gW = |dW/dr(r, h_ij)|,
// h_ij = (h_i + h_j)/2 and the contact solution (u*, P*) of the 1-D Riemann problem along e:
//   drho_i/dt += 2 rho_i (m_j/rho_j) (u_L - u*) gW                        (E30)
//   dv_i/dt   += -2 m_j P*/(rho_i rho_j) gW e                             (E31)
//   de_i/dt   += 2 m_j P*/(rho_i rho_j) (u_L - u*) gW                     (E32)
// and the mirrored terms for j, so momentum and energy are conserved pair by pair.
#include <cstdint>
#include <span>
#include <vector>

#include "csph/contact/riemann.hpp"
#include "csph/kernels/kernels.hpp"
#include "csph/neighbors/neighbor_list.hpp"
#include "csph/particles/store.hpp"
#include "csph/physics/thread_range.hpp"

namespace csph {

struct PairOptions {
  kernels::KernelKind kernel = kernels::KernelKind::wendland_c2;
  contact::SolverKind solver = contact::SolverKind::dukowicz;
  bool reconstruct = false;  // needs pressure_gradient and strain_rate (physics/gradients.hpp)
  bool correct = false;      // kernel-gradient correction, needs kernel_correction (gradients.hpp)
  // Shear modulus per material id (GPa; 0 = no strength). A pair with G > 0 on a side takes the
  // solid branch (E54-E57): needs deviatoric_stress, strain_rate and spin (gradients.hpp).
  std::vector<double> shear_modulus;
  bool mean_continuity = false;  // continuity with the pair-mean velocity instead of u* (E47)
  // Continuity of fluid pairs with each side's own M^-1 e instead of the pair's G (E37b; acts only
  // with `correct`). The momentum and energy terms keep G, so conservation is unchanged.
  bool own_continuity_gradient = false;
};

struct PairStats {
  std::int64_t interacting_pairs = 0;  // pairs inside the kernel support this evaluation
};

// Per particle (owned and ghost), computed once per pair pass instead of once per pair; each entry
// is the expression the pair formulas use, so the results are those of the per-pair evaluation.
struct PairSideConst {
  double c3 = 0;                // c / 3 (reconstruction switch, E36)
  contact::DukowiczSide duk{};  // c/(2s), rho c^2/(4s), rho s (E20-E24)
  double g = 0;                 // shear modulus of the particle's material (0: no strength)
  double zs = 0;                // shear impedance sqrt(G rho) (E55)
};

// Per-thread accumulation buffers, kept between calls to avoid reallocation.
struct PairWorkspace {
  // Per thread: 6 (pair loop) or 18 (gradients) doubles per particle of the slab [end, hi) beyond
  // its own block; the block itself accumulates in the output columns.
  std::vector<std::vector<double>> buf;
  std::vector<ThreadRange> range;               // per thread, set by the last pass
  std::vector<std::vector<std::int32_t>> cand;  // per thread: a row's entries inside the support
  std::vector<PairSideConst> side;              // pair loop: per particle, owned and ghosts

  // Before the parallel region of a pass: one buffer, range and candidate list per thread.
  void prepare(int nt) {
    const auto T = static_cast<std::size_t>(nt);
    buf.resize(T), cand.resize(T);
    range.assign(T, ThreadRange{});
  }
  // Inside it: thread t's static block and slab for this pass (kept in range[t]), its slab
  // buffer zeroed with `stride` doubles per particle of [end, hi).
  ThreadRange begin_pass(const NeighborList& nl, std::size_t n, const ImageMap& img,
                         std::size_t stride, int t, int nt) {
    const ThreadRange tr = thread_range(nl, n, nt, t, img);
    range[static_cast<std::size_t>(t)] = tr;
    buf[static_cast<std::size_t>(t)].assign(stride * (tr.hi - tr.end), 0.0);
    return tr;
  }
  // After it: thread t's slab row of particle i, or nullptr where t's slab does not cover i (a
  // buffer not covering i holds exact zeros there, so skipping it leaves every sum bitwise).
  const double* slab_row(int t, std::size_t i, std::size_t stride) const {
    const ThreadRange& tr = range[static_cast<std::size_t>(t)];
    if (i < tr.end || i >= tr.hi) return nullptr;
    return &buf[static_cast<std::size_t>(t)][stride * (i - tr.end)];
  }
};

// Computes acceleration, density_rate, energy_rate and signal_speed for the owned particles from
// the cached state of owned and ghost particles. Reads: position, velocity, mass, density,
// pressure, sound_speed, hugoniot_slope, pressure_floor, smoothing_length, and with
// reconstruct pressure_gradient and strain_rate. image_source (optional, thread_range.hpp): per
// ghost the owned source of a periodic (translated) image, else -1; with it a pair across a
// periodic face is evaluated once instead of once from each side, and counted once.
PairStats compute_pair_rates(ParticleStore& ps, const NeighborList& nl, const PairOptions& opt,
                             PairWorkspace& ws, const ImageMap& image_source = {});

}  // namespace csph
