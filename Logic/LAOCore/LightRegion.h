#pragma once
// The changed region of a re-light (docs/METHOD.md, "Re-lighting a region"): the voxels whose LAO light can
// differ between two set-ups of the same grid, rays and sampling that differ in their clip planes or their
// tables (LAO opacity, emission). LAO is local (Eq. 3-7): a voxel's light reads only the samples of its rays,
// within R of where they start (the voxel, or its projection onto the cut for a removed voxel beside it), so
// a voxel is in the region when a point whose classification changed lies within that reach. Conservative
// by construction; the tests check it against full passes.
#include "LAOCore/LAOSetup.h"
#include "LAOCore/Volume.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace lao {

class BlockPyramid;

// Per voxel (i fastest), 1 in the region. Sized to the grid.
using RegionMask = std::vector<std::uint8_t>;

// HU min and max of the voxels of each 16^3 block and the next voxel on each axis (the cells a sample in
// the block reads), made once per volume by the pass that re-lights it.
struct BlockBounds {
  static constexpr int kBlock = 16;
  glm::ivec3 blocks{0};
  std::vector<std::int16_t> lo, hi;
  explicit BlockBounds(const Volume& ct);
};

// The reach of a ray set in mm: R plus the farthest a ray can start from its voxel (a removed voxel beside
// the cut starts at its projection onto the kept region, within one voxel diagonal).
double regionReach(const LAOSetup& s);

// Voxels within the reach of the points the clip planes keep in one set-up and remove in the other (both in
// cropped mode; context mode has none). Exact per voxel for the ball of the reach against each plane pair.
std::size_t addClipRegion(const LAOSetup& before, const LAOSetup& after, RegionMask& region);

// Voxels within the reach of a cell (2x2x2 voxels) whose HU interval meets a table entry that changed
// (halfT or emission, read by linear interpolation: entry e changes samples in (e - 1, e + 1)); blocks are
// skipped by their bounds, cells tested per voxel, the reach applied as a box (conservative).
std::size_t addTableRegion(const Volume& ct, const BlockBounds& bounds, const LAOSetup& before,
                           const LAOSetup& after, RegionMask& region);

// The same for the packed layout, where the voxels may be released: blocks (with their neighbours, which
// the interblock interpolation blends) whose HU range meets a changed entry seed all their voxels. `extra`
// widens the reach (mm): points off the voxel grid are looked up at a voxel up to a diagonal away.
std::size_t addBlockTableRegion(const BlockPyramid& pyramid, const LAOSetup& before, const LAOSetup& after,
                                double extra, RegionMask& region);
// addClipRegion with the reach widened by `extra` mm.
std::size_t addClipRegion(const LAOSetup& before, const LAOSetup& after, double extra, RegionMask& region);

// Voxels whose visibility (visibleVoxels: the main TF's non-zero opacity in their window) differs.
std::size_t addChangedVisibility(const std::vector<std::uint8_t>& before,
                                 const std::vector<std::uint8_t>& after, RegionMask& region);

std::size_t regionCount(const RegionMask& region);

// Per block of the pyramid (BlockPyramid::blockIndex), 1 where a point of the block (a texel, or the block
// centre) can have a different light: for a GPU pass that lights every texel, its removed ones too (those
// within `removedReach` voxels, a box, of the kept region, at their projection onto the cut). Seeded by
// the voxel region of addClipRegion and addBlockTableRegion (one voxel diagonal wider, as the texels are
// off the grid) within one voxel of the block; after a clip change also every block within removedReach
// of a plane of either state; with planes, a block beside a plane also when a seeded block lies within
// two blocks (a removed texel's projection onto the cut is that close).
std::vector<std::uint8_t> changedBlocks(const BlockPyramid& pyramid, const LAOSetup& before,
                                        const LAOSetup& after, double removedReach);

} // namespace lao
