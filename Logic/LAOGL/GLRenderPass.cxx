#include "LAOGL/GLRenderPass.h"

#include "LAOCore/Error.h"
#include "LAOCore/MultiresConstants.h"
#include "LAOCore/RendererCore.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLProgram.h"

#include <glm/gtc/type_ptr.hpp>

#include <cmath>

namespace lao::gl {

GLRenderPass::GLRenderPass(const GLVolumeTexture& ct, const VolumeProperty& vp, const LAOParameters& p)
    : ct_(&ct), geometry_(ct.geometry()), vp_(vp), params_(p) {
  huLo_ = ct.range().lo;
  huHi_ = ct.range().hi;
  init();
  program_ = computeProgram("raycast.comp");
}

GLRenderPass::GLRenderPass(const GLPackedTextures& textures, const VolumeProperty& vp, const LAOParameters& p)
    : packedTex_(&textures), geometry_(textures.volume().pyramid().geometry()), vp_(vp), params_(p),
      packed_(true), blocks_(textures.volume().pyramid().blockCounts()) {
  huLo_ = textures.range().lo;
  huHi_ = textures.range().hi;
  init();
  parts_ = textures.atlasParts();
  program_ = computeProgram("raycast.comp", {"LAO_PACKED 1", cat("LAO_ATLAS_PARTS ", parts_)});
}

GLRenderPass::GLRenderPass(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p)
    : GLRenderPass(std::make_shared<GLVolumeTexture>(ct), vp, p) {}

GLRenderPass::GLRenderPass(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p)
    : GLRenderPass(std::make_shared<GLPackedTextures>(pv), vp, p) {}

GLRenderPass::GLRenderPass(std::shared_ptr<GLVolumeTexture> own, const VolumeProperty& vp,
                           const LAOParameters& p)
    : GLRenderPass(*own, vp, p) {
  owned_ = std::move(own);
}

GLRenderPass::GLRenderPass(std::shared_ptr<GLPackedTextures> own, const VolumeProperty& vp,
                           const LAOParameters& p)
    : GLRenderPass(*own, vp, p) {
  owned_ = std::move(own);
}

void GLRenderPass::init() {
  vp_.validate();
  params_.validate();
  if (params_.clipPlanes.size() > LAO_MAX_CLIP_PLANES)
    throw Error(
        cat(params_.clipPlanes.size(), " clip planes: the GL renderer takes at most ", LAO_MAX_CLIP_PLANES));
}

void GLRenderPass::setState(const VolumeProperty& vp, const LAOParameters& p) {
  vp_ = vp;
  params_ = p;
  init();
  tableStepFactor_ = -1.0; // the render tables follow the TFs
}

RGBImage GLRenderPass::render(const Camera& camera, const RenderSettings& s, const GLLAOPass* light) const {
  if (packed_) throw Error("GL render: a packed render pass needs the packed LAO pass's light");
  glBindTextureUnit(0, ct_->id());
  program_.set("volume", 0);
  if (light) {
    glBindTextureUnit(1, light->lightTexture());
    program_.set("light", 1);
  }
  return renderImpl(camera, s, light != nullptr);
}

RGBImage GLRenderPass::render(const Camera& camera, const RenderSettings& s,
                              const GLPackedLAOPass* light) const {
  if (!packed_)
    throw Error("GL render: a full-resolution render pass needs the full-resolution LAO pass's light");
  if ((packedTex_->atlasParts() > 1) != (parts_ > 1)) // compiled for the other layout (LAO_ATLAS_PARTS)
    throw Error("GL render: the packed atlas was re-split since this render pass was made: make it again");
  // The units packed_field.glsl declares; the ray caster never reads the reverse index (unit 2).
  const GLuint textures[] = {packedTex_->atlas(), packedTex_->forwardIndex(), packedTex_->blockValues()};
  const char* names[] = {"atlas", "forwardIndex", "blockValues"};
  const int units[] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    glBindTextureUnit(units[i], textures[i]);
    program_.set(names[i], units[i]);
  }
  const int parts = packedTex_->atlasParts();
  if (light) {
    glBindTextureUnit(4, light->atlasLightTexture());
    program_.set("atlasLightTex", 4);
    glBindTextureUnit(5, light->blockLightTexture());
    program_.set("blockLightTex", 5);
  }
  if (parts > 1) { // parts 1-3 at units 6-8 (atlas) and 9-11 (light); part 0 where unused
    for (int part = 1; part < LAO_MAX_ATLAS_PARTS; ++part) {
      const int q = part < parts ? part : 0;
      glBindTextureUnit(5 + part, packedTex_->atlas(q));
      program_.set(cat("atlas", part).c_str(), 5 + part);
      if (!light) continue;
      glBindTextureUnit(8 + part, light->atlasLightTexture(q));
      program_.set(cat("atlasLightTex", part).c_str(), 8 + part);
    }
    program_.set("atlasPartDepth", packedTex_->partDepth());
  }
  program_.set("blocks", blocks_);
  return renderImpl(camera, s, light != nullptr);
}

