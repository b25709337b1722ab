#pragma once
// Adaptive sampling over a packed multiresolution volume (docs/METHOD.md, "Adaptive sampling"). Sample
// positions are always on the base grid t_m = t0 + m * Delta; inside a block of level L the ray advances 2^L
// base steps, but never past the first base-grid position inside the next block, so a fine block after a
// coarse one is never skipped (Fig. 3's failure case). Each sample's extent s_i is half the steps on either
// side.
#include "LAOCore/PackedVolume.h"

#include <vector>

namespace lao {

struct AdaptiveSample {
  float t;      // distance from the ray origin (mm)
  float before; // half the step from the previous sample (0 for the first): Delta_{i-1} / 2
  float after;  // half the step to the next sample (0 for the last): Delta_i / 2
};

// Samples of the base grid t_m = t0 + m * delta, m = 0..steps (LAOSetup's a, Delta and M), of the ray
// o + t * dir, where o and dir are in voxel index units per mm (dirIndex = index-space change per mm).
// Extents s_i = before + after sum to steps * delta.
void adaptiveSamples(const PackedVolume& pv, const glm::vec3& o, const glm::vec3& dirIndex, float t0,
                     float delta, int steps, std::vector<AdaptiveSample>* out);

} // namespace lao
