// `lao render --renderer vtk`: the LAO light drawn by VTK's GPU ray caster, offscreen (Logic/VTK).
#include "CliSupport.h"
#include "Error.h"
#include "LAOVolumeRendering.h"

namespace lao::cli {

void requireVTKRenderer() {
  lao::vtk::requireDisplay();
}

RGBImage renderWithVTK(const Volume& ct, const Preset& preset, const LightVolume* light, const Camera& camera,
                       const RenderSettings& rs) {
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