RGBImage GLRenderPass::renderImpl(const Camera& camera, const RenderSettings& s, bool haveLight) const {
  camera.validate();
  s.validate();
  const bool useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
  if (useLAO && !haveLight) throw Error(cat("shading '", toString(s.shading), "' needs the GL LAO pass"));
  const RenderContext ctx(geometry_, vp_, params_, {huLo_, huHi_}, s); // the CPU renderer's tables
  prepareTargets(ctx, s);
  program_.use();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, table_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  glBindImageTexture(0, image_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  setFrameUniforms(camera, s, ctx);
  glDispatchCompute((s.width + LAO_RENDER_GROUP_X - 1) / LAO_RENDER_GROUP_X,
                    (s.height + LAO_RENDER_GROUP_Y - 1) / LAO_RENDER_GROUP_Y, 1);
  // The read-back below fetches what the image stores wrote.
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT);
  return readImage(s);
}

// The render tables (optical depth per step: they follow the step factor) and the output image (its size).
void GLRenderPass::prepareTargets(const RenderContext& ctx, const RenderSettings& s) const {
  if (s.stepFactor != tableStepFactor_) {
    std::vector<glm::vec4> table, emission;
    for (const RenderSample& e : ctx.table.values) {
      table.push_back(e.colorOpacity);
      emission.emplace_back(e.emission, 0.0f);
    }
    table_ = uploadBuffer(table.data(), table.size() * sizeof(glm::vec4));
    emission_ = uploadBuffer(emission.data(), emission.size() * sizeof(glm::vec4));
    tableSize_ = static_cast<int>(table.size());
    tableStepFactor_ = s.stepFactor;
  }
  if (imageSize_ != glm::ivec2(s.width, s.height)) {
    image_ = newTexture(GL_TEXTURE_2D);
    glTextureStorage2D(image_.id(), 1, GL_RGBA32F, s.width, s.height);
    imageSize_ = {s.width, s.height};
  }
}

// The frame's uniforms: grid and tables, Camera::ray's frame in float, the index transform, shading and
// clip planes.
void GLRenderPass::setFrameUniforms(const Camera& camera, const RenderSettings& s,
                                    const RenderContext& ctx) const {
  const GLProgram& prog = program_;
  const Geometry& g = geometry_;
  prog.set("dims", g.dims);
  prog.set("huLo", huLo_);
  prog.set("tableSize", tableSize_);
  prog.set("size", glm::ivec2(s.width, s.height));
  const glm::dvec3 forward = glm::normalize(camera.focalPoint - camera.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.viewUp));
  const glm::dvec3 up = glm::cross(right, forward);
  prog.set("orthographic", camera.projection == Projection::Orthographic ? 1 : 0);
  prog.set("camPosition", glm::vec3(camera.position));
  prog.set("camForward", glm::vec3(forward));
  prog.set("camRight", glm::vec3(right));
  prog.set("camUp", glm::vec3(up));
  prog.set("parallelScale", static_cast<float>(camera.parallelScale));
  prog.set("tanHalfAngle", static_cast<float>(std::tan(glm::radians(camera.viewAngle / 2.0))));
  const glm::dmat3 toIndex =
      glm::dmat3(glm::dvec3(1.0 / g.spacing.x, 0, 0), glm::dvec3(0, 1.0 / g.spacing.y, 0),
                 glm::dvec3(0, 0, 1.0 / g.spacing.z)) *
      glm::transpose(g.direction);
  prog.set("toIndexDir", glm::mat3(toIndex));
  prog.set("originIndex", glm::vec3(-(toIndex * g.origin)));
  prog.set("indexToPhysDir", ctx.indexToPhysDir);
  prog.set("invSpacing", ctx.invSpacing);
  prog.set("stepLength", static_cast<float>(ctx.step));
  prog.set("shading", static_cast<int>(s.shading)); // LAO_SHADING_* (Renderer.h)
  prog.set("addEmission", ctx.addEmission ? 1 : 0);
  prog.set("ka", ctx.ka);
  prog.set("kd", ctx.kd);
  prog.set("ks", ctx.ks);
  prog.set("specularPower", ctx.sp);
  prog.set("laoNorm", ctx.laoNorm);
  prog.set("exposure", ctx.exposure);
  prog.set("terminationOpacity", static_cast<float>(s.terminationOpacity));
  prog.set("quadraticLight", s.quadraticLight ? 1 : 0);
  prog.set("jitter", s.jitter ? 1 : 0);
  prog.set("background", glm::vec3(s.background));
  prog.set("planeCount", static_cast<int>(ctx.planes.size()));
  std::vector<glm::vec3> normals, origins;
  for (const RenderContext::Plane& pl : ctx.planes) normals.emplace_back(pl.n), origins.emplace_back(pl.o);
  prog.set("planeNormal", normals);
  prog.set("planeOrigin", origins);
}

// The output image read back and quantised to 8 bits per channel, as the CPU renderer does.
RGBImage GLRenderPass::readImage(const RenderSettings& s) const {
  std::vector<glm::vec4> pixels(static_cast<std::size_t>(s.width) * s.height);
  glGetTextureImage(image_.id(), 0, GL_RGBA, GL_FLOAT,
                    static_cast<GLsizei>(pixels.size() * sizeof(glm::vec4)), pixels.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error(cat("GL render failed (GL error 0x", std::hex, e, ")"));
  RGBImage img(s.width, s.height);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const glm::vec4& c = pixels[static_cast<std::size_t>(y) * s.width + x];
      std::uint8_t* px = img.pixel(x, y);
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
    }
  return img;
}

} // namespace lao::gl
