#pragma once
// The selected blocks packed into one brick atlas (docs/METHOD.md, "Packing"), laid out exactly as the GL
// textures will be:
//   atlas          R16I, atlas.x x atlas.y x atlas.z texels: HU samples, no border replication
//   forward index  RGBA16UI, one texel per block: (atlas x, atlas y, atlas z, level); level 16 + L = empty
//                  but stored at level L, 15 = empty and not stored
//   block values   R16I, one per block: the constant an empty block stands for (its rounded mean)
//   reverse index  RGBA16UI, one texel per 4^3 atlas cell: (block x, block y, block z, packed) where
//                  packed = level | cellX << 4 | cellY << 6 | cellZ << 8, or 65535 for an unused cell
// Blocks are placed by buddy allocation in 16^3 slots (largest first), so nothing is wasted but the tail.
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/BrickCache.h"
#include "LAOCore/LODSelection.h"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace lao {

class PackedVolume {
public:
  // The slot grid is as near a cube as the slot count allows, with atlas.x and atlas.y at most maxSide
  // texels (rounded down to whole slots; 0: no limit): a GL whose 3D textures are smaller than the cube
  // gets a deeper atlas it splits along z (GLPackedTextures).
  PackedVolume(const BlockPyramid& pyramid, const std::vector<std::uint8_t>& levels, int maxSide = 0);

  const BlockPyramid& pyramid() const { return *pyramid_; }
  const glm::ivec3& atlasSize() const { return atlas_; }
  const std::vector<std::int16_t>& atlas() const { return data_; }
  std::size_t bytes() const; // the atlas and its indices
  const std::vector<std::array<std::uint16_t, 4>>& forwardIndex() const { return forward_; }
  const std::vector<std::int16_t>& blockValues() const { return blockValue_; }
  const std::vector<std::array<std::uint16_t, 4>>& reverseIndex() const { return reverse_; }
  glm::ivec3 cellCount() const { return atlas_ / multires::kCellSize; }

  // Level the block's samples are stored at (0..4), or kEmptyLevel when it is not in the atlas.
  int level(int block) const { return multires::storageLevel(forward_[block][3]); }
  bool empty(int block) const { return multires::isEmptyLevel(forward_[block][3]); }
  glm::ivec3 atlasOffset(int block) const {
    return {forward_[block][0], forward_[block][1], forward_[block][2]};
  }

  // Continuous volume index position (voxel centres at integers) of atlas texel t, through the reverse
  // index; false for texels of unused cells.
  bool texelPosition(const glm::ivec3& t, glm::vec3* voxel, int* block) const;

  // Interblock interpolation (Ljung et al.): trilinear inside a block's sample hull; between blocks, the
  // neighbouring blocks' samples clamped to their hulls, blended with normalised linear ramps across the
  // gap. Equals trilinear interpolation of the volume when every block is at level 0. p: voxel index
  // coordinates, clamped to the volume.
  float sample(const glm::vec3& p) const;
  // The same blend over a per-texel field in the atlas layout (e.g. the LAO light atlas), with per-block
  // constants for empty blocks.
  template <typename T>
  T sampleField(const std::vector<T>& atlasField, const std::vector<T>& blockField, const glm::vec3& p) const;

  // The interblock-interpolated field sampled at every voxel of the CT grid (rounded to int16).
  Volume reconstruct() const;
  // The same at the voxels of the blocks whose mask entry is set, voxel (x, y, z) written to
  // origin[x + y * rowStride + z * planeStride]; the other voxels are left as they are. inert(lo, hi): the
  // caller cannot tell values in [lo, hi] apart (e.g. all transparent), so a block octant whose blend can
  // only give such values (the union of its 8 blocks' [min, max]) is filled with lo instead.
  void reconstructBlocks(const std::vector<std::uint8_t>& mask, std::int16_t* origin, std::size_t rowStride,
                         std::size_t planeStride, const std::function<bool(int, int)>& inert = {}) const;
  // The same into the bricks of a cache (its stored blocks: the mask it was made with).
  void reconstructBlocks(const std::vector<std::uint8_t>& mask, BrickCache<std::int16_t>* out) const;
  // The same for a per-texel field (the light atlas), on the CT grid; with a mask, only at the voxels of
  // the masked blocks, into the cache made with that mask.
  LightVolume reconstructField(const std::vector<glm::vec3>& atlasField,
                               const std::vector<glm::vec3>& blockField) const;
  void reconstructField(const std::vector<glm::vec3>& atlasField, const std::vector<glm::vec3>& blockField,
                        const std::vector<std::uint8_t>& mask, BrickCache<glm::vec3>* out) const;
  // The same at slices [z0, z1) of the CT grid only, into out (x fastest, slice z0 first).
  void reconstructFieldSlices(const std::vector<glm::vec3>& atlasField,
                              const std::vector<glm::vec3>& blockField, int z0, int z1, glm::vec3* out) const;

  // Level of the block holding voxel position p (for adaptive sampling).
  int levelAt(const glm::vec3& p) const;

private:
  void place(int block, int levelValue, const glm::ivec3& origin, const std::int16_t* samples);
  template <typename T, typename Get>
  T trilinearIn(int block, const glm::ivec3& bc, int level, const glm::vec3& q, Get get) const;
  template <typename T, typename Get>
  T blend(const glm::vec3& p, const std::vector<T>& blockField, Get get) const;
  template <typename T, typename Get, typename Put>
  void reconstructWith(const std::vector<T>& blockField, Get get, Put put,
                       const std::vector<std::uint8_t>* mask = nullptr,
                       const std::function<bool(int, int)>* inert = nullptr) const;

  const BlockPyramid* pyramid_;
  glm::ivec3 atlas_{0};
  std::vector<std::int16_t> data_;
  std::vector<std::array<std::uint16_t, 4>> forward_;
  std::vector<std::int16_t> blockValue_;
  std::vector<float> blockValueF_;    // the same as float, for blending
  std::vector<std::uint8_t> uniform_; // per block: all neighbours stored at its level (fast path)
  std::vector<std::array<std::uint16_t, 4>> reverse_;
};

} // namespace lao
