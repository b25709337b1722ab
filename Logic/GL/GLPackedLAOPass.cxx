#include "GLPackedLAOPass.h"

#include "Classification.h"
#include "Error.h"
#include "GLContext.h"
#include "GLPassUtil.h"
#include "GLProgram.h"
#include "MultiresConstants.h"
#include "PackedLAO.h"
#include "RayDirections.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace lao::gl {

namespace {
Texture lightTexture(const glm::ivec3& size) {
  Texture t = newTexture(GL_TEXTURE_3D);
  glTextureStorage3D(t.id(), 1, GL_RGBA16F, size.x, size.y, size.z); // 8 bytes: LODSelection's budget
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);    // fetched, never filtered
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}
} // namespace

GLPackedLAOPass::GLPackedLAOPass(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p)
    : GLPackedLAOPass(std::make_unique<GLPackedTextures>(pv), vp, p) {}

GLPackedLAOPass::GLPackedLAOPass(std::unique_ptr<GLPackedTextures> owned, const VolumeProperty& vp,
                                 const LAOParameters& p)
    : GLPackedLAOPass(*owned, vp, p) {
  owned_ = std::move(owned);
}

GLPackedLAOPass::GLPackedLAOPass(const GLPackedTextures& textures, const VolumeProperty& vp,
                                 const LAOParameters& p)
    : tex_(&textures), pv_(textures.volume()), params_(p) {
  const PackedVolume& pv = pv_;
  const PackedLAOSetup setup(pv, vp, p); // the CPU passes' discretisation and tables
  if (setup.clipIndex.size() > LAO_MAX_CLIP_PLANES)
    throw Error(cat(p.clipPlanes.size(), " clip planes: the GL pass takes at most ", LAO_MAX_CLIP_PLANES));
  const glm::ivec3 as = pv.atlasSize(), nb = pv.pyramid().blockCounts();
  checkCapabilities(as.x, as.y, as.z);
  dirs_ = setup.dirs;
  weights_ = setup.weights;
  step_ = setup.step;
  unit_ = setup.unit;
  huLo_ = setup.huLo;
  tableSize_ = static_cast<int>(setup.tau.size());
  clip_ = setup.clipIndex;
  const std::vector<float>& tau = setup.tau;
  std::vector<glm::vec4> emission4;
  for (const glm::vec3& e : setup.emission) emission4.emplace_back(e, 0.0f);

  program_ = computeProgram("lao_packed.comp");
  tau_ = uploadBuffer(tau.data(), tau.size() * sizeof(float));
  std::vector<glm::vec4> dirWeight;
  for (std::size_t k = 0; k < dirs_.size(); ++k)
    dirWeight.emplace_back(glm::vec3(pv.pyramid().geometry().physicalToIndexVector(dirs_[k])),
                           static_cast<float>(weights_[k]));
  directions_ = uploadBuffer(dirWeight.data(), dirWeight.size() * sizeof(glm::vec4));
  emission_ = uploadBuffer(emission4.data(), emission4.size() * sizeof(glm::vec4));
  atlasLight_ = lightTexture(as);
  blockLight_ = lightTexture(nb);
  const float one[4] = {1, 1, 1, 1}; // unused texels and stored blocks keep 1, as in PackedLAO
  glClearTexImage(atlasLight_.id(), 0, GL_RGBA, GL_FLOAT, one);
  glClearTexImage(blockLight_.id(), 0, GL_RGBA, GL_FLOAT, one);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL packed LAO setup for a ", as.x, "x", as.y, "x", as.z, " atlas failed (GL error 0x",
                    std::hex, e, "): out of GPU memory?"));
}

