#pragma once
// The work of the packed LAO fast method (PackedLAOMethod::Fast): which texels need light, and the
// interblock field their rays read, reconstructed on the CT grid only where they read it.
#include "LAOCore/LAOReference.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/PackedLAO.h"

#include <vector>

namespace lao {

struct PackedLAOPlan {
  PaddedField field; // interblock field, filled in the blocks of `reconstructed`
  // Texel rows (points 2^L voxels apart) and single points; rows of neighbouring blocks of one level are
  // joined, so the row kernel's per-sample work is shared by more points.
  std::vector<LAOReference::Run> runs;
  // The points in run order as (slot of the first, count): slots are atlas texels, or atlas size + block
  // for an unstored block; the points of a block row are consecutive texels of the atlas.
  std::vector<std::pair<std::size_t, int>> segments;
  std::vector<std::uint8_t> reconstructed; // per block: the field was reconstructed there
  // Light LOD: slots from atlas size + block count on are grid points, coarse[i].grid + (z * 9 + y) * 9 + x.
  std::vector<LightLODBlock> coarse;
  std::size_t gridPoints = 0;
};

// A texel needs light when some visible cell (a cell whose corner range has non-zero opacity: what the
// renderer can see) lies where the texel weighs in the interblock interpolation; the others keep 1, like
// the voxels the reference skips. Removed texels (cropped mode) within that reach of the kept region take
// the light of their projection onto the cut; farther ones are skipped.
PackedLAOPlan planPackedLAO(const PackedVolume& pv, const VolumeProperty& vp, const LAOSetup& setup,
                            LightLOD lightLOD = {});

} // namespace lao
