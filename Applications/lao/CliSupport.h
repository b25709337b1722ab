#pragma once
// Pieces the `lao` subcommands share: the parsed LAO set-up, progress output, GL back-end selection.
#include "LAOParameters.h"
#include "LODSelection.h"
#include "Presets.h"
#include "RGBImage.h"
#include "Renderer.h"
#include "Volume.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace lao {
class PackedVolume;
}

namespace lao::cli {

struct Setup {
  Preset preset;
  unsigned threads = 0;
  bool lodAuto = false;
  LODSettings lod;
  LightLOD lightLOD;
  std::string backend = "auto";
  int progressive = 0; // 0: all directions
  bool verbose = false;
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

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The GL back end (GLCommands.cxx). Each returns false when the CPU should do the work: --backend cpu, or
// --backend auto with no usable or only software OpenGL (reported on stderr); --backend gl throws instead.
bool computeLAOOnGL(const Volume& ct, const Setup& s, LightVolume* out);
bool renderOnGL(const Volume& ct, const Setup& s, const RenderSettings& rs, const Camera& cam, bool needLight,
                RGBImage* img, double* seconds);
// LAO and ray casting on the packed layout, both on GL.
bool renderPackedOnGL(const PackedVolume& pv, const Setup& s, const RenderSettings& rs, const Camera& cam,
                      bool needLight, RGBImage* img, double* seconds);
// LAO on the packed layout on GL: light per atlas texel and per block.
bool packedLightOnGL(const PackedVolume& pv, const Setup& s, std::vector<glm::vec3>* atlasLight,
                     std::vector<glm::vec3>* blockLight);

} // namespace lao::cli
