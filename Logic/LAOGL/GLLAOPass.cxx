#include "LAOGL/GLLAOPass.h"

#include "LAOCore/Error.h"
#include "LAOCore/MultiresConstants.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLPassUtil.h"

#include <algorithm>

namespace lao::gl {

GLLAOPass::GLLAOPass(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p)
    : GLLAOPass(std::make_unique<GLVolumeTexture>(ct), vp, p) {}

GLLAOPass::GLLAOPass(std::unique_ptr<GLVolumeTexture> owned, const VolumeProperty& vp, const LAOParameters& p)
    : GLLAOPass(*owned, vp, p) {
  owned_ = std::move(owned);
}

GLLAOPass::GLLAOPass(const GLVolumeTexture& ct, const VolumeProperty& vp, const LAOParameters& p)
    : ct_(&ct), setup_(ct.geometry(), ct.range(), vp, p) { // LAOReference's discretisation and tables
  const glm::ivec3 d = setup_.geometry.dims;
  if (setup_.clipIndex.size() > LAO_MAX_CLIP_PLANES)
    throw Error(cat(p.clipPlanes.size(), " clip planes: the GL pass takes at most ", LAO_MAX_CLIP_PLANES));
  std::vector<glm::vec4> emission;
  for (const glm::vec3& e : setup_.emission) emission.emplace_back(e, 0.0f);

  program_ = computeProgram("lao_full.comp");
  // The tables as storage buffers; the volume is the shared texture.
  halfT_ = uploadBuffer(setup_.halfT.data(), setup_.halfT.size() * sizeof(float));
  emission_ = uploadBuffer(emission.data(), emission.size() * sizeof(glm::vec4));
  light_ = newTexture(GL_TEXTURE_3D);
  glTextureStorage3D(light_.id(), 1, GL_RGBA32F, d.x, d.y, d.z);
  glTextureParameteri(light_.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST); // complete without mipmaps
  glTextureParameteri(light_.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  const float zero[4] = {0, 0, 0, 0};
  glClearTexImage(light_.id(), 0, GL_RGBA, GL_FLOAT, zero);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL LAO setup for a ", d.x, "x", d.y, "x", d.z, " volume failed (GL error 0x", std::hex,
                    e, "): out of GPU memory?"));
}

void GLLAOPass::addDirections(int n) {
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return;
  const glm::ivec3 d = setup_.geometry.dims;
  const GLProgram& prog = program_;
  prog.use();
  glBindTextureUnit(0, ct_->id());
  glBindImageTexture(0, light_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, halfT_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  prog.set("volume", 0);
  prog.set("dims", d);
  prog.set("huLo", setup_.range.lo);
  prog.set("samples", setup_.samplesPerRay()); // M + 1
  prog.set("lInner", setup_.lightPerStep());
  prog.set("clipCount", static_cast<int>(setup_.clipIndex.size()));
  prog.set("clip", setup_.clipIndex);
  for (int q = 0; q < n; ++q) {
    const int k = done_ + 1; // Eq. 9: A^k = (1/k) w_k A_k + (1 - 1/k) A^{k-1}
    const glm::dvec3 s = setup_.indexDirection(done_);
    prog.set("firstOffset", glm::vec3(s * setup_.offset));
    prog.set("stepVec", glm::vec3(s * setup_.step)); // Delta along direction k
    prog.set("weight", static_cast<float>(setup_.weights[done_]));
    prog.set("keep", static_cast<float>(k - 1) / k);
    prog.set("add", 1.0f / k);
    glDispatchCompute((d.x + LAO_LAO_GROUP_X - 1) / LAO_LAO_GROUP_X,
                      (d.y + LAO_LAO_GROUP_Y - 1) / LAO_LAO_GROUP_Y,
                      (d.z + LAO_LAO_GROUP_Z - 1) / LAO_LAO_GROUP_Z);
    // The next direction reads what this one stored in the light image (Eq. 9 accumulates in place).
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    ++done_;
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL LAO dispatch failed (GL error 0x", std::hex, e, ")"));
}

LightVolume GLLAOPass::download() const {
  LightVolume out(setup_.geometry);
  out.voxels = readRGB(light_.id(), setup_.geometry.voxelCount());
  return out;
}

double GLLAOPass::raySamplesPerDirection() const {
  return static_cast<double>(setup_.geometry.voxelCount()) * setup_.samplesPerRay();
}

} // namespace lao::gl
