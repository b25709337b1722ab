// LAO in VTK's GPU ray caster against VTK's own modes (issue benchmark, not a test), side by side in one run
// on the same CT, image size (512x512) and sample distance (half the smallest spacing):
//   - per frame over a 10-frame camera orbit: VTK unshaded, VTK gradient-shaded (both VTK's own shader on the
//     int16 CT), the LAO VTK view (4-component volume, LAO shading replacement);
//   - the time from a TF change to the first LAO-shaded VTK frame and to all directions (auto LOD,
//   progressive
//     steps of --step-seconds, the view refreshed after each step as the viewer does);
//   - the own CPU renderer's frame for reference.
// VTK needs an X server here:
//   xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" build/Testing/Performance/lao-bench-vtk [--input DIR]
//     [--frames N] [--preset P] [--rays FAMILY:LEVEL] [--step-seconds S]
#include "LAOCore/Camera.h"
#include "LAOCore/Renderer.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOVTK/LAOVolumeRendering.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

using namespace lao;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Renders `frames` frames of an orbit (2 degrees apart, so every frame is a new camera); seconds per frame.
double orbit(vtkRenderWindow* window, vtkRenderer* renderer, int frames) {
  window->Render(); // shaders compiled, textures uploaded: not part of the frame time
  const auto t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    renderer->GetActiveCamera()->Azimuth(2.0);
    window->Render();
  }
  return since(t0) / frames;
}

RayFamily familyOf(const std::string& s, int* level) {
  const auto colon = s.find(':');
  *level = colon == std::string::npos ? 1 : std::stoi(s.substr(colon + 1));
  return parseRayFamily(s.substr(0, colon));
}
// VTK's own modes on the int16 CT (one component), as 3D Slicer's default volume rendering.
void vtkRows(const Volume& ct, const Preset& preset, double sampleDistance, const Camera& cam, int frames) {
  const VolumeProperty& vp = preset.volumeProperty;
  vtkSmartPointer<vtkVolume> volume = lao::vtk::vtkShadedVolume(ct, vp, preset.lao, sampleDistance, false);
  vtkVolumeProperty* property = volume->GetProperty();
  lao::vtk::OffscreenView view(512, 512, glm::dvec3(0.0));
  view.renderer()->AddVolume(volume);
  lao::vtk::applyCamera(cam, view.renderer()->GetActiveCamera());
  view.renderer()->ResetCameraClippingRange();
  for (int shade = 0; shade < 2; ++shade) {
    property->SetShade(shade);
    std::printf("%-48s %12.3f\n", shade ? "VTK GPU ray cast, gradient shading" : "VTK GPU ray cast, unshaded",
                orbit(view.window(), view.renderer(), frames));
    std::fflush(stdout);
  }
}

