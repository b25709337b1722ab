// LAO pass: CPU reference vs the GL compute pass on the same CT, side by side in one process (issue
// benchmark, not a test). GL runs on whatever headless EGL gives: llvmpipe here, a GPU elsewhere.
// The GL pass computes every voxel; the CPU reference is shown both skipping the voxels no visible cell
// touches (its default) and computing every voxel (the like-for-like row).
// Usage: lao-bench-gl [--input DIR|FILE] [--preset NAME]
#include "GLContext.h"
#include "GLLAOPass.h"
#include "LAOReference.h"
#include "Presets.h"
#include "VolumeIO.h"

#include <epoxy/gl.h>

#include <chrono>
#include <cstdio>
#include <string>

using namespace lao;

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001", preset = "ct-bone";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--preset")
      preset = v;
    else {
      std::fprintf(stderr, "lao-bench-gl: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const Volume ct = readVolume(input).volume;
    Preset p = findPreset(preset);
    auto context = gl::HeadlessContext::create();
    const gl::GLInfo& info = context->info();
    std::printf("input %s: %dx%dx%d, preset %s, R = %.0f mm; GL: %s, %s, OpenGL %s\n", input.c_str(),
                ct.dims().x, ct.dims().y, ct.dims().z, preset.c_str(), p.lao.radius, info.platform.c_str(),
                info.renderer.c_str(), info.version.c_str());
    std::printf("%-24s %-10s %9s %14s %12s %14s\n", "engine", "directions", "time_s", "samples", "samples/s",
                "first_dir_s");
    for (const auto& [family, level] :
         {std::pair{RayFamily::OctahedronVertices, 1}, {RayFamily::IcosahedronVertices, 1}}) {
      p.lao.rayFamily = family;
      p.lao.subdivision = level;
      for (bool skip : {true, false}) {
        const auto t0 = std::chrono::steady_clock::now();
        LAOReference ref(ct, p.volumeProperty, p.lao);
        LAOComputeOptions o;
        o.skipEmpty = skip;
        ref.addDirections(1, o);
        const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ref.computeAll(o);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%-24s %-10d %9.2f %14.4g %12.4g %14.3f\n",
                    skip ? "CPU (skip invisible)" : "CPU (every voxel)", ref.directionCount(), s,
                    ref.raySamples(), ref.raySamples() / s, first);
        std::fflush(stdout);
      }
      const auto t0 = std::chrono::steady_clock::now();
      gl::GLLAOPass pass(ct, p.volumeProperty, p.lao);
      pass.step(0.0);
      const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      pass.computeAll();
      glFinish();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double samples = pass.directionCount() * pass.raySamplesPerDirection();
      std::printf("%-24s %-10d %9.2f %14.4g %12.4g %14.3f\n", "GL (every voxel, <= M)", pass.directionCount(),
                  s, samples, samples / s, first);
      std::fflush(stdout);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-gl: %s\n", e.what());
    return 1;
  }
  return 0;
}
