#include "LAOCore/BlockPyramid.h"

#include "LAOCore/Parallel.h"

#include <algorithm>
#include <cmath>

namespace lao {

using namespace multires;

namespace {
constexpr int cube(int n) {
  return n * n * n;
}
constexpr int kFullSamples = cube(kBlockSize);
// Offset of a level (1..4) in a block's stored samples.
constexpr int levelOffset(int level) {
  int n = 0;
  for (int l = 1; l < level; ++l) n += cube(samplesPerEdge(l));
  return n;
}
constexpr int kBlockSamples = levelOffset(kLevels); // levels 1..4
constexpr int kJoint = kHistogramBins * kHistogramBins;
} // namespace

BlockPyramid::BlockPyramid(const Volume& ct) : geometry_(ct.geometry), ct_(&ct) {
  const glm::ivec3 d = ct.dims();
  if (d.x < 1 || d.y < 1 || d.z < 1 || ct.voxels.size() != ct.geometry.voxelCount())
    throw Error(
        cat("block pyramid: volume of ", d.x, "x", d.y, "x", d.z, " with ", ct.voxels.size(), " voxels"));
  allocate();
  for (int bz = 0; bz < blocks_.z; ++bz)
    buildRow(bz, [&](int b, std::int16_t* full) { copyLevel(b, 0, full); });
}

BlockPyramid::BlockPyramid(std::shared_ptr<const VolumeSource> source, std::size_t maxBytes)
    : geometry_(source->geometry()), source_(std::move(source)) {
  geometry_.validate(source_->describe().c_str());
  allocate();
  const glm::ivec3 d = geometry_.dims;
  const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
  std::vector<std::int16_t> slab(plane * kBlockSize);
  for (int bz = 0; bz < blocks_.z; ++bz) { // one block row of slices at a time, read once
    const int z0 = bz * kBlockSize, slices = std::min(kBlockSize, d.z - z0);
    source_->readSlices(z0, z0 + slices, slab.data());
    buildRow(bz, [&](int b, std::int16_t* full) { copyFromSlab(b, slab.data(), z0, slices, full); });
    if (maxBytes != std::numeric_limits<std::size_t>::max() && bytes() + slab.size() * 2 > maxBytes)
      throw Error(cat(source_->describe(), ": its block pyramid needs more than the ", maxBytes / 1048576,
                      " MiB left by the memory limit (", (bytes() + slab.size() * 2) / 1048576, " MiB after ",
                      bz + 1, " of ", blocks_.z, " block rows)"));
  }
}

void BlockPyramid::allocate() {
  blocks_ = (geometry_.dims + kBlockSize - 1) / kBlockSize;
  stats_.resize(blockCount());
  slot_.assign(blockCount(), -1);
  rows_.resize(blocks_.z);
}

// A block row: the statistics of every block, then its samples and histograms where it is not uniform (a
// uniform block's are the same for every block of its value and voxel count: one shared copy each).
void BlockPyramid::buildRow(int bz, const std::function<void(int, std::int16_t*)>& fetch) {
  const int row = blocks_.x * blocks_.y, first = bz * row;
  parallelFor(row, defaultThreadCount(), nullptr, [&](long i) {
    std::int16_t full[kFullSamples];
    fetch(first + static_cast<int>(i), full);
    blockStats(first + static_cast<int>(i), full);
  });
  Row& r = rows_[bz];
  int stored = 0;
  for (int b = first; b < first + row; ++b) {
    const Stats& st = stats_[b];
    if (st.min != st.max) {
      slot_[b] = stored++;
      continue;
    }
    auto& samples = uniformLevels_[st.min];
    if (samples.empty()) samples.assign(kBlockSamples, st.min);
    auto& joint = uniformJoint_[st.voxels];
    if (joint.empty()) {
      joint.assign(static_cast<std::size_t>(kLevels - 1) * kJoint, 0);
      for (int l = 0; l < kLevels - 1; ++l)
        joint[static_cast<std::size_t>(l) * kJoint] = static_cast<std::uint16_t>(st.voxels);
    }
  }
  r.data.assign(static_cast<std::size_t>(stored) * kBlockSamples, 0);
  r.joint.assign(static_cast<std::size_t>(stored) * (kLevels - 1) * kJoint, 0);
  parallelFor(row, defaultThreadCount(), nullptr, [&](long i) {
    const int b = first + static_cast<int>(i);
    if (slot_[b] < 0) return;
    std::int16_t full[kFullSamples];
    fetch(b, full);
    buildBlock(b, full);
  });
}

void BlockPyramid::blockStats(int b, const std::int16_t* full) {
  const glm::ivec3 d = geometry_.dims, bc = blockCoord(b);
  Stats& st = stats_[b];
  st.min = 32767;
  st.max = -32768;
  st.voxels = 0;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y)
      for (int x = 0; x < kBlockSize; ++x) {
        const glm::ivec3 v = bc * kBlockSize + glm::ivec3(x, y, z);
        if (v.x >= d.x || v.y >= d.y || v.z >= d.z) continue;
        const std::int16_t h = full[(z * kBlockSize + y) * kBlockSize + x];
        st.min = std::min(st.min, h);
        st.max = std::max(st.max, h);
        ++st.voxels;
      }
}

