#pragma once
// Flat multiresolution blocking (docs/METHOD.md, "Block pyramid"; Ljung et al.): the volume cut into
// 16^3 blocks, each kept at all levels 16^3, 8^3, 4^3, 2^3, 1^3, with the statistics LOD selection needs so
// that a TF change never re-reads the full-resolution voxels. Built once per volume.
#include "LAOCore/MultiresConstants.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeSource.h"

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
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
  // Streamed: one pass over the source's slices, 16 at a time (a block row); level 0 is read from the
  // source again when it is needed (forEachFullBlock), so the source must outlive the pyramid. The same
  // samples, statistics and histograms as from the volume in memory.
  // What its samples and histograms take depends on the data (a uniform block's are shared), so it is
  // counted as the rows are read: past maxBytes it stops with lao::Error in one line, naming the source,
  // the limit and how far it got.
  explicit BlockPyramid(std::shared_ptr<const VolumeSource> source,
                        std::size_t maxBytes = std::numeric_limits<std::size_t>::max());

  const Geometry& geometry() const { return geometry_; }
  const glm::ivec3& blockCounts() const { return blocks_; }
  int blockCount() const { return blocks_.x * blocks_.y * blocks_.z; }
  int blockIndex(const glm::ivec3& b) const { return (b.z * blocks_.y + b.y) * blocks_.x + b.x; }
  glm::ivec3 blockCoord(int index) const;

  // Samples of one block at level L in 1..4, x fastest; sample s covers voxels [s * 2^L, (s+1) * 2^L) of
  // the block and holds their mean (rounded).
  const std::int16_t* level(int block, int level) const;
  // The (16 >> L)^3 samples of any level, level 0 (the padded voxels) included, into out; level 0 of a
  // streamed pyramid reads the source for each call (forEachFullBlock reads it a block row at a time).
  void copyLevel(int block, int level, std::int16_t* out) const;
  // fn(block, its 16^3 padded voxels) for every block flagged in `wanted` (per block), in block order.
  void forEachFullBlock(const std::vector<std::uint8_t>& wanted,
                        const std::function<void(int, const std::int16_t*)>& fn) const;
  bool streamed() const { return source_ != nullptr; }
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
  bool released() const { return ct_ == nullptr && !source_; }
  std::size_t bytes() const; // what the pyramid holds beyond the CT

private:
  struct Stats {
    std::int16_t min = 0, max = 0;
    int voxels = 0;
  };
  void allocate();
  void buildRow(int bz, const std::function<void(int, std::int16_t*)>& fetch); // fetch: a block's level 0
  void blockStats(int b, const std::int16_t* full);
  void buildBlock(int b, const std::int16_t* full); // levels 1-4 and histograms from level 0
  // Block row bz's padded voxels, from the slices [16 bz, 16 bz + 16) of `slab` (clamped at the edges).
  void copyFromSlab(int block, const std::int16_t* slab, int z0, int slices, std::int16_t* out) const;
  Geometry geometry_;
  const Volume* ct_ = nullptr;
  std::shared_ptr<const VolumeSource> source_;
  glm::ivec3 blocks_{0};
  // Per block row, its blocks that are not uniform (min < max), in order: levels 1-4 back to back (585
  // samples) and 4 joint histograms (levels x bins^2). A uniform block (air, padding) shares the samples
  // of its value and the histograms of its voxel count: on CT most blocks are, and they cost nothing.
  struct Row {
    std::vector<std::int16_t> data;
    std::vector<std::uint16_t> joint;
  };
  std::vector<Row> rows_;
  std::vector<std::int32_t> slot_; // per block: its place in its row, or -1 (uniform)
  std::map<std::int16_t, std::vector<std::int16_t>> uniformLevels_;
  std::map<int, std::vector<std::uint16_t>> uniformJoint_;
  std::vector<Stats> stats_;
};

} // namespace lao
