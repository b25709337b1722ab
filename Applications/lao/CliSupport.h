#pragma once
// Pieces the `lao` subcommands share: the parsed LAO set-up and progress output.
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LODSelection.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/Volume.h"
#include "LAOIO/Presets.h"
#include "LAOPipeline/Pipeline.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace lao {
class PackedVolume;
}

namespace lao::cli {

// What the options ask of the pipeline (lao::Pipeline does the work).
struct Setup {
  Preset preset;
  Settings settings; // every row merged (preset.lao is settings.lao)
  unsigned threads = 0;
  LODOptions lod;
  Engine engine = Engine::Auto;
  int progressive = 0; // 0: all directions
  // --clip-from: the clip planes the light is made for first, before the move to the preset's and --clip's
  // planes re-lights its region (empty: no move).
  std::optional<std::vector<ClipPlane>> clipFrom;
  bool verbose = false;
  bool releaseData = false; // the pipeline drops the CT once packed (Pipeline::setReleaseDataFlag)
  std::size_t memoryLimit = std::numeric_limits<std::size_t>::max(); // --max-memory (renderer caches)
};

// A progress bar on a terminal; a line per quarter otherwise (logs stay readable).
// Whether a progress bar left the terminal line unfinished (an error message then starts a new line).
inline bool& progressLineOpen() {
  static bool open = false;
  return open;
}

class ProgressBar {
public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), tty_(isatty(STDERR_FILENO)) {}
  void operator()(double f) {
    const int pct = static_cast<int>(std::floor(f * 100.0));
    if (tty_) {
      if (pct == last_) return;
      const int w = 30, filled = pct * w / 100;
      std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(filled, '#').c_str(),
                   std::string(w - filled, '.').c_str(), pct);
      progressLineOpen() = pct < 100;
      if (pct >= 100) std::fputc('\n', stderr);
    } else if (pct / 25 != last_ / 25 || last_ < 0) {
      std::fprintf(stderr, "%s %d%%\n", label_.c_str(), pct);
    }
    std::fflush(stderr);
    last_ = pct;
  }

private:
  std::string label_;
  bool tty_;
  int last_ = -1;
};

// `lao render --renderer vtk` (VTKRender.cxx, or a refusal when the build has no VTK renderer); vtkShade:
// `--renderer vtk-shade`, VTK's own gradient shading without LAO.
void requireVTKRenderer(); // throws lao::EnvironmentError without an X server
RGBImage renderWithVTK(const Volume& ct, const Preset& preset, const LightVolume* light, const Camera& camera,
                       const RenderSettings& rs, bool vtkShade);

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace lao::cli
