#pragma once
// The halo plan: which owned particle each ghost copies, and under which rigid transform. The
// same plan form serves symmetry planes (reflections), periodic boxes (translations) and, with
// remote sources, MPI neighbours.
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "csph/particles/store.hpp"

namespace csph {

struct HaloPlan {
  std::vector<std::int32_t> source;           // owned index per ghost
  std::vector<std::int32_t> transform_index;  // into transforms, per ghost
  std::vector<GhostTransform> transforms;

  std::size_t size() const { return source.size(); }
  void clear() {
    source.clear();
    transform_index.clear();
    transforms.clear();
  }
  // Copies every halo field of the sources into the ghost section of `ps` (resized to match).
  void apply(ParticleStore& ps) const {
    if (ps.n_ghost() != source.size()) ps.resize_ghosts(source.size());
    ps.fill_ghosts(source, transforms, transform_index);
  }
  // Only the listed fields (e.g. gradients computed after the first halo exchange).
  void apply(ParticleStore& ps, std::initializer_list<int> fields) const {
    ps.fill_ghosts(source, transforms, transform_index, fields);
  }
};

}  // namespace csph
