// LAO pass: CPU reference vs the GL compute pass on the same CT, side by side in one process (issue
// benchmark, not a test). GL runs on whatever headless EGL gives: llvmpipe here, a GPU elsewhere.
// The GL pass computes every voxel; the CPU reference is shown both skipping the voxels no visible cell
// touches (its default) and computing every voxel (the like-for-like row). Then the packed layout under
// auto LOD (the CLI's default 256 MiB budget): the CPU fast method and the GL packed pass (every atlas
// texel, the exact method's blend at every sample).
// Usage: lao-bench-gl [--input DIR|FILE] [--preset NAME] [--engines cpu,cpu-every,gl,cpu-packed,gl-packed]
#include "GLContext.h"
#include "GLLAOPass.h"
#include "GLPackedLAOPass.h"
#include "LAOReference.h"
#include "PackedLAO.h"
#include "Presets.h"
#include "VolumeIO.h"

#include <epoxy/gl.h>

#include <chrono>
#include <cstdio>
#include <string>

using namespace lao;

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001", preset = "ct-bone",
              engines = "cpu,cpu-every,gl,cpu-packed,gl-packed";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--preset")
      preset = v;
    else if (a == "--engines")
      engines = v;
    else {
      std::fprintf(stderr, "lao-bench-gl: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  engines = "," + engines + ",";
  auto run = [&](const char* e) { return engines.find(std::string(",") + e + ",") != std::string::npos; };
  auto since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  try {
    const Volume ct = readVolume(input).volume;
    const BlockPyramid pyramid(ct);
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
        if (!run(skip ? "cpu" : "cpu-every")) continue;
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
      if (run("gl")) {
        const auto t0 = std::chrono::steady_clock::now();
        gl::GLLAOPass pass(ct, p.volumeProperty, p.lao);
        pass.addDirections(1);
        glFinish(); // the first direction done, not queued
        const double first = since(t0);
        pass.computeAll();
        glFinish();
        const double s = since(t0);
        const double samples = pass.directionCount() * pass.raySamplesPerDirection();
        std::printf("%-24s %-10d %9.2f %14.4g %12.4g %14.3f\n", "GL (every voxel, <= M)",
                    pass.directionCount(), s, samples, samples / s, first);
        std::fflush(stdout);
      }
      LODSettings st;
      st.budgetBytes = std::size_t(256) << 20;
      if (run("cpu-packed")) { // LOD selection and packing included: what a TF change costs
        const auto t0 = std::chrono::steady_clock::now();
        const PackedVolume pv(pyramid, selectLOD(pyramid, p.volumeProperty, p.lao, st).level);
        PackedLAO lao(pv, p.volumeProperty, p.lao);
        lao.addDirections(1);
        const double first = since(t0);
        lao.computeAll();
        const double s = since(t0);
        std::printf("%-24s %-10d %9.2f %14.4g %12.4g %14.3f\n", "CPU packed (auto LOD)", lao.directionCount(),
                    s, lao.raySamples(), lao.raySamples() / s, first);
        std::fflush(stdout);
      }
      if (run("gl-packed")) {
        const auto t0 = std::chrono::steady_clock::now();
        const PackedVolume pv(pyramid, selectLOD(pyramid, p.volumeProperty, p.lao, st).level);
        gl::GLPackedLAOPass pass(pv, p.volumeProperty, p.lao);
        pass.addDirections(1);
        glFinish();
        const double first = since(t0);
        pass.computeAll();
        glFinish();
        const double s = since(t0);
        std::printf("%-24s %-10d %9.2f %14s %12s %14.3f  (%zu atlas texels)\n", "GL packed (auto LOD)",
                    pass.directionCount(), s, "-", "-", first, pv.atlas().size());
        std::fflush(stdout);
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-gl: %s\n", e.what());
    return 1;
  }
  return 0;
}
