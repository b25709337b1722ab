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
  checkCapabilities(as.x, as.y, as.z);
  std::vector<glm::vec4> emission4, dirWeight;
  for (const glm::vec3& e : setup_.emission) emission4.emplace_back(e, 0.0f);
  for (int k = 0; k < directionCount(); ++k)
    dirWeight.emplace_back(glm::vec3(setup_.indexDirection(k)), static_cast<float>(setup_.weights[k]));

  program_ = computeProgram("lao_packed.comp");
  tau_ = uploadBuffer(setup_.tau.data(), setup_.tau.size() * sizeof(float));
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
  const glm::ivec3 as = pv_.atlasSize(), nb = pv_.pyramid().blockCounts();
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
  glBindImageTexture(0, atlasLight_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
  glBindImageTexture(1, blockLight_.id(), 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA16F);
  const LAOSetup& su = setup_;
  const float a = static_cast<float>(su.offset), R = static_cast<float>(su.radius);
  prog.set("dims", su.geometry.dims);
  prog.set("blocks", nb);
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
  while (n > 0) {
    const int count = std::min(n, LAO_MAX_DIRECTIONS_PER_DISPATCH), k0 = done_, k1 = done_ + count;
    prog.set("firstDir", k0);
    prog.set("dirCount", count);
    prog.set("keep", static_cast<float>(k0) / k1); // Eq. 9 over the dispatch's directions
    prog.set("add", 1.0f / k1);
    prog.set("mode", LAO_PACKED_MODE_ATLAS);
    const glm::ivec3 ga = groups(as), gb = groups(nb);
    glDispatchCompute(ga.x, ga.y, ga.z);
    prog.set("mode", LAO_PACKED_MODE_BLOCKS);
    glDispatchCompute(gb.x, gb.y, gb.z);
    // The next dispatch reads what this one stored (Eq. 9 accumulates in place).
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
    done_ = k1;
    n -= count;
  }
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL packed LAO dispatch failed (GL error 0x", std::hex, e, ")"));
}

void GLPackedLAOPass::download(std::vector<glm::vec3>* atlasLight, std::vector<glm::vec3>* blockLight) const {
  *atlasLight = readRGB(atlasLight_.id(), pv_.atlas().size());
  *blockLight = readRGB(blockLight_.id(), static_cast<std::size_t>(pv_.pyramid().blockCount()));
}

} // namespace lao::gl
