#pragma once
// TF-driven level-of-detail selection under a memory budget (docs/METHOD.md, "LOD selection"; ours,
// after Ljung et al.): a block's significance is the TF-domain error of each level, estimated from its
// joint histograms; the budget goes greedily to the best error reduction per byte. Redone on every main TF
// change and on absorption or emission changes that alter the significance, not on clip changes; never
// reads the full-resolution voxels.
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/VolumeProperty.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lao {

struct LODSettings {
  // Bytes the packed data may use: CT atlas (int16) plus LAO light atlas (RGBA16F) = 10 bytes per texel.
  // 0 = no limit (every non-empty block at minLevel).
  std::size_t budgetBytes = 0;
  int minLevel = 0;                           // finest level a non-empty block may get
  int maxLevel = multires::kCoarsestNonEmpty; // coarsest level a non-empty block may get (<= 2)
  // Level of empty blocks (0..4), or kEmptyLevel to leave them out of the atlas (a constant instead). The
  // default 4^3 keeps the field next to visible tissue close to the data at a cost of 64 texels a block.
  int emptyLevel = multires::kCoarsestNonEmpty;
  static constexpr std::size_t kBytesPerTexel = 2 + 8;
  void validate() const;
};

struct LODSelection {
  std::vector<std::uint8_t> level; // per block: 0..4, or multires::kEmptyLevel
  std::size_t texels = 0;          // atlas texels of the selected levels
  std::size_t bytes = 0;           // texels * kBytesPerTexel
  std::size_t fullBytes = 0;       // every block at level 0
  double reduction = 1.0;          // fullBytes / bytes
  double error = 0.0;              // estimated mean squared opacity error per voxel of the choice
  std::array<int, multires::kLevels + 1> histogram{}; // blocks per level 0..4, then empty blocks
};

// Opacity that decides significance: max of the main TF, the absorption TF (when enabled) and 1 where the
// emission TF is non-zero, so tissue that only occludes or only glows in the LAO pass is kept.
std::vector<float> significanceTable(const VolumeProperty& vp, const LAOParameters& p, int lo, int hi);

LODSelection selectLOD(const BlockPyramid& pyramid, const VolumeProperty& vp, const LAOParameters& p,
                       const LODSettings& settings);

// Light LOD of the packed LAO fast method (PackedLAO.h). The incident light is an integral over R (Eq. 6-7),
// so where the absorption barely varies it is smooth even where the CT needs full resolution. A 16^3 block
// whose LAO opacity (and emission) varies by at most `contrast` over its [min, max] gets light traced on
// every second voxel (a 9^3 grid reaching the next block's first plane) and interpolated trilinearly into its
// texels; other blocks, and blocks touching the far volume faces, trace every texel. Negative contrast: off.
struct LightLOD {
  double contrast = -1.0;
  bool on() const { return contrast >= 0.0; }
};

} // namespace lao