void BlockPyramid::buildBlock(int b, const std::int16_t* full) {
  const glm::ivec3 d = geometry_.dims, bc = blockCoord(b);
  const Stats& st = stats_[b];
  // Each level is the mean of 2x2x2 samples of the one above (box filter), kept in float until rounding.
  std::vector<float> prev(full, full + kFullSamples), next;
  for (int l = 1; l < kLevels; ++l) {
    const int n = samplesPerEdge(l), m = 2 * n;
    next.assign(static_cast<std::size_t>(n) * n * n, 0.0f);
    std::int16_t* out =
        rows_[bc.z].data.data() + static_cast<std::size_t>(slot_[b]) * kBlockSamples + levelOffset(l);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          float s = 0.0f;
          for (int c = 0; c < 8; ++c)
            s += prev[((2 * z + (c >> 2)) * m + 2 * y + ((c >> 1) & 1)) * m + 2 * x + (c & 1)];
          next[(z * n + y) * n + x] = s / 8.0f;
          out[(z * n + y) * n + x] = static_cast<std::int16_t>(std::lround(s / 8.0f));
        }
    prev.swap(next);
  }
  // Joint histograms of (voxel, its sample at level L) over the real voxels.
  const double lo = st.min, span = std::max(1, st.max - st.min);
  auto bin = [&](int h) {
    return std::min(kHistogramBins - 1, static_cast<int>((h - lo) / span * kHistogramBins));
  };
  for (int l = 1; l < kLevels; ++l) {
    const int n = samplesPerEdge(l), f = kBlockSize / n;
    const std::int16_t* lev = level(b, l);
    std::uint16_t* J =
        rows_[bc.z].joint.data() + (static_cast<std::size_t>(slot_[b]) * (kLevels - 1) + (l - 1)) * kJoint;
    for (int z = 0; z < kBlockSize; ++z)
      for (int y = 0; y < kBlockSize; ++y)
        for (int x = 0; x < kBlockSize; ++x) {
          const glm::ivec3 v = bc * kBlockSize + glm::ivec3(x, y, z);
          if (v.x >= d.x || v.y >= d.y || v.z >= d.z) continue;
          const int s = lev[((z / f) * n + y / f) * n + x / f];
          ++J[bin(full[(z * kBlockSize + y) * kBlockSize + x]) * kHistogramBins + bin(s)];
        }
  }
}

void BlockPyramid::copyFromSlab(int block, const std::int16_t* slab, int z0, int slices,
                                std::int16_t* out) const {
  const glm::ivec3 d = geometry_.dims, o = blockCoord(block) * kBlockSize;
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y) {
      const int zz = std::min(o.z + z, d.z - 1) - z0, yy = std::min(o.y + y, d.y - 1);
      if (zz < 0 || zz >= slices) throw Error("block pyramid: a slab without the block's slices");
      const std::int16_t* row = slab + (static_cast<std::size_t>(zz) * d.y + yy) * d.x;
      for (int x = 0; x < kBlockSize; ++x) *out++ = row[std::min(o.x + x, d.x - 1)];
    }
}

