#include "LAOGL/GLPackedLAOPass.h"

#include "LAOCore/Error.h"
#include "LAOCore/MultiresConstants.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLPassUtil.h"

#include <algorithm>

namespace lao::gl {

namespace {
Texture lightTexture(const glm::ivec3& size) {
  Texture t = newTexture(GL_TEXTURE_3D);
  glTextureStorage3D(t.id(), 1, GL_RGBA16F, size.x, size.y, size.z); // 8 bytes: LODSelection's budget
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);    // fetched, never filtered
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

glm::ivec3 groups(const glm::ivec3& size) {
  return (size + glm::ivec3(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z) - 1) /
         glm::ivec3(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z);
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
    : tex_(&textures), pv_(textures.volume()),
      setup_(pv_, vp, p) { // the CPU passes' discretisation and tables
  if (setup_.clipIndex.size() > LAO_MAX_CLIP_PLANES)
    throw Error(cat(p.clipPlanes.size(), " clip planes: the GL pass takes at most ", LAO_MAX_CLIP_PLANES));
  const glm::ivec3 as = pv_.atlasSize(), nb = pv_.pyramid().blockCounts();
  std::vector<glm::vec4> dirWeight;
  for (int k = 0; k < directionCount(); ++k)
    dirWeight.emplace_back(glm::vec3(setup_.indexDirection(k)), static_cast<float>(setup_.weights[k]));
  program_ = computeProgram("lao_packed.comp", {cat("LAO_ATLAS_PARTS ", tex_->atlasParts())});
  directions_ = uploadBuffer(dirWeight.data(), dirWeight.size() * sizeof(glm::vec4));
  uploadTables();
  const float one[4] = {1, 1, 1, 1}; // unused texels and stored blocks keep 1, as in PackedLAO
  for (int part = 0; part < tex_->atlasParts(); ++part) { // the light atlas in the atlas's parts
    atlasLight_.push_back(lightTexture(tex_->partSize(part)));
    glClearTexImage(atlasLight_.back().id(), 0, GL_RGBA, GL_FLOAT, one);
  }
  blockLight_ = lightTexture(nb);
  glClearTexImage(blockLight_.id(), 0, GL_RGBA, GL_FLOAT, one);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL packed LAO setup for a ", as.x, "x", as.y, "x", as.z, " atlas failed (GL error 0x",
                    std::hex, e, "): out of GPU memory?"));
}

void GLPackedLAOPass::uploadTables() {
  std::vector<glm::vec4> emission4;
  for (const glm::vec3& e : setup_.emission) emission4.emplace_back(e, 0.0f);
  tau_ = uploadBuffer(setup_.tau.data(), setup_.tau.size() * sizeof(float));
  emission_ = uploadBuffer(emission4.data(), emission4.size() * sizeof(glm::vec4));
}

void GLPackedLAOPass::bindProgram() const {
  const GLProgram& prog = program_;
  prog.use();
  const GLuint inputs[] = {tex_->atlas(), tex_->forwardIndex(), tex_->reverseIndex(), tex_->blockValues()};
  const char* names[] = {"atlas", "forwardIndex", "reverseIndex", "blockValues"};
  for (int u = 0; u < 4; ++u) {
    glBindTextureUnit(u, inputs[u]);
    prog.set(names[u], u);
  }
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, tau_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, directions_.id());
  glBindImageTexture(0, atlasLight_[0].id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
  glBindImageTexture(1, blockLight_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
  if (tex_->atlasParts() > 1) { // parts 1-3 at texture units 6-8 and image units 2-4 (part 0 where unused)
    for (int part = 1; part < LAO_MAX_ATLAS_PARTS; ++part) {
      const int q = part < tex_->atlasParts() ? part : 0;
      glBindTextureUnit(5 + part, tex_->atlas(q));
      prog.set(cat("atlas", part).c_str(), 5 + part);
      glBindImageTexture(1 + part, atlasLight_[q].id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
    }
    prog.set("atlasPartDepth", tex_->partDepth());
  }
  prog.set("atlasSize", pv_.atlasSize());
  const LAOSetup& su = setup_;
  const float a = static_cast<float>(su.offset), R = static_cast<float>(su.radius);
  prog.set("dims", su.geometry.dims);
  prog.set("blocks", pv_.pyramid().blockCounts());
  prog.set("huLo", su.range.lo);
  prog.set("tableSize", static_cast<int>(su.tau.size()));
  prog.set("offsetA", a);
  prog.set("radiusR", R);
  prog.set("steps", su.steps);                    // M
  prog.set("delta", static_cast<float>(su.step)); // Delta
  prog.set("invLength", 1.0f / (R - a));          // l_i = s_i / (R - a)
  prog.set("invUnit", static_cast<float>(1.0 / su.unit));
  prog.set("clipCount", static_cast<int>(su.clipIndex.size()));
  prog.set("clip", su.clipIndex);
}

void GLPackedLAOPass::dispatchMode(int mode, const glm::ivec3& size, int tileMode, const Queue& q) const {
  program_.set("mode", mode);
  program_.set("tileMode", tileMode);
  if (tileMode == LAO_TILES_ALL) {
    const glm::ivec3 g = groups(size);
    glDispatchCompute(g.x, g.y, g.z);
    return;
  }
  if (!q.count) return;
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, q.list.id());
  program_.set("tileCount", q.count);
  glDispatchCompute(std::min(q.count, LAO_MAX_TILES_PER_ROW),
                    (q.count + LAO_MAX_TILES_PER_ROW - 1) / LAO_MAX_TILES_PER_ROW, 1);
}

void GLPackedLAOPass::dispatch(int k0, int count, int tileMode) const {
  const int k1 = k0 + count;
  program_.set("firstDir", k0);
  program_.set("dirCount", count);
  program_.set("keep", static_cast<float>(k0) / k1); // Eq. 9 over the dispatch's directions
  program_.set("add", 1.0f / k1);
  dispatchMode(LAO_PACKED_MODE_ATLAS, pv_.atlasSize(), tileMode, atlasQueue_);
  dispatchMode(LAO_PACKED_MODE_BLOCKS, pv_.pyramid().blockCounts(), tileMode, blockQueue_);
  // The next dispatch reads what this one stored (Eq. 9 accumulates in place).
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

void GLPackedLAOPass::addDirections(int n) {
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return;
  bindProgram();
  while (n > 0) {
    const int count = std::min(n, LAO_MAX_DIRECTIONS_PER_DISPATCH);
    dispatch(done_, count, LAO_TILES_ALL);
    history_.emplace_back(done_, count);
    done_ += count;
    n -= count;
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL packed LAO dispatch failed (GL error 0x", std::hex, e, ")"));
}

void GLPackedLAOPass::takeState(const VolumeProperty& vp, const LAOParameters& p) {
  LAOSetup next(pv_, vp, p);
  if (next.clipIndex.size() > LAO_MAX_CLIP_PLANES)
    throw Error(cat(p.clipPlanes.size(), " clip planes: the GL pass takes at most ", LAO_MAX_CLIP_PLANES));
  setup_ = std::move(next);
  uploadTables();
}

glm::ivec3 GLPackedLAOPass::atlasTiles() const {
  return groups(pv_.atlasSize());
}
glm::ivec3 GLPackedLAOPass::blockTiles() const {
  return groups(pv_.pyramid().blockCounts());
}

std::size_t GLPackedLAOPass::queue(Queue& q, const std::vector<std::uint8_t>& flags, const glm::ivec3& size) {
  const glm::ivec3 n = groups(size);
  const std::size_t count = static_cast<std::size_t>(n.x) * n.y * n.z;
  if (flags.size() != count)
    throw Error(cat("GL packed LAO re-light: ", flags.size(), " tile flags for ", count));
  if (q.flags.empty()) q.flags.assign(count, 0);
  std::vector<std::uint32_t> list;
  std::size_t points = 0;
  for (std::size_t t = 0; t < count; ++t) {
    q.flags[t] = q.flags[t] || flags[t];
    if (!q.flags[t]) continue;
    list.push_back(static_cast<std::uint32_t>(t));
    const int tx = static_cast<int>(t % n.x), ty = static_cast<int>(t / n.x % n.y);
    points += static_cast<std::size_t>(std::min(LAO_LAO_GROUP_X, size.x - tx * LAO_LAO_GROUP_X)) *
              std::min(LAO_LAO_GROUP_Y, size.y - ty * LAO_LAO_GROUP_Y) * LAO_LAO_GROUP_Z;
  }
  q.count = static_cast<int>(list.size());
  if (q.count) q.list = uploadBuffer(list.data(), list.size() * sizeof(std::uint32_t));
  return points;
}

std::size_t GLPackedLAOPass::queueTiles(const std::vector<std::uint8_t>& atlasFlags,
                                        const std::vector<std::uint8_t>& blockFlags) {
  if (done_ == 0) return 0; // nothing lit yet: the directions to come light every texel
  queuedPoints_ = queue(atlasQueue_, atlasFlags, pv_.atlasSize()) +
                  queue(blockQueue_, blockFlags, pv_.pyramid().blockCounts());
  replay_ = atlasQueue_.count + blockQueue_.count ? 0 : -1;
  if (replay_ < 0) return 0;
  bindProgram();
  dispatch(0, 1, LAO_TILES_RESET); // the region shows zero directions, never the old state's light
  return queuedPoints_;
}

void GLPackedLAOPass::relightStep(int n) {
  n = std::clamp(n, 0, relightPending());
  if (n == 0) return;
  bindProgram();
  for (int q = 0; q < n; ++q, ++replay_) {
    const auto [k0, count] = history_[static_cast<std::size_t>(replay_)];
    dispatch(k0, count, LAO_TILES_LISTED);
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL packed LAO re-light failed (GL error 0x", std::hex, e, ")"));
  if (relightPending() == 0) { // done: the tiles hold the current state's light
    replay_ = -1;
    atlasQueue_ = Queue();
    blockQueue_ = Queue();
    queuedPoints_ = 0;
  }
}

void GLPackedLAOPass::download(std::vector<glm::vec3>* atlasLight, std::vector<glm::vec3>* blockLight) const {
  atlasLight->clear(); // the parts in z order: the atlas layout
  for (int part = 0; part < tex_->atlasParts(); ++part) {
    const glm::ivec3 ps = tex_->partSize(part);
    const std::vector<glm::vec3> light =
        readRGB(atlasLight_[part].id(), static_cast<std::size_t>(ps.x) * ps.y * ps.z);
    atlasLight->insert(atlasLight->end(), light.begin(), light.end());
  }
  *blockLight = readRGB(blockLight_.id(), static_cast<std::size_t>(pv_.pyramid().blockCount()));
}

} // namespace lao::gl
