// `lao render --renderer vtk`: the LAO light drawn by VTK's GPU ray caster, offscreen (Logic/LAOVTK).
#include "CliSupport.h"
#include "LAOCore/Error.h"
#include "LAOVTK/LAOVolumeRendering.h"

#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <algorithm>

namespace lao::cli {

void requireVTKRenderer() {
  lao::vtk::requireDisplay();
}

RGBImage renderWithVTK(const Volume& ct, const Preset& preset, const LightVolume* light, const Camera& camera,
                       const RenderSettings& rs, bool vtkShade) {
  if (vtkShade) { // VTK's own gradient shading of the CT: what 3D Slicer shows by default
    const Geometry& g = ct.geometry;
    vtkSmartPointer<vtkVolume> volume =
        lao::vtk::vtkShadedVolume(ct, preset.volumeProperty, preset.lao,
                                  rs.stepFactor * std::min({g.spacing.x, g.spacing.y, g.spacing.z}), true);
    lao::vtk::OffscreenView view(rs.width, rs.height, rs.background);
    view.renderer()->AddVolume(volume);
    return view.render(camera);
  }
  lao::vtk::LAOVolume volume;
  volume.setVolume(ct);
  volume.setLight(light);
  volume.setTransferFunctions(preset.volumeProperty, preset.lao);
  volume.setShading(rs);
  volume.setClipPlanes(preset.lao.clipPlanes);
  lao::vtk::OffscreenView view(rs.width, rs.height, rs.background);
  view.add(volume);
  return view.render(camera);
}

} // namespace lao::cli
