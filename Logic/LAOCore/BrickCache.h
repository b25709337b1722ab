#pragma once
// A voxel field on the CT grid stored only in chosen 16^3 blocks (the packed renderer's caches of the
// reconstructed CT and light, PackedLAO.h). Each stored block is a 17^3 brick: its own voxels and the first
// plane of the blocks above it along each axis, so a trilinear read needs one brick and gives exactly what
// a full grid holding the same voxels would. Reads whose base voxel lies in a block not stored give T{},
// as the zero-filled full grid it replaces; voxels of unstored blocks are never kept.
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/LargeBuffer.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lao {

template <typename T> class BrickCache {
public:
  static constexpr int kEdge = multires::kBlockSize + 1;
  static constexpr std::size_t kBrick = static_cast<std::size_t>(kEdge) * kEdge * kEdge;

  BrickCache() = default;
  // Stores the blocks whose mask entry is set (blocks of g in BlockPyramid order), all T{}.
  BrickCache(const Geometry& g, const std::vector<std::uint8_t>& mask)
      : dims_(g.dims), blocks_((g.dims + multires::kBlockSize - 1) / multires::kBlockSize) {
    slot_.assign(mask.size(), 0);
    std::uint32_t n = 0;
    for (std::size_t b = 0; b < mask.size(); ++b)
      if (mask[b]) slot_[b] = ++n; // slot 0: the brick of T{} every unstored block reads
    assignLarge(data_, (n + 1) * kBrick, T{});
  }
  static std::size_t bytesFor(std::size_t storedBlocks) { return (storedBlocks + 1) * kBrick * sizeof(T); }
  std::size_t bytes() const { return data_.size() * sizeof(T) + slot_.size() * sizeof(std::uint32_t); }

  // Voxel (x, y, z) into its block's brick and, on a block's first plane, into the bricks of the blocks
  // below it (their apron). Safe from several threads for different voxels.
  void put(int x, int y, int z, const T& v) {
    const glm::ivec3 b(x >> 4, y >> 4, z >> 4), l(x & 15, y & 15, z & 15);
    for (int c = 0; c < 8; ++c) {
      const glm::ivec3 s(c & 1, (c >> 1) & 1, c >> 2); // 1: the apron of the block below along that axis
      if ((s.x && (l.x || !b.x)) || (s.y && (l.y || !b.y)) || (s.z && (l.z || !b.z))) continue;
      const glm::ivec3 o = b - s, q = l + multires::kBlockSize * s;
      const std::uint32_t slot = slot_[(static_cast<std::size_t>(o.z) * blocks_.y + o.y) * blocks_.x + o.x];
      if (slot) data_[slot * kBrick + (static_cast<std::size_t>(q.z) * kEdge + q.y) * kEdge + q.x] = v;
    }
  }

  // The trilinear read of Sampling.h (the same corners, fractions and operation order) at p in
  // [0, dims - 1].
  template <typename R> R trilinear(const glm::vec3& p) const {
    const int x0 = std::min(static_cast<int>(p.x), dims_.x - 2),
              y0 = std::min(static_cast<int>(p.y), dims_.y - 2),
              z0 = std::min(static_cast<int>(p.z), dims_.z - 2);
    const float fx = p.x - x0, fy = p.y - y0, fz = p.z - z0;
    constexpr std::size_t sy = kEdge, sz = static_cast<std::size_t>(kEdge) * kEdge;
    const std::size_t block =
        (static_cast<std::size_t>(z0 >> 4) * blocks_.y + (y0 >> 4)) * blocks_.x + (x0 >> 4);
    const T* c = data_.data() + slot_[block] * kBrick + ((z0 & 15) * sz + (y0 & 15) * sy + (x0 & 15));
    const R c00 = R(c[0]) + fx * (R(c[1]) - R(c[0])), c10 = R(c[sy]) + fx * (R(c[sy + 1]) - R(c[sy]));
    const R c01 = R(c[sz]) + fx * (R(c[sz + 1]) - R(c[sz]));
    const R c11 = R(c[sz + sy]) + fx * (R(c[sz + sy + 1]) - R(c[sz + sy]));
    const R c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
  }

private:
  glm::ivec3 dims_{0}, blocks_{0};
  std::vector<std::uint32_t> slot_; // per block: 0 = not stored, else 1 + its brick
  std::vector<T> data_;
};

} // namespace lao
