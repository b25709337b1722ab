#pragma once
// Ray casting on the GPU over the full-resolution or packed volume (Eq. 1, 2), into an offscreen RGBA32F
// image read back as an RGBImage. Same camera model and shading as lao::renderVolume, so the two compare
// pixel by pixel. A new camera uploads nothing: the render tables and the image stay until the step factor
// or the image size changes. Needs a current OpenGL >= 4.3 core context.
#include "LAOCore/Camera.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Renderer.h"
#include "LAOGL/GLLAOPass.h"
#include "LAOGL/GLPackedLAOPass.h"
#include "LAOGL/GLProgram.h"

#include <memory>

namespace lao {
struct RenderContext; // RendererCore.h
}

namespace lao::gl {

class GLRenderPass {
public:
  // On textures shared with the LAO pass (they must outlive this pass).
  GLRenderPass(const GLVolumeTexture& ct, const VolumeProperty& vp, const LAOParameters& p);
  // The packed multiresolution layout (PackedSource's exact mode: blends, adaptive steps, empty blocks
  // skipped).
  GLRenderPass(const GLPackedTextures& textures, const VolumeProperty& vp, const LAOParameters& p);
  // Uploading their own copies (pv must outlive this object).
  GLRenderPass(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p);
  GLRenderPass(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p);
  // light: the LAO pass whose incident light is the ambient term; null when shading uses no LAO. The
  // light's layout must match this pass (full resolution or packed).
  RGBImage render(const Camera& camera, const RenderSettings& settings, const GLLAOPass* light) const;
  RGBImage render(const Camera& camera, const RenderSettings& settings, const GLPackedLAOPass* light) const;
  // After a region update: the TFs and clip planes of the new state (its tables upload at the next frame).
  void setState(const VolumeProperty& vp, const LAOParameters& p);
  const VolumeProperty& volumeProperty() const { return vp_; }
  const LAOParameters& parameters() const { return params_; }

private:
  RGBImage renderImpl(const Camera& camera, const RenderSettings& settings, bool haveLight) const;
  void prepareTargets(const RenderContext& ctx, const RenderSettings& settings) const;
  void setFrameUniforms(const Camera& camera, const RenderSettings& settings, const RenderContext& ctx) const;
  RGBImage readImage(const RenderSettings& settings) const;

  GLRenderPass(std::shared_ptr<GLVolumeTexture> own, const VolumeProperty& vp, const LAOParameters& p);
  GLRenderPass(std::shared_ptr<GLPackedTextures> own, const VolumeProperty& vp, const LAOParameters& p);
  void init();
  std::shared_ptr<const void> owned_; // the textures of the owning constructors
  const GLVolumeTexture* ct_ = nullptr;
  const GLPackedTextures* packedTex_ = nullptr;
  Geometry geometry_;
  VolumeProperty vp_;
  LAOParameters params_;
  int huLo_ = 0, huHi_ = 0;
  bool packed_ = false;
  glm::ivec3 blocks_{0};
  GLProgram program_;
  int parts_ = 1; // packed: the atlas parts it was compiled for
  // Per step factor: the render tables; per size: the output image.
  mutable double tableStepFactor_ = -1.0;
  mutable Buffer table_, emission_;
  mutable int tableSize_ = 0;
  mutable glm::ivec2 imageSize_{0};
  mutable Texture image_;
};

} // namespace lao::gl
