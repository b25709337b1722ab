// Peer baseline (issue benchmark, not a test): VTK's vtkGPUVolumeRayCastMapper on the same CT, TF, image
// size (512x512) and sample distance (half the in-plane spacing) as the LAO renderers, side by side with
// the CPU renderer in one run. VTK needs an X server here:
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/Testing/Performance/lao-bench-vtk [--input DIR] [--frames
//   N]
#include "Camera.h"
#include "LAOReference.h"
#include "Presets.h"
#include "Renderer.h"
#include "VolumeIO.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShortArray.h>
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
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001";
  int frames = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--input"))
      input = argv[i + 1];
    else if (!std::strcmp(argv[i], "--frames"))
      frames = std::stoi(argv[i + 1]);
  }
  try {
    const Volume ct = readVolume(input).volume;
    const Geometry& g = ct.geometry;
    const Preset p = findPreset("ct-bone");
    const VolumeProperty& vp = p.volumeProperty;
    // The CT as vtkImageData (axis-aligned here: VTK 9.1's image data has no direction matrix).
    vtkNew<vtkImageData> image;
    image->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
    image->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
    image->SetOrigin(g.origin.x, g.origin.y, g.origin.z);
    vtkNew<vtkShortArray> scalars;
    scalars->SetNumberOfTuples(static_cast<vtkIdType>(ct.voxels.size()));
    std::memcpy(scalars->GetPointer(0), ct.voxels.data(), ct.voxels.size() * sizeof(short));
    image->GetPointData()->SetScalars(scalars);

    vtkNew<vtkColorTransferFunction> color;
    for (const ColorPoint& c : vp.color.points) color->AddRGBPoint(c.x, c.rgb.r, c.rgb.g, c.rgb.b);
    vtkNew<vtkPiecewiseFunction> opacity;
    for (const ScalarPoint& o : vp.scalarOpacity.points) opacity->AddPoint(o.x, o.y);
    vtkNew<vtkVolumeProperty> property;
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetInterpolationTypeToLinear();
    property->SetScalarOpacityUnitDistance(
        std::min({g.spacing.x, g.spacing.y, g.spacing.z})); // LAO's Delta_0
    property->SetAmbient(vp.ambient);
    property->SetDiffuse(vp.diffuse);
    property->SetSpecular(vp.specular);
    property->SetSpecularPower(vp.specularPower);
    vtkNew<vtkGPUVolumeRayCastMapper> mapper;
    mapper->SetInputData(image);
    mapper->AutoAdjustSampleDistancesOff();
    mapper->SetSampleDistance(static_cast<float>(0.5 * g.spacing.x));
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    vtkNew<vtkRenderer> renderer;
    renderer->AddVolume(volume);
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetSize(512, 512);
    window->AddRenderer(renderer);
    // The LAO camera: anterior view, orthographic, same focal point and scale.
    const Camera cam = Camera::fromView(ViewPreset::Anterior, g, Projection::Orthographic);
    vtkCamera* vc = renderer->GetActiveCamera();
    vc->ParallelProjectionOn();
    vc->SetPosition(cam.position.x, cam.position.y, cam.position.z);
    vc->SetFocalPoint(cam.focalPoint.x, cam.focalPoint.y, cam.focalPoint.z);
    vc->SetViewUp(cam.viewUp.x, cam.viewUp.y, cam.viewUp.z);
    vc->SetParallelScale(cam.parallelScale);
    renderer->ResetCameraClippingRange();

    std::printf("input %s: %dx%dx%d, ct-bone, 512x512, sample distance %.3f mm; VTK renderer: %s\n",
                input.c_str(), g.dims.x, g.dims.y, g.dims.z, 0.5 * g.spacing.x,
                window->ReportCapabilities() ? "see below" : "");
    std::printf("%-40s %10s %12s\n", "renderer", "first_s", "per_frame_s");
    for (int shade = 0; shade < 2; ++shade) {
      property->SetShade(shade);
      auto t0 = std::chrono::steady_clock::now();
      window->Render();
      const double first = since(t0);
      t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < frames; ++f) {
        vc->Azimuth(0.01); // a camera change: every frame is rendered again
        window->Render();
      }
      std::printf("%-40s %10.2f %12.3f\n",
                  shade ? "VTK GPU ray cast, gradient shading" : "VTK GPU ray cast, unshaded", first,
                  since(t0) / frames);
      std::fflush(stdout);
    }
    // The LAO CPU renderer on the same view (sample distance 0.5 x the smallest spacing = the same here).
    LAOReference lao(ct, vp, p.lao);
    auto t0 = std::chrono::steady_clock::now();
    lao.computeAll();
    std::printf("%-40s %10.2f %12s\n", "LAO CPU pass, 18 directions", since(t0), "-");
    RenderSettings rs;
    rs.width = rs.height = 512;
    for (Shading sh : {Shading::None, Shading::Phong, Shading::LAO, Shading::LAOPhong}) {
      rs.shading = sh;
      t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < frames; ++f) renderVolume(ct, vp, p.lao, &lao.result(), cam, rs);
      std::printf("%-40s %10s %12.3f\n", (std::string("LAO CPU renderer, ") + toString(sh)).c_str(), "-",
                  since(t0) / frames);
      std::fflush(stdout);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-vtk: %s\n", e.what());
    return 1;
  }
  return 0;
}