void GLPackedLAOPass::addDirections(int n) {
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return;
  const Geometry& g = pv_.pyramid().geometry();
  const glm::ivec3 as = pv_.atlasSize(), nb = pv_.pyramid().blockCounts();
  const GLuint prog = program_.id();
  auto loc = [&](const char* name) { return glGetUniformLocation(prog, name); };
  glUseProgram(prog);
  const GLuint inputs[] = {tex_->atlas(), tex_->forwardIndex(), tex_->reverseIndex(), tex_->blockValues()};
  const char* names[] = {"atlas", "forwardIndex", "reverseIndex", "blockValues"};
  for (int u = 0; u < 4; ++u) {
    glBindTextureUnit(u, inputs[u]);
    glUniform1i(loc(names[u]), u);
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, tau_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, directions_.id());
  glBindImageTexture(0, atlasLight_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
  glBindImageTexture(1, blockLight_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
  glUniform3i(loc("dims"), g.dims.x, g.dims.y, g.dims.z);
  glUniform3i(loc("blocks"), nb.x, nb.y, nb.z);
  glUniform1i(loc("huLo"), huLo_);
  glUniform1i(loc("tableSize"), tableSize_);
  glUniform1f(loc("offsetA"), static_cast<float>(params_.offset));
  glUniform1f(loc("radiusR"), static_cast<float>(params_.radius));
  glUniform1f(loc("delta"), static_cast<float>(step_));
  glUniform1f(loc("invUnit"), static_cast<float>(1.0 / unit_));
  glUniform1i(loc("clipCount"), static_cast<int>(clip_.size()));
  if (!clip_.empty()) glUniform4fv(loc("clip"), static_cast<GLsizei>(clip_.size()), glm::value_ptr(clip_[0]));
  while (n > 0) {
    const int count = std::min(n, LAO_MAX_DIRECTIONS_PER_DISPATCH), k0 = done_, k1 = done_ + count;
    glUniform1i(loc("firstDir"), k0);
    glUniform1i(loc("dirCount"), count);
    glUniform1f(loc("keep"), static_cast<float>(k0) / k1); // Eq. 9 over the dispatch's directions
    glUniform1f(loc("add"), 1.0f / k1);
    glUniform1i(loc("mode"), 0);
    glDispatchCompute((as.x + LAO_LAO_GROUP_X - 1) / LAO_LAO_GROUP_X,
                      (as.y + LAO_LAO_GROUP_Y - 1) / LAO_LAO_GROUP_Y,
                      (as.z + LAO_LAO_GROUP_Z - 1) / LAO_LAO_GROUP_Z);
    glUniform1i(loc("mode"), 1);
    glDispatchCompute((nb.x + LAO_LAO_GROUP_X - 1) / LAO_LAO_GROUP_X,
                      (nb.y + LAO_LAO_GROUP_Y - 1) / LAO_LAO_GROUP_Y,
                      (nb.z + LAO_LAO_GROUP_Z - 1) / LAO_LAO_GROUP_Z);
    // The next dispatch reads what this one stored (Eq. 9 accumulates in place).
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    done_ = k1;
    n -= count;
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL packed LAO dispatch failed (GL error 0x", std::hex, e, ")"));
}

int GLPackedLAOPass::step(double seconds) {
  // Directions per dispatch from the last dispatch's time per direction, so that few half-float stores
  // are made and the budget is kept (at least one direction while any remain).
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  int ran = 0, count = 1;
  while (done_ < directionCount()) {
    const double before = elapsed();
    addDirections(count);
    glFinish(); // timing needs the work done, not queued
    ran += count;
    const double perDirection = (elapsed() - before) / count, left = seconds - elapsed();
    if (left <= 0.0) break;
    count =
        std::clamp(static_cast<int>(left / std::max(perDirection, 1e-9)), 1, LAO_MAX_DIRECTIONS_PER_DISPATCH);
    if (count * perDirection > left) break;
  }
  return ran;
}

void GLPackedLAOPass::download(std::vector<glm::vec3>* atlasLight, std::vector<glm::vec3>* blockLight) const {
  *atlasLight = readRGB(atlasLight_.id(), pv_.atlas().size());
  *blockLight = readRGB(blockLight_.id(), static_cast<std::size_t>(pv_.pyramid().blockCount()));
}

} // namespace lao::gl
