#pragma once
// LAO as VTK's GPU ray caster (vtkGPUVolumeRayCastMapper, the mapper of 3D Slicer's 3D view) draws it: the
// one presentation every VTK front end uses (the viewer, `lao render --renderer vtk`, the 3D Slicer logic).
// From a DisplayVolume (the CT and its light, packed on the worker) it fills the image, a volume property
// and a shader property whose replacement of //VTK::Shading::Impl (Resources/Shaders/vtk_lao_shading_*.glsl)
// shades each sample as the project's own renderer does (Logic/LAOCore/RendererCore.h): the main TF's colour
// and opacity, the LAO light as the ambient term (Eq. 2) with the shading modes of RenderSettings (lao,
// phong, lao+phong, none: the gradient from the HU of the quadratic read's eight corners), and the emission
// c_E (Eq. 8: emissionStrength, tabulated once in emissionTable()).
//
// Layouts (DisplayVolume.h): RGB (HU + light RGB, 4 components) is drawn dependent, as 3D Slicer's
// displayable manager forces for 4 components: VTK then builds one colour table over component 0's range
// (the HU: the main TF's colour as it is) and one opacity table over component 3's range, so the opacity
// is remapped from the HU range to that one. Grey (HU + grey light) is drawn independent. In both the
// replacement reads the tables with component 0's coordinate and the emission from a uniform table.
//
// Placement: Physical — the image has the spacing in mm and origin 0, rigidIndexToRAS() places the
// vtkVolume (VTK 9.1's GPU ray caster ignores an image's direction); IJK — the image has spacing 1, as a
// 3D Slicer volume node's, whose IJKToRAS places it: unit distances are then in voxels of that grid.
// VTK 9.1 (Debian) and 9.2+ (3D Slicer 5.8): the replacement reads only in_volume[0] (SNORM16 texels),
// in_cellStep[0], g_dataPos, g_dirStep and the tables of input 0, present in both.
#include "LAOCore/DisplayVolume.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/VolumeProperty.h"

#include <vtkSmartPointer.h>

#include <array>
#include <string>
#include <vector>

class vtkImageData;
class vtkMatrix4x4;
class vtkPlaneCollection;
class vtkShaderProperty;
class vtkVolumeProperty;

namespace lao::vtk {

enum class Placement { Physical, IJK };

// c_E (Eq. 8) sampled at kEmissionTableSize points over [lo, hi] HU (the emission functions' nodes,
// constant beyond), black when emission is off.
constexpr int kEmissionTableSize = 128;
struct EmissionTable {
  double lo = 0.0, hi = 1.0;
  std::array<std::array<float, 3>, kEmissionTableSize> rgb{};
  bool on = false;
};
EmissionTable emissionTable(const LAOParameters& p);

// What the shading replacement is compiled for: its #defines (vtk_lao_shading_dec.glsl). VTK compiles
// each variant once and keeps it (its shader cache), so switching back is free.
struct ShadingVariant {
  bool rgb = true, useLight = true, phong = true, emission = false, quadratic = true, jitter = true,
       flat = false, compositable = false;
  bool operator==(const ShadingVariant& o) const;
  bool operator!=(const ShadingVariant& o) const { return !(*this == o); }
};
// The GLSL the presentation installs (the Dec, Impl and Exit replacements), with its #defines.
std::string laoShadingDeclarations(const ShadingVariant& v);
std::string laoShadingImplementation();
std::string laoShadingExit();

class LAOPresentation {
public:
  // property / shader: the objects to fill (a 3D Slicer node's); null: its own.
  explicit LAOPresentation(Placement placement, vtkVolumeProperty* property = nullptr,
                           vtkShaderProperty* shader = nullptr);
  ~LAOPresentation();
  LAOPresentation(const LAOPresentation&) = delete;
  LAOPresentation& operator=(const LAOPresentation&) = delete;

  // The image reads d's buffer in place (kept alive while VTK holds the array).
  void setDisplayVolume(const DisplayVolume& d);
  // Main TF (colour, opacity, the shading coefficients) and the LAO parameters (emission, Delta_0).
  void setTransferFunctions(const VolumeProperty& vp, const LAOParameters& p);
  // Shading mode, exposure, emission, quadratic light read and jitter (Renderer.h).
  void setRenderSettings(const RenderSettings& rs);
  // Until the next setDisplayVolume: light `f` everywhere instead of the stored light (0: off). After a
  // change, so light of the previous state is never shown, at the cost of a uniform.
  void setFlatLight(float f);
  // During a drag: one trilinear light read, no jitter and lao+phong drawn as lao (the gradient's six
  // texture reads a sample); the still frame after it is as the settings say.
  void setInteractive(bool on);
  // For sort-last compositing (ParaView's IceT blends 8-bit premultiplied pieces without clamping): the
  // ray's colour is clamped to its opacity, since exposure and emission can make it exceed it, which IceT's
  // "over" would wrap. Off (the default) for a frame shown as it is.
  void setCompositable(bool on);

  vtkImageData* image() const;
  vtkVolumeProperty* property() const;
  vtkShaderProperty* shaderProperty() const;
  const DisplayVolume& displayVolume() const { return display_; }
  // The sample distance of RenderSettings::stepFactor in the image's units (mm or voxels).
  double sampleDistance() const;

private:
  void updateProperty();
  void updateUniforms();
  void updateShader(); // installs the replacement of the current variant when it changed
  Placement placement_;
  DisplayVolume display_;
  VolumeProperty vp_;
  LAOParameters lao_;
  RenderSettings rs_;
  bool interactive_ = false;
  bool compositable_ = false;
  float flat_ = 0.0f;
  ShadingVariant installed_;
  bool shaderInstalled_ = false;
  vtkSmartPointer<vtkImageData> image_;
  vtkSmartPointer<vtkVolumeProperty> property_;
  vtkSmartPointer<vtkShaderProperty> shader_;
};

// Index axes -> RAS without the spacing (Placement::Physical's vtkVolume UserMatrix).
vtkSmartPointer<vtkMatrix4x4> rigidIndexToRAS(const Geometry& g);
// Clip planes (LPS; keep dot(p - origin, n) >= 0) as VTK planes in RAS, which keep the same side.
void toVTKPlanes(const std::vector<ClipPlane>& planes, vtkPlaneCollection* out);

} // namespace lao::vtk
