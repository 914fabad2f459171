#pragma once
// Ghost generation for boundaries (symmetry planes and periodic faces): builds a HaloPlan of
// images of owned particles within `margin` of a boundary. Boundaries are applied in order to
// owned particles and to the images made so far, so edges and corners get their double and
// triple images; every image points at its owned source with a composed transform.
#include <span>
#include <vector>

#include "csph/particles/halo.hpp"
#include "csph/physics/boundary.hpp"

namespace csph {

// Moves owned particles that left a periodic box back in (x -> x -/+ L). Reflects particles that
// crossed a symmetry plane back (position and normal velocity).
void wrap_into_domain(std::span<const BoundarySpec> bounds, ParticleStore& ps);

void build_boundary_ghosts(std::span<const BoundarySpec> bounds, std::span<const Vec3> owned_x,
                           double margin, HaloPlan& plan);

// Per ghost of the plan: its owned source where the ghost is a pure translation of it (a periodic
// image, possibly composed), else -1 (a mirror image). The pair passes then evaluate a pair across
// a periodic face once (physics/thread_range.hpp, pair_partner).
std::vector<std::int32_t> periodic_image_sources(const HaloPlan& plan);

}  // namespace csph
