#pragma once
// LAO on a part of a volume (a distributed rank's piece, a streamed slab): a voxel's light reads only what
// lies within R of it (Eq. 3-7), sampled trilinearly, so a box grown by haloVoxels() on every side holds all
// its rays read, and the part's own voxels get the whole volume's light (docs/paraview.md).
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Volume.h"

#include <glm/glm.hpp>

#include <array>

namespace lao {

// An index box [lo, hi] (inclusive, as VTK's extents) on a grid.
struct IndexBox {
  glm::ivec3 lo{0}, hi{-1};
  glm::ivec3 dims() const { return hi - lo + glm::ivec3(1); }
  bool empty() const { return glm::any(glm::lessThan(hi, lo)); }
  std::size_t voxelCount() const;
  IndexBox grown(const glm::ivec3& by, const IndexBox& within) const; // clamped to `within`
  std::array<int, 6> extent() const { return {lo.x, hi.x, lo.y, hi.y, lo.z, hi.z}; }
  static IndexBox fromExtent(const int e[6]) { return {{e[0], e[2], e[4]}, {e[1], e[3], e[5]}}; }
};

// Voxels per axis a piece must hold around its own: ceil(R / spacing_i) for the farthest sample (index
// offset R / spacing_i along axis i, whatever the ray's direction), + 1 for the trilinear cell it reads and
// the 3x3x3 neighbourhood that decides which voxels are traced (visibleVoxels).
glm::ivec3 haloVoxels(const Geometry& g, const LAOParameters& p);

// The voxels of `box` (indices of v) as a volume of their own: its origin is box.lo's position.
Volume extractBox(const Volume& v, const IndexBox& box);
// Voxel box.lo + (i, j, k) of a volume whose voxel 0 is at `from.lo`: the part of it in `box`.
LightVolume extractBox(const LightVolume& light, const IndexBox& from, const IndexBox& box);

} // namespace lao
