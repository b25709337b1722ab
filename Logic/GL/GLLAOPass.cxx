#include "GLLAOPass.h"

#include "Classification.h"
#include "Error.h"
#include "GLContext.h"
#include "GLPassUtil.h"
#include "GLProgram.h"
#include "MultiresConstants.h"
#include "RayDirections.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace lao::gl {

GLLAOPass::GLLAOPass(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p)
    : GLLAOPass(std::make_unique<GLVolumeTexture>(ct), vp, p) {}

GLLAOPass::GLLAOPass(std::unique_ptr<GLVolumeTexture> owned, const VolumeProperty& vp, const LAOParameters& p)
    : GLLAOPass(*owned, vp, p) {
  owned_ = std::move(owned);
}

GLLAOPass::GLLAOPass(const GLVolumeTexture& ct, const VolumeProperty& vp, const LAOParameters& p)
    : ct_(&ct), geometry_(ct.geometry()), params_(p) {
  const glm::ivec3 d = geometry_.dims;
  vp.validate();
  p.validate();
  if (p.clipMode == ClipMode::Cropped && p.clipPlanes.size() > LAO_MAX_CLIP_PLANES)
    throw Error(cat(p.clipPlanes.size(), " clip planes: the GL pass takes at most ", LAO_MAX_CLIP_PLANES));
  dirs_ = rayDirections(p.rayFamily, p.subdivision);
  weights_ = directionalWeights(dirs_, p.weightDirection, p.weightBias);
  // Same discretisation as LAOReference: M equal steps of at most stepFactor x the finest spacing.
  const double length = p.radius - p.offset;
  const glm::dvec3& sp = geometry_.spacing;
  const double target = p.stepFactor * std::min({sp.x, sp.y, sp.z});
  samples_ = std::max(2, static_cast<int>(std::ceil(length / target - 1e-9)) + 1);
  step_ = length / (samples_ - 1);
  const HURange range = ct.range();
  huLo_ = range.lo;
  const LookupTable<LAOSample> table = makeLAOTable(vp, p, range, step_, opacityUnitDistance(p, geometry_));
  std::vector<float> halfT;
  std::vector<glm::vec4> emission;
  for (const LAOSample& e : table.values) {
    halfT.push_back(e.halfT);
    emission.emplace_back(e.emission, 0.0f);
  }
  halfT.push_back(halfT.back()); // spare entry: interpolation at the top HU reads one past it
  emission.push_back(emission.back());
  clip_ = laoClipPlanesInIndexSpace(p, geometry_);

  program_ = computeProgram("lao_full.comp");
  // The tables as storage buffers; the volume is the shared texture.
  halfT_ = uploadBuffer(halfT.data(), halfT.size() * sizeof(float));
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
  const glm::ivec3 d = geometry_.dims;
  const GLuint prog = program_.id();
  glUseProgram(prog);
  glBindTextureUnit(0, ct_->id());
  glBindImageTexture(0, light_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, halfT_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  glUniform1i(glGetUniformLocation(prog, "volume"), 0);
  glUniform3i(glGetUniformLocation(prog, "dims"), d.x, d.y, d.z);
  glUniform1i(glGetUniformLocation(prog, "huLo"), huLo_);
  glUniform1i(glGetUniformLocation(prog, "samples"), samples_);
  glUniform1f(glGetUniformLocation(prog, "lInner"),
              static_cast<float>(step_ / (params_.radius - params_.offset)));
  glUniform1i(glGetUniformLocation(prog, "clipCount"), static_cast<int>(clip_.size()));
  if (!clip_.empty())
    glUniform4fv(glGetUniformLocation(prog, "clip"), static_cast<GLsizei>(clip_.size()), &clip_[0].x);
  for (int q = 0; q < n; ++q) {
    const int k = done_ + 1; // Eq. 9: A^k = (1/k) w_k A_k + (1 - 1/k) A^{k-1}
    const glm::dvec3 s = geometry_.physicalToIndexVector(dirs_[done_]);
    glUniform3fv(glGetUniformLocation(prog, "firstOffset"), 1, &glm::vec3(s * params_.offset)[0]);
    glUniform3fv(glGetUniformLocation(prog, "stepVec"), 1, &glm::vec3(s * step_)[0]);
    glUniform1f(glGetUniformLocation(prog, "weight"), static_cast<float>(weights_[done_]));
    glUniform1f(glGetUniformLocation(prog, "keep"), static_cast<float>(k - 1) / k);
    glUniform1f(glGetUniformLocation(prog, "add"), 1.0f / k);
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

int GLLAOPass::step(double seconds) {
  return stepWithin(*this, seconds);
}

LightVolume GLLAOPass::download() const {
  LightVolume out(geometry_);
  out.voxels = readRGB(light_.id(), geometry_.voxelCount());
  return out;
}

double GLLAOPass::raySamplesPerDirection() const {
  return static_cast<double>(geometry_.voxelCount()) * samples_;
}

} // namespace lao::gl