void BlockPyramid::forEachFullBlock(const std::vector<std::uint8_t>& wanted,
                                    const std::function<void(int, const std::int16_t*)>& fn) const {
  if (released()) throw Error("block pyramid: its data was released after packing");
  std::int16_t full[kFullSamples];
  const int row = blocks_.x * blocks_.y;
  if (!source_) {
    for (int b = 0; b < blockCount(); ++b)
      if (wanted[static_cast<std::size_t>(b)]) copyLevel(b, 0, full), fn(b, full);
    return;
  }
  const glm::ivec3 d = geometry_.dims;
  std::vector<std::int16_t> slab;
  for (int bz = 0; bz < blocks_.z; ++bz) {
    const auto first = wanted.begin() + static_cast<std::ptrdiff_t>(bz) * row;
    if (std::find(first, first + row, std::uint8_t(1)) == first + row) continue; // nothing read here
    const int z0 = bz * kBlockSize, slices = std::min(kBlockSize, d.z - z0);
    slab.resize(static_cast<std::size_t>(d.x) * d.y * slices);
    source_->readSlices(z0, z0 + slices, slab.data());
    for (int b = bz * row; b < (bz + 1) * row; ++b)
      if (wanted[static_cast<std::size_t>(b)]) copyFromSlab(b, slab.data(), z0, slices, full), fn(b, full);
  }
}

glm::ivec3 BlockPyramid::blockCoord(int i) const {
  return {i % blocks_.x, (i / blocks_.x) % blocks_.y, i / (blocks_.x * blocks_.y)};
}

void BlockPyramid::releaseData() {
  std::vector<Row>().swap(rows_);
  uniformLevels_.clear();
  uniformJoint_.clear();
  ct_ = nullptr;
  source_.reset();
}

std::size_t BlockPyramid::bytes() const {
  std::size_t n = stats_.size() * sizeof(Stats) + slot_.size() * sizeof(slot_[0]);
  for (const Row& r : rows_) n += r.data.size() * sizeof(r.data[0]) + r.joint.size() * sizeof(r.joint[0]);
  n += uniformLevels_.size() * kBlockSamples * sizeof(std::int16_t) +
       uniformJoint_.size() * (kLevels - 1) * kJoint * sizeof(std::uint16_t);
  return n;
}

const std::int16_t* BlockPyramid::level(int block, int level) const {
  if (level < 1 || level >= kLevels) throw Error(cat("block pyramid: level ", level, " is not stored"));
  if (released()) throw Error("block pyramid: its data was released after packing");
  const int slot = slot_[static_cast<std::size_t>(block)];
  if (slot < 0) return uniformLevels_.at(stats_[block].min).data() + levelOffset(level);
  return rows_[block / (blocks_.x * blocks_.y)].data.data() + static_cast<std::size_t>(slot) * kBlockSamples +
         levelOffset(level);
}

void BlockPyramid::copyLevel(int block, int level, std::int16_t* out) const {
  if (level > 0) {
    std::copy_n(this->level(block, level), cube(samplesPerEdge(level)), out);
    return;
  }
  if (released()) throw Error("block pyramid: its data was released after packing");
  const glm::ivec3 d = geometry_.dims, o = blockCoord(block) * kBlockSize;
  if (source_) { // the block's slices, then its voxels
    const int z0 = o.z, slices = std::min(kBlockSize, d.z - z0);
    std::vector<std::int16_t> slab(static_cast<std::size_t>(d.x) * d.y * slices);
    source_->readSlices(z0, z0 + slices, slab.data());
    copyFromSlab(block, slab.data(), z0, slices, out);
    return;
  }
  for (int z = 0; z < kBlockSize; ++z)
    for (int y = 0; y < kBlockSize; ++y) {
      const std::int16_t* row = &ct_->at(0, std::min(o.y + y, d.y - 1), std::min(o.z + z, d.z - 1));
      for (int x = 0; x < kBlockSize; ++x) *out++ = row[std::min(o.x + x, d.x - 1)];
    }
}

const std::uint16_t* BlockPyramid::jointHistogram(int block, int level) const {
  if (released()) throw Error("block pyramid: its data was released after packing");
  const int slot = slot_[static_cast<std::size_t>(block)];
  if (slot < 0)
    return uniformJoint_.at(stats_[block].voxels).data() + static_cast<std::size_t>(level - 1) * kJoint;
  return rows_[block / (blocks_.x * blocks_.y)].joint.data() +
         (static_cast<std::size_t>(slot) * (kLevels - 1) + (level - 1)) * kJoint;
}

double BlockPyramid::binValue(int block, int bin) const {
  const double lo = stats_[block].min, span = std::max(1, stats_[block].max - stats_[block].min);
  return std::min<double>(stats_[block].max, lo + (bin + 0.5) * span / kHistogramBins);
}

} // namespace lao