// The LAO VTK view, driven by the pipeline as the viewer drives it, and the own renderer's frame.
void laoRows(std::shared_ptr<const Volume> ct, const Preset& preset, const Camera& cam, int frames,
             double stepSeconds) {
  const VolumeProperty& vp = preset.volumeProperty;
  // The LAO VTK view, driven by the pipeline as the viewer drives it. Start from another TF (soft tissue)
  // with its light complete, then change the TF: the clock runs from the change.
  Pipeline pipeline;
  LODOptions lod;
  lod.mode = LODMode::Auto;
  lod.settings.budgetBytes = 256u << 20;
  pipeline.setEngine(Engine::CPU);
  pipeline.setLOD(lod);
  pipeline.setVolume(ct);
  pipeline.setVolumeProperty(findPreset("ct-soft-tissue").volumeProperty);
  pipeline.setParameters(preset.lao);
  pipeline.computeAll();
  lao::vtk::LAOVolume lao;
  lao.setVolume(*ct);
  lao.setLight(pipeline.light().light.get());
  RenderSettings rs;
  rs.width = rs.height = 512;
  lao.setTransferFunctions(vp, preset.lao);
  lao.setShading(rs);
  lao::vtk::OffscreenView view(512, 512, glm::dvec3(0.0));
  view.add(lao);
  lao::vtk::applyCamera(cam, view.renderer()->GetActiveCamera());
  view.renderer()->ResetCameraClippingRange();
  view.window()->Render();

  const auto t0 = std::chrono::steady_clock::now();
  pipeline.setVolumeProperty(vp); // the TF change
  lao.setTransferFunctions(vp, preset.lao);
  double first = -1.0, lightSeconds = 0.0, frameSeconds = 0.0;
  int steps = 0;
  for (PipelineProgress p; !p.complete(); ++steps) {
    p = pipeline.step(stepSeconds);
    const auto tl = std::chrono::steady_clock::now();
    lao.setLight(pipeline.light().light.get());
    lightSeconds += since(tl);
    const auto tf = std::chrono::steady_clock::now();
    view.window()->Render();
    frameSeconds += since(tf);
    if (first < 0.0) first = since(t0);
  }
  const double all = since(t0);
  std::printf("%-48s %12.3f\n", "LAO VTK view (4-component volume, LAO shading)",
              orbit(view.window(), view.renderer(), frames));
  RenderSettings look = rs; // the default look of every front end: LAO with the diffuse term
  look.shading = Shading::LAOPhong;
  lao.setShading(look);
  std::printf("%-48s %12.3f\n", "LAO VTK view, lao+phong (the default look)",
              orbit(view.window(), view.renderer(), frames));
  look.shading = Shading::LAO;
  lao.setInteractive(true);
  lao.setShading(look);
  std::printf("%-48s %12.3f\n", "LAO VTK view, LAO shading, during a drag",
              orbit(view.window(), view.renderer(), frames));
  lao.setInteractive(false);
  lao.setShading(rs);
  std::printf(
      "TF change -> first LAO-shaded VTK frame: %.2f s; -> all %d directions: %.2f s (%d steps of %.2f s;"
      " light to VTK %.2f s, frames %.2f s in all)\n",
      first, pipeline.light().total, all, steps, stepSeconds, lightSeconds, frameSeconds);
  if (pipeline.lodSelection())
    std::printf("auto LOD: reduction %.1fx, %zu points lit\n", pipeline.lodSelection()->reduction,
                pipeline.pointsTraced());

  // The own CPU renderer on the same view and light (packed, as the pipeline holds it).
  const auto tr = std::chrono::steady_clock::now();
  pipeline.render(cam, rs);
  std::printf("%-48s %12.3f\n", "own CPU renderer, packed, LAO (one frame)", since(tr));
}
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001", presetName = "ct-bone",
              rays = "icosahedron-vertices:1";
  int frames = 10;
  double stepSeconds = 0.25;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--frames")
      frames = std::stoi(v);
    else if (a == "--preset")
      presetName = v;
    else if (a == "--rays")
      rays = v;
    else if (a == "--step-seconds")
      stepSeconds = std::stod(v);
  }
  try {
    lao::vtk::requireDisplay();
    const auto ct = std::make_shared<const Volume>(readVolume(input).volume);
    const Geometry& g = ct->geometry;
    Preset preset = findPreset(presetName);
    preset.lao.rayFamily = familyOf(rays, &preset.lao.subdivision);
    const double sampleDistance = 0.5 * std::min({g.spacing.x, g.spacing.y, g.spacing.z});
    const Camera cam = Camera::fromView(ViewPreset::Anterior, g, Projection::Orthographic);
    std::printf("input %s: %dx%dx%d, %s, %s, 512x512, sample distance %.3f mm, %d-frame orbit\n",
                input.c_str(), g.dims.x, g.dims.y, g.dims.z, presetName.c_str(), rays.c_str(), sampleDistance,
                frames);
    std::printf("%-48s %12s\n", "renderer", "per_frame_s");

    vtkRows(*ct, preset, sampleDistance, cam, frames);
    laoRows(ct, preset, cam, frames, stepSeconds);
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-vtk: %s\n", e.what());
    return 1;
  }
  return 0;
}
