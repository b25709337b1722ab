#include "LAOGL/GLVolumeTextures.h"

#include "LAOCore/Error.h"
#include "LAOCore/MultiresConstants.h"
#include "LAOGL/GLContext.h"

#include <algorithm>
#include <atomic>

namespace lao::gl {

namespace {
std::atomic<std::size_t> uploaded{0};

Texture storage3D(GLenum format, const glm::ivec3& size) {
  Texture t = newTexture(GL_TEXTURE_3D);
  glTextureStorage3D(t.id(), 1, format, size.x, size.y, size.z);
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST); // integer textures: NEAREST only
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

void fill3D(GLuint t, const glm::ivec3& size, GLenum pixelFormat, GLenum type, const void* data,
            std::size_t bytes) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(t, 0, 0, 0, 0, size.x, size.y, size.z, pixelFormat, type, data);
  countUpload(bytes);
}
} // namespace

std::size_t uploadedBytes() {
  return uploaded.load();
}

void countUpload(std::size_t bytes) {
  uploaded += bytes;
}

Texture uploadTexture3D(GLenum format, const glm::ivec3& size, GLenum pixelFormat, GLenum type,
                        const void* data, std::size_t bytes) {
  Texture t = storage3D(format, size);
  fill3D(t.id(), size, pixelFormat, type, data, bytes);
  return t;
}

Buffer uploadBuffer(const void* data, std::size_t bytes) {
  Buffer b = newBuffer();
  glNamedBufferStorage(b.id(), static_cast<GLsizeiptr>(bytes), data, 0);
  countUpload(bytes);
  return b;
}

namespace {
// glGetError after an upload; LAO_GL_FAULT=out-of-memory reports GL_OUT_OF_MEMORY (GLContext.h).
GLenum uploadError() {
  const GLenum e = glGetError();
  return e == GL_NO_ERROR && faultInjected("out-of-memory") ? GL_OUT_OF_MEMORY : e;
}
} // namespace

GLVolumeTexture::GLVolumeTexture(const Volume& ct) : geometry_(ct.geometry) {
  ct.geometry.validate("GL input volume");
  const glm::ivec3 d = ct.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2)
    throw Error(cat("GL input volume is ", d.x, "x", d.y, "x", d.z, ": expected at least 2 voxels per axis"));
  if (ct.voxels.size() != ct.geometry.voxelCount())
    throw Error(
        cat("GL input volume holds ", ct.voxels.size(), " voxels, geometry says ", ct.geometry.voxelCount()));
  checkCapabilities(d.x, d.y, d.z);
  range_ = scalarRange(ct);
  texture_ = uploadTexture3D(GL_R16I, d, GL_RED_INTEGER, GL_SHORT, ct.voxels.data(),
                             ct.voxels.size() * sizeof(std::int16_t));
  if (const GLenum e = uploadError(); e != GL_NO_ERROR)
    throw Error(cat("GL upload of a ", d.x, "x", d.y, "x", d.z, " volume failed (GL error 0x", std::hex, e,
                    "): out of GPU memory?"));
}

GLPackedTextures::GLPackedTextures(const PackedVolume& pv) {
  update(pv);
}

glm::ivec3 GLPackedTextures::partSize(int part) const {
  return {atlasSize_.x, atlasSize_.y, std::min(partDepth_, atlasSize_.z - part * partDepth_)};
}

void GLPackedTextures::update(const PackedVolume& pv) {
  const glm::ivec3 as = pv.atlasSize(), nb = pv.pyramid().blockCounts(), cells = pv.cellCount();
  // Parts at slot boundaries (a block's samples never straddle two), each within the largest texture.
  const int depth = max3DTextureSide() / LAO_BLOCK_SIZE * LAO_BLOCK_SIZE,
            parts = depth > 0 ? (as.z + depth - 1) / depth : 0;
  if (parts < 1 || parts > LAO_MAX_ATLAS_PARTS)
    throw Error(cat("packed atlas of ", as.x, "x", as.y, "x", as.z, " texels exceeds ", LAO_MAX_ATLAS_PARTS,
                    " textures of the largest 3D texture (", max3DTextureSide(), " per side)"));
  checkCapabilities(as.x, as.y, std::min(as.z, depth));
  const bool sameGrid = pv_ && pv_->pyramid().blockCounts() == nb; // block grid: the volume's, unchanged
  if (!pv_ || atlasSize_ != as || partDepth_ != depth) {
    atlasSize_ = as;
    partDepth_ = depth;
    atlas_.clear();
    for (int p = 0; p < parts; ++p) atlas_.push_back(storage3D(GL_R16I, partSize(p)));
    reverse_ = storage3D(GL_RGBA16UI, cells);
  }
  if (!sameGrid) {
    forward_ = storage3D(GL_RGBA16UI, nb);
    values_ = storage3D(GL_R16I, nb);
  }
  const std::size_t plane = static_cast<std::size_t>(as.x) * as.y;
  for (int p = 0; p < parts; ++p) { // part p: the atlas's slices from p * depth, contiguous
    const glm::ivec3 ps = partSize(p);
    fill3D(atlas_[p].id(), ps, GL_RED_INTEGER, GL_SHORT, pv.atlas().data() + plane * p * depth,
           plane * ps.z * sizeof(std::int16_t));
  }
  fill3D(forward_.id(), nb, GL_RGBA_INTEGER, GL_UNSIGNED_SHORT, pv.forwardIndex().data(),
         pv.forwardIndex().size() * 8);
  fill3D(reverse_.id(), cells, GL_RGBA_INTEGER, GL_UNSIGNED_SHORT, pv.reverseIndex().data(),
         pv.reverseIndex().size() * 8);
  fill3D(values_.id(), nb, GL_RED_INTEGER, GL_SHORT, pv.blockValues().data(),
         pv.blockValues().size() * sizeof(std::int16_t));
  pv_ = &pv;
  range_ = scalarRange(pv.pyramid()); // the range LAOSetup and the packed renderers' tables cover
  if (const GLenum e = uploadError(); e != GL_NO_ERROR)
    throw Error(cat("GL upload of a ", as.x, "x", as.y, "x", as.z, " atlas failed (GL error 0x", std::hex, e,
                    "): out of GPU memory?"));
}

} // namespace lao::gl
