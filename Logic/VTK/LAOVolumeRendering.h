#pragma once
// LAO drawn by VTK's own GPU ray caster (vtkGPUVolumeRayCastMapper, the mapper 3D Slicer's volume rendering
// drives). The volume is a 4-component int16 image: HU, then the LAO incident light RGB (16-bit fixed point)
// on the same grid, so
// the light is reconstructed by the same trilinear texture fetch as the HU (no pre-classification fringes).
// Components are independent; a vtkShaderProperty replacement of the per-sample shading
// (//VTK::Shading::Impl) takes colour and opacity from component 0's TF, multiplies the colour by the light
// times the exposure and adds the emission (Eq. 2 with LAO as the ambient term, Eq. 8), exactly as the
// project's own renderer does (Logic/Core/RendererCore.h). Component 1's colour table carries c_E, indexed
// with component 0's table coordinate. Camera changes touch none of this: VTK redraws from its textures.
//
// Geometry: the image holds the spacing (origin 0, no direction); the vtkVolume's UserMatrix is the rigid
// index-axes -> RAS transform (3D Slicer's world), so sample distances and opacity unit distances are in mm.
// VTK 9.1 (Debian) and 9.2+ (3D Slicer 5.8): the replacement reads only in_volume[0], in_volume_scale[0],
// in_volume_bias[0], in_colorTransferFunc_0[c] and in_opacityTransferFunc_0[c], present in both; it calls
// none of VTK's computeColor/computeLighting helpers, whose signatures changed after 9.1.
#include "Camera.h"
#include "Classification.h"
#include "LAOParameters.h"
#include "RGBImage.h"
#include "Renderer.h"
#include "Volume.h"
#include "VolumeProperty.h"

#include <vtkSmartPointer.h>

#include <memory>
#include <string>
#include <vector>

class vtkCamera;
class vtkColorTransferFunction;
class vtkShortArray;
class vtkGPUVolumeRayCastMapper;
class vtkImageData;
class vtkRenderWindow;
class vtkRenderer;
class vtkShaderProperty;
class vtkVolume;
class vtkVolumeProperty;

namespace lao::vtk {

// Our LPS camera as a VTK camera in RAS (same position, focal point, up, angle or parallel scale).
void applyCamera(const Camera& camera, vtkCamera* out);

// The texture data of LAOVolume, 4 x int16 per voxel: HU, then the light RGB in 16-bit fixed point
// (light = value * unit / 32767). Made on any thread (the viewer's worker), so that the UI thread only hands
// the buffer to VTK: no conversion and no copy there.
struct LightTexture {
  std::shared_ptr<std::vector<short>> data;
  int components = 4; // 4: HU + RGB light (LAOVolume); 2: HU + grey light (packGreyLight)
  float unit = 1.0f;  // the largest light value, at least 1
  Geometry geometry;
  short lightRange[2] = {0, 32767}; // the stored light values' [min, max] (packGreyLight)
};
LightTexture packLight(const Volume& ct, const LightVolume& light); // the grids must match (lao::Error)
// HU + the mean of the light's RGB: 3D Slicer's volume rendering draws a 4-component volume as RGBA but
// keeps 2 components independent, so this is the layout its displayable manager can draw with LAO. The light
// loses only the tint emission gives it (grey without emission anyway).
LightTexture packGreyLight(const Volume& ct, const LightVolume& light);

// The LAO per-sample shading (Eq. 2 with LAO as the ambient term, Eq. 8) as the GLSL that replaces VTK's
// //VTK::Shading::Impl; rgbLight: the light is texture components 1..3, else component 1 (grey).
std::string laoShadingImpl(bool rgbLight);
// Installs it on a shader property (LAOVolume's, or a vtkMRMLShaderPropertyNode's in 3D Slicer) with the
// default uniforms; setLAOUniforms sets exposure, the light's unit and range, shading (lao or none) and
// emission.
void setUpLAOShading(vtkShaderProperty* sp, bool rgbLight);
void setLAOUniforms(vtkShaderProperty* sp, const RenderSettings& rs, const LightTexture& light,
                    bool emission);
// c_E (Eq. 8, black when emission is off) over HU [lo, hi] as a colour function over [x0, x1]: the colour
// table of component 1, which the shading indexes with component 0's coordinate.
void emissionToVTK(const LAOParameters& p, double lo, double hi, double x0, double x1,
                   vtkColorTransferFunction* out);

class LAOVolume {
public:
  LAOVolume();
  ~LAOVolume();

