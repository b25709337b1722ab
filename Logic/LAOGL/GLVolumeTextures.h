#pragma once
// The volume textures the GL passes read, uploaded once and shared by the LAO and render passes, so each
// invalidation level re-uploads only what it changes: a camera or LAO-parameter change nothing, a TF change
// the passes' own tables and (packed) the LOD's atlas and indices. Needs a current OpenGL >= 4.3 context.
//   full resolution  the CT as R16I
//   packed           PackedVolume's atlas (R16I; split along z into up to LAO_MAX_ATLAS_PARTS textures
//                    when deeper than the largest 3D texture), forward index (RGBA16UI), reverse index
//                    (RGBA16UI) and block values (R16I), laid out as PackedVolume.h documents
#include "LAOCore/Classification.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/Volume.h"
#include "LAOGL/GLObjects.h"

#include <cstddef>
#include <vector>

namespace lao::gl {

// Bytes this library has handed to the GL as texture or buffer contents (for tests and --verbose).
std::size_t uploadedBytes();
void countUpload(std::size_t bytes);

// An integer 3D texture (NEAREST: fetched, never filtered) filled from data.
Texture uploadTexture3D(GLenum format, const glm::ivec3& size, GLenum pixelFormat, GLenum type,
                        const void* data, std::size_t bytes);
// An immutable storage buffer holding data.
Buffer uploadBuffer(const void* data, std::size_t bytes);

class GLVolumeTexture {
public:
  explicit GLVolumeTexture(const Volume& ct); // validates the grid and the GL's limits
  const Geometry& geometry() const { return geometry_; }
  HURange range() const { return range_; }
  GLuint id() const { return texture_.id(); }

private:
  Geometry geometry_;
  HURange range_;
  Texture texture_;
};

class GLPackedTextures {
public:
  explicit GLPackedTextures(const PackedVolume& pv); // pv must outlive this object
  // After a LOD change (a TF change): uploads pv's atlas and indices, keeping the textures' storage when
  // the sizes are unchanged. Passes built on the previous volume must be rebuilt.
  void update(const PackedVolume& pv);

  const PackedVolume& volume() const { return *pv_; }
  HURange range() const { return range_; } // every value the atlas and block values hold
  // The atlas in parts along z, each at most max3DTextureSide() deep (a multiple of 16): part p holds
  // atlas z in [p * partDepth(), (p + 1) * partDepth()). One part when the atlas fits one texture.
  int atlasParts() const { return static_cast<int>(atlas_.size()); }
  int partDepth() const { return partDepth_; }
  GLuint atlas(int part = 0) const { return atlas_.at(static_cast<std::size_t>(part)).id(); }
  // The parts' sizes: what a texture of atlas texels (the light) is split into alike.
  glm::ivec3 partSize(int part) const;
  GLuint forwardIndex() const { return forward_.id(); }
  GLuint reverseIndex() const { return reverse_.id(); }
  GLuint blockValues() const { return values_.id(); }

private:
  const PackedVolume* pv_ = nullptr;
  HURange range_;
  glm::ivec3 atlasSize_{0};
  int partDepth_ = 0;
  std::vector<Texture> atlas_;
  Texture forward_, reverse_, values_;
};

} // namespace lao::gl
