// Built when VTK's OpenGL volume rendering is not available: --renderer vtk is refused with one line.
#include "CliSupport.h"
#include "LAOCore/Error.h"

namespace lao::cli {

void requireVTKRenderer() {
  throw EnvironmentError("this lao was built without VTK (Debian's libvtk9-dev): --renderer vtk is not "
                         "available, the own renderer is");
}

RGBImage renderWithVTK(const Volume&, const Preset&, const LightVolume*, const Camera&,
                       const RenderSettings&) {
  requireVTKRenderer();
  return {};
}

} // namespace lao::cli
