#pragma once
// LAO drawn by VTK's own GPU ray caster (vtkGPUVolumeRayCastMapper, the mapper 3D Slicer's volume rendering
// drives) in the project's own VTK views (the viewer, `lao render --renderer vtk`, the tests): a mapper and
// a vtkVolume around the one presentation (LAOPresentation.h, Placement::Physical), the mapper's own
// clipping planes (sample-exact cut faces) and no VTK jitter (the replacement jitters as the own renderers).
// Camera changes touch none of this: VTK redraws from its textures.
#include "LAOCore/Camera.h"
#include "LAOCore/Classification.h"
#include "LAOCore/DisplayVolume.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"
#include "LAOVTK/LAOPresentation.h"

#include <vtkSmartPointer.h>

#include <memory>
#include <string>
#include <vector>

class vtkCamera;
class vtkGPUVolumeRayCastMapper;
class vtkRenderWindow;
class vtkRenderer;
class vtkVolume;

namespace lao::vtk {

// Our LPS camera as a VTK camera in RAS (same position, focal point, up, angle or parallel scale).
void applyCamera(const Camera& camera, vtkCamera* out);

class LAOVolume {
public:
  LAOVolume();
  ~LAOVolume();

  // Data level: the CT (shared, not copied) and its geometry; the light starts at 1 (unoccluded). Drawn on
  // displayGrid(ct grid, step) (DisplayVolume.h): a view within a memory limit.
  void setVolume(std::shared_ptr<const Volume> ct, int step = 1);
  void setVolume(const Volume& ct); // a copy
  // The light on the display grid (a Pipeline snapshot), packed here; null: `fill` everywhere (a uniform when
  // the CT's packed volume is there already: nothing is re-uploaded).
  void setLight(const LightVolume* light, float fill = 1.0f);
  // Light packed on the worker for the current CT (its grid; lao::Error otherwise): VTK reads the buffer in
  // place.
  void setLight(const DisplayVolume& display);
  // Main TF (colour, opacity, shading coefficients) and the LAO parameters (emission, Delta_0).
  void setTransferFunctions(const VolumeProperty& vp, const LAOParameters& p);
  // Every RenderSettings shading mode (lao, phong, lao+phong, none), exposure, emission, light read,
  // jitter and the sample distance of stepFactor.
  void setShading(const RenderSettings& rs);
  // During a drag: one trilinear light read instead of eight, no jitter and lao+phong drawn as lao (on a
  // software OpenGL the frame is 1.8x (light reads) and 2.6x (gradient) faster); the still frame after it is
  // as the settings say.
  void setInteractive(bool on);
  // The colour clamped to the opacity for sort-last compositing (LAOPresentation::setCompositable).
  void setCompositable(bool on);
  // Removed half-spaces are never drawn (keep dot(p - origin, n) >= 0, LPS mm), as in the own renderer.
  void setClipPlanes(const std::vector<ClipPlane>& planes);
  void setSampleDistance(double mm);

  vtkVolume* volume() const;
  vtkGPUVolumeRayCastMapper* mapper() const;
  const Geometry& geometry() const { return geometry_; }
  const LAOPresentation& presentation() const { return presentation_; }

private:
  DisplayOptions options() const; // the display grid's step
  Geometry geometry_;             // the display grid
  int step_ = 1;
  std::shared_ptr<const Volume> ct_;
  LAOParameters lao_;
  LAOPresentation presentation_;
  vtkSmartPointer<vtkGPUVolumeRayCastMapper> mapper_;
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
