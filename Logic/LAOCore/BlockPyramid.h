#pragma once
// Flat multiresolution blocking (docs/METHOD.md, "Block pyramid"; Ljung et al.): the volume cut into
// 16^3 blocks, each kept at all levels 16^3, 8^3, 4^3, 2^3, 1^3, with the statistics LOD selection needs so
// that a TF change never re-reads the full-resolution voxels. Built once per volume.
#include "LAOCore/MultiresConstants.h"
#include "LAOCore/Volume.h"

#include <array>
#include <cstdint>
#include <vector>

namespace lao {

namespace multires {
constexpr int kBlockSize = LAO_BLOCK_SIZE;
constexpr int kLevels = LAO_LEVEL_COUNT;
constexpr int kCoarsestNonEmpty = LAO_COARSEST_NONEMPTY_LEVEL;
constexpr int kCellSize = LAO_CELL_SIZE;
constexpr int kEmptyLevel = LAO_EMPTY_LEVEL;
constexpr int kEmptyFlag = LAO_EMPTY_FLAG;
// Level values of the forward index: 0..4, kEmptyFlag | 0..4 (empty, stored), or kEmptyLevel (empty, not
// stored).
constexpr bool isEmptyLevel(int v) {
  return v == kEmptyLevel || (v & kEmptyFlag) != 0;
}
constexpr int storageLevel(int v) {
  return v == kEmptyLevel ? kEmptyLevel : (v & 15);
}
constexpr int kHistogramBins = 16; // per block, over the block's own [min, max]
static_assert(kBlockSize >> kCoarsestNonEmpty == kCellSize, "cells are the coarsest non-empty level");
static_assert(kBlockSize >> (kLevels - 1) == 1, "the last level is a single sample");
constexpr int samplesPerEdge(int level) {
  return kBlockSize >> level;
}
// Distance in voxels between a level's samples; an empty block that is not stored (kEmptyLevel) stands for
// one constant, as the last level.
constexpr float sampleSpacing(int level) {
  return static_cast<float>(kBlockSize) / samplesPerEdge(level == kEmptyLevel ? kLevels - 1 : level);
}
} // namespace multires

class BlockPyramid {
public:
  // Edge blocks are padded logically: voxels past the volume repeat the last voxel. Level 0 is not copied:
  // it is read from ct, which must outlive the pyramid (the levels below add 1/7 of the volume's bytes).
  explicit BlockPyramid(const Volume& ct);

  const Geometry& geometry() const { return geometry_; }
  const glm::ivec3& blockCounts() const { return blocks_; }
  int blockCount() const { return blocks_.x * blocks_.y * blocks_.z; }
  int blockIndex(const glm::ivec3& b) const { return (b.z * blocks_.y + b.y) * blocks_.x + b.x; }
  glm::ivec3 blockCoord(int index) const;

  // Samples of one block at level L in 1..4, x fastest; sample s covers voxels [s * 2^L, (s+1) * 2^L) of
  // the block and holds their mean (rounded).
  const std::int16_t* level(int block, int level) const;
  // The (16 >> L)^3 samples of any level, level 0 (the padded voxels) included, into out.
  void copyLevel(int block, int level, std::int16_t* out) const;
  std::int16_t minimum(int block) const { return stats_[block].min; }
  std::int16_t maximum(int block) const { return stats_[block].max; }
  // Joint histogram of (full-resolution voxel, its level-L sample) over kHistogramBins bins spanning the
  // block's [min, max]: counts[L - 1][fullBin * bins + levelBin], L = 1..4. Bin centres: binValue().
  const std::uint16_t* jointHistogram(int block, int level) const;
  double binValue(int block, int bin) const;
  // Number of real (not padded) voxels of the block.
  int voxelCount(int block) const { return stats_[block].voxels; }

  // Drops the samples and histograms (and the reference to the CT): geometry, blocks and min/max stay, so
  // what was packed from the pyramid keeps working, but nothing can be selected or packed from it again.
  void releaseData();
  bool released() const { return ct_ == nullptr; }
  std::size_t bytes() const; // what the pyramid holds beyond the CT

private:
  struct Stats {
    std::int16_t min = 0, max = 0;
    int voxels = 0;
  };
  Geometry geometry_;
  const Volume* ct_;
  glm::ivec3 blocks_{0};
  std::vector<std::int16_t> data_; // per block: levels 1-4 back to back (585 samples)
  std::vector<Stats> stats_;
  std::vector<std::uint16_t> joint_; // per block: 4 levels x bins^2
};

} // namespace lao
