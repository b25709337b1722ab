#include "GLRenderPass.h"

#include "Error.h"
#include "GLContext.h"
#include "GLProgram.h"
#include "MultiresConstants.h"
#include "RendererCore.h"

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
  program_ = computeProgram("raycast.comp", {"LAO_PACKED 1"});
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

RGBImage GLRenderPass::render(const Camera& camera, const RenderSettings& s, const GLLAOPass* light) const {
  if (packed_) throw Error("GL render: a packed render pass needs the packed LAO pass's light");
  glBindTextureUnit(0, ct_->id());
  glUseProgram(program_.id());
  glUniform1i(glGetUniformLocation(program_.id(), "volume"), 0);
  if (light) {
    glBindTextureUnit(1, light->lightTexture());
    glUniform1i(glGetUniformLocation(program_.id(), "light"), 1);
  }
  return renderImpl(camera, s, light != nullptr);
}

RGBImage GLRenderPass::render(const Camera& camera, const RenderSettings& s,
                              const GLPackedLAOPass* light) const {
  if (!packed_)
    throw Error("GL render: a full-resolution render pass needs the full-resolution LAO pass's light");
  const GLuint prog = program_.id();
  glUseProgram(prog);
  const GLuint textures[] = {packedTex_->atlas(), packedTex_->forwardIndex(), packedTex_->reverseIndex(),
                             packedTex_->blockValues()};
  const char* names[] = {"atlas", "forwardIndex", "reverseIndex", "blockValues"};
  for (int u = 0; u < 4; ++u) {
    glBindTextureUnit(u, textures[u]);
    glUniform1i(glGetUniformLocation(prog, names[u]), u);
  }
  if (light) {
    glBindTextureUnit(4, light->atlasLightTexture());
    glUniform1i(glGetUniformLocation(prog, "atlasLightTex"), 4);
    glBindTextureUnit(5, light->blockLightTexture());
    glUniform1i(glGetUniformLocation(prog, "blockLightTex"), 5);
  }
  glUniform3i(glGetUniformLocation(prog, "blocks"), blocks_.x, blocks_.y, blocks_.z);
  return renderImpl(camera, s, light != nullptr);
}

RGBImage GLRenderPass::renderImpl(const Camera& camera, const RenderSettings& s, bool haveLight) const {
  camera.validate();
  s.validate();
  const bool useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
  if (useLAO && !haveLight) throw Error(cat("shading '", toString(s.shading), "' needs the GL LAO pass"));
  const RenderContext ctx(geometry_, vp_, params_, {huLo_, huHi_}, s); // the CPU renderer's tables
  if (s.stepFactor != tableStepFactor_) { // optical depth per step: the tables follow the step factor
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
  const Texture& image = image_;

  const GLuint prog = program_.id();
  glUseProgram(prog);
  auto loc = [&](const char* n) { return glGetUniformLocation(prog, n); };
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, table_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, emission_.id());
  glBindImageTexture(0, image.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  const Geometry& g = geometry_;
  glUniform3i(loc("dims"), g.dims.x, g.dims.y, g.dims.z);
  glUniform1i(loc("huLo"), huLo_);
  glUniform1i(loc("tableSize"), tableSize_);
  glUniform2i(loc("size"), s.width, s.height);
  // Camera::ray's frame, in float.
  const glm::dvec3 forward = glm::normalize(camera.focalPoint - camera.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.viewUp));
  const glm::dvec3 up = glm::cross(right, forward);
  glUniform1i(loc("orthographic"), camera.projection == Projection::Orthographic);
  glUniform3fv(loc("camPosition"), 1, glm::value_ptr(glm::vec3(camera.position)));
  glUniform3fv(loc("camForward"), 1, glm::value_ptr(glm::vec3(forward)));
  glUniform3fv(loc("camRight"), 1, glm::value_ptr(glm::vec3(right)));
  glUniform3fv(loc("camUp"), 1, glm::value_ptr(glm::vec3(up)));
  glUniform1f(loc("parallelScale"), static_cast<float>(camera.parallelScale));
  glUniform1f(loc("tanHalfAngle"), static_cast<float>(std::tan(glm::radians(camera.viewAngle / 2.0))));
  const glm::dmat3 toIndex =
      glm::dmat3(glm::dvec3(1.0 / g.spacing.x, 0, 0), glm::dvec3(0, 1.0 / g.spacing.y, 0),
                 glm::dvec3(0, 0, 1.0 / g.spacing.z)) *
      glm::transpose(g.direction);
  glUniformMatrix3fv(loc("toIndexDir"), 1, GL_FALSE, glm::value_ptr(glm::mat3(toIndex)));
  glUniform3fv(loc("originIndex"), 1, glm::value_ptr(glm::vec3(-(toIndex * g.origin))));
  glUniformMatrix3fv(loc("indexToPhysDir"), 1, GL_FALSE, glm::value_ptr(glm::mat3(g.direction)));
  glUniform3fv(loc("invSpacing"), 1, glm::value_ptr(glm::vec3(1.0 / g.spacing)));
  glUniform1f(loc("stepLength"), static_cast<float>(ctx.step));
  glUniform1i(loc("shading"), static_cast<int>(s.shading));
  glUniform1i(loc("addEmission"), ctx.addEmission);
  glUniform1f(loc("ka"), ctx.ka);
  glUniform1f(loc("kd"), ctx.kd);
  glUniform1f(loc("ks"), ctx.ks);
  glUniform1f(loc("specularPower"), ctx.sp);
  glUniform1f(loc("laoNorm"), ctx.laoNorm);
  glUniform1f(loc("exposure"), ctx.exposure);
  glUniform1f(loc("terminationOpacity"), static_cast<float>(s.terminationOpacity));
  glUniform3fv(loc("background"), 1, glm::value_ptr(glm::vec3(s.background)));
  glUniform1i(loc("planeCount"), static_cast<int>(ctx.planes.size()));
  std::vector<glm::vec3> normals, origins;
  for (const RenderContext::Plane& pl : ctx.planes) normals.emplace_back(pl.n), origins.emplace_back(pl.o);
  if (!normals.empty()) {
    glUniform3fv(loc("planeNormal"), static_cast<GLsizei>(normals.size()), glm::value_ptr(normals[0]));
    glUniform3fv(loc("planeOrigin"), static_cast<GLsizei>(origins.size()), glm::value_ptr(origins[0]));
  }
  glDispatchCompute((s.width + 7) / 8, (s.height + 7) / 8, 1);
  // The read-back below fetches what the image stores wrote.
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT);
  std::vector<glm::vec4> pixels(static_cast<std::size_t>(s.width) * s.height);
  glGetTextureImage(image.id(), 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(pixels.size() * sizeof(glm::vec4)),
                    pixels.data());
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
