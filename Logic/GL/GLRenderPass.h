#pragma once
// Ray casting on the GPU over the full-resolution volume (Eq. 1, 2), into an offscreen RGBA32F image read
// back as an RGBImage. Same camera model and shading as lao::renderVolume, so the two compare pixel by
// pixel. Needs a current OpenGL >= 4.3 core context.
#include "Camera.h"
#include "GLLAOPass.h"
#include "GLPackedLAOPass.h"
#include "PackedVolume.h"
#include "RGBImage.h"
#include "Renderer.h"

namespace lao::gl {

class GLRenderPass {
public:
  GLRenderPass(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p);
  // The packed multiresolution layout (PackedSource's exact mode: blends, adaptive steps, empty blocks
  // skipped); pv must outlive this object.
  GLRenderPass(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p);
  // light: the LAO pass whose incident light is the ambient term; null when shading uses no LAO. The
  // light's layout must match this pass (full resolution or packed).
  RGBImage render(const Camera& camera, const RenderSettings& settings, const GLLAOPass* light) const;
  RGBImage render(const Camera& camera, const RenderSettings& settings, const GLPackedLAOPass* light) const;

private:
  RGBImage renderImpl(const Camera& camera, const RenderSettings& settings, bool haveLight) const;

  Geometry geometry_;
  VolumeProperty vp_;
  LAOParameters params_;
  int huLo_ = 0, huHi_ = 0;
  bool packed_ = false;
  glm::ivec3 blocks_{0};
  Program program_;
  Texture volume_;                             // full resolution: R16I HU
  Texture atlas_, forward_, reverse_, values_; // packed: PackedVolume's textures
};

} // namespace lao::gl
