// Its own file: Xlib.h defines macros (None, Status...) that clash with the project's names.
#include "LAOCore/Error.h"
#include "LAOVTK/LAOVolumeRendering.h"

#include <X11/Xlib.h>

#include <cstdlib>

namespace lao::vtk {

void requireDisplay() {
  // One connection kept for the process: an X server (Xvfb by default) resets when its last client leaves,
  // and a window opened during that reset fails ("bad X server connection") and aborts inside VTK.
  static Display* keepAlive = nullptr;
  if (keepAlive) return;
  const char* name = std::getenv("DISPLAY");
  keepAlive = XOpenDisplay(nullptr);
  if (!keepAlive)
    throw EnvironmentError(cat("the VTK renderer needs an X server and none answers on DISPLAY='",
                               name ? name : "", "' (run under xvfb-run -a, or use the own renderer)"));
}

} // namespace lao::vtk