  // Data level: the HU component and the geometry; the light starts at 1 (unoccluded).
  void setVolume(const Volume& ct);
  // The light on the CT grid (a Pipeline snapshot); null: `fill` everywhere. Re-uploads the 4-component
  // texture.
  void setLight(const LightVolume* light, float fill = 1.0f);
  // The same from packed data of the current CT (its grid; lao::Error otherwise): VTK reads the buffer in
  // place, which this object keeps alive until the next set*().
  void setLight(const LightTexture& texture);
  // Main TF (component 0) and emission (component 1, Eq. 8), opacity unit distance Delta_0 in mm.
  void setTransferFunctions(const VolumeProperty& vp, const LAOParameters& p);
  // Shading: LAO (the replacement) or None (component 0's TF colour alone, VTK's own per-sample code
  // path replaced the same way with light 1 and exposure 1); exposure and emission as in RenderSettings.
  void setShading(const RenderSettings& rs);
  // During a drag: one trilinear light read instead of RenderSettings::quadraticLight's eight (on a
  // software OpenGL they cost 1.45x a frame) and no jitter; the still frame after it is as the settings say.
  void setInteractive(bool on);
  // Removed half-spaces are never drawn (keep dot(p - origin, n) >= 0, LPS mm), as in the own renderer.
  void setClipPlanes(const std::vector<ClipPlane>& planes);
  void setSampleDistance(double mm);

  vtkVolume* volume() const;
  vtkGPUVolumeRayCastMapper* mapper() const;
  const Geometry& geometry() const { return geometry_; }

private:
  Geometry geometry_;
  HURange range_;
  bool emissionOn_ = false, emissionDrawn_ = true; // the preset's emission TF; RenderSettings::emission
  bool quadratic_ = true, jitter_ = true, interactive_ = false; // RenderSettings; setInteractive
  vtkSmartPointer<vtkImageData> image_;
  vtkSmartPointer<vtkShortArray> scalars_;
  std::shared_ptr<std::vector<short>> texture_; // the buffer scalars_ reads while set by setLight(texture)
  vtkSmartPointer<vtkGPUVolumeRayCastMapper> mapper_;
  vtkSmartPointer<vtkVolumeProperty> property_;
  vtkSmartPointer<vtkVolume> volume_;
};

// An offscreen VTK render window of a given size holding one LAOVolume: the CLI's `--renderer vtk`, the
// tests and the benchmark. Needs an X server (Debian's VTK renders through GLX): throws
// lao::EnvironmentError with one line when there is none or its OpenGL is not enough.
class OffscreenView {
public:
  OffscreenView(int width, int height, const glm::dvec3& background);
  ~OffscreenView();
  void add(LAOVolume& v);
  RGBImage render(const Camera& camera); // renders and reads the frame back (top row first)
  vtkRenderWindow* window() const;
  vtkRenderer* renderer() const;

private:
  vtkSmartPointer<vtkRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
};

// VTK's own gradient-shaded (shade on) or unshaded rendering of the CT alone, one int16 component, with
// the main TF and the shading coefficients of vp: 3D Slicer's default look, the peer LAO is compared with.
// Clip planes: the mapper's own.
vtkSmartPointer<vtkVolume> vtkShadedVolume(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p,
                                           double sampleDistance, bool shade);

// Throws lao::EnvironmentError unless an X display can be opened (VTK would abort without one).
void requireDisplay();

} // namespace lao::vtk
