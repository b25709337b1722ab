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
  program_ = computeProgram("lao_full.comp");
  uploadTables();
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

// The tables as storage buffers; the volume is the shared texture.
void GLLAOPass::uploadTables() {
  std::vector<glm::vec4> emission;
  for (const glm::vec3& e : setup_.emission) emission.emplace_back(e, 0.0f);
  halfT_ = uploadBuffer(setup_.halfT.data(), setup_.halfT.size() * sizeof(float));
  emission_ = uploadBuffer(emission.data(), emission.size() * sizeof(glm::vec4));
}

void GLLAOPass::bindProgram() const {
  const GLProgram& prog = program_;
  prog.use();
  glBindTextureUnit(0, ct_->id());
  glBindImageTexture(0, light_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA32F);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, halfT_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  if (tiles_.id()) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, tiles_.id());
  prog.set("volume", 0);
  prog.set("dims", setup_.geometry.dims);
  prog.set("huLo", setup_.range.lo);
  prog.set("samples", setup_.samplesPerRay()); // M + 1
  prog.set("lInner", setup_.lightPerStep());
  prog.set("clipCount", static_cast<int>(setup_.clipIndex.size()));
  prog.set("clip", setup_.clipIndex);
  prog.set("tileCount", tileCount_);
}

void GLLAOPass::dispatch(int direction, int k, int tileMode) const {
  const GLProgram& prog = program_;
  const glm::dvec3 s = setup_.indexDirection(direction);
  prog.set("tileMode", tileMode);
  prog.set("firstOffset", glm::vec3(s * setup_.offset));
  prog.set("stepVec", glm::vec3(s * setup_.step)); // Delta along direction k
  prog.set("weight", static_cast<float>(setup_.weights[direction]));
  prog.set("keep", static_cast<float>(k - 1) / k); // Eq. 9: A^k = (1/k) w_k A_k + (1 - 1/k) A^{k-1}
  prog.set("add", 1.0f / k);
  if (tileMode == LAO_TILES_ALL) {
    const glm::ivec3 n = tileCounts();
    glDispatchCompute(n.x, n.y, n.z);
  } else {
    glDispatchCompute(std::min(tileCount_, LAO_MAX_TILES_PER_ROW),
                      (tileCount_ + LAO_MAX_TILES_PER_ROW - 1) / LAO_MAX_TILES_PER_ROW, 1);
  }
  // The next dispatch reads what this one stored in the light image (Eq. 9 accumulates in place).
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

void GLLAOPass::addDirections(int n) {
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return;
  bindProgram();
  for (int q = 0; q < n; ++q, ++done_) dispatch(done_, done_ + 1, LAO_TILES_ALL);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL LAO dispatch failed (GL error 0x", std::hex, e, ")"));
}

void GLLAOPass::takeState(const VolumeProperty& vp, const LAOParameters& p) {
  LAOSetup next(setup_.geometry, setup_.range, vp, p);
  if (next.clipIndex.size() > LAO_MAX_CLIP_PLANES)
    throw Error(cat(p.clipPlanes.size(), " clip planes: the GL pass takes at most ", LAO_MAX_CLIP_PLANES));
  setup_ = std::move(next);
  uploadTables();
}

glm::ivec3 GLLAOPass::tileCounts() const {
  const glm::ivec3 size(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z);
  return (setup_.geometry.dims + size - 1) / size;
}

std::size_t GLLAOPass::queueTiles(const std::vector<std::uint8_t>& flags) {
  const glm::ivec3 n = tileCounts(), d = setup_.geometry.dims;
  const std::size_t count = static_cast<std::size_t>(n.x) * n.y * n.z;
  if (flags.size() != count) throw Error(cat("GL LAO re-light: ", flags.size(), " tile flags for ", count));
  if (done_ == 0) return 0; // nothing lit yet: the directions to come light every voxel
  if (queued_.empty()) queued_.assign(count, 0);
  std::vector<std::uint32_t> list;
  queuedVoxels_ = 0;
  for (std::size_t t = 0; t < count; ++t) {
    queued_[t] = queued_[t] || flags[t];
    if (!queued_[t]) continue;
    list.push_back(static_cast<std::uint32_t>(t));
    const int tx = static_cast<int>(t % n.x), ty = static_cast<int>(t / n.x % n.y);
    queuedVoxels_ += static_cast<std::size_t>(std::min(LAO_LAO_GROUP_X, d.x - tx * LAO_LAO_GROUP_X)) *
                     std::min(LAO_LAO_GROUP_Y, d.y - ty * LAO_LAO_GROUP_Y) * LAO_LAO_GROUP_Z;
  }
  tileCount_ = static_cast<int>(list.size());
  replay_ = tileCount_ ? 0 : -1;
  if (!tileCount_) return 0;
  tiles_ = uploadBuffer(list.data(), list.size() * sizeof(std::uint32_t));
  bindProgram();
  dispatch(0, 1, LAO_TILES_RESET); // the region shows zero directions, never the old state's light
  return queuedVoxels_;
}

void GLLAOPass::relightStep(int n) {
  n = std::clamp(n, 0, relightPending());
  if (n == 0) return;
  bindProgram();
  for (int q = 0; q < n; ++q, ++replay_) dispatch(replay_, replay_ + 1, LAO_TILES_LISTED);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL LAO re-light failed (GL error 0x", std::hex, e, ")"));
  if (relightPending() == 0) { // done: the tiles hold the current state's light
    replay_ = -1;
    std::vector<std::uint8_t>().swap(queued_);
    tileCount_ = 0;
    queuedVoxels_ = 0;
  }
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
