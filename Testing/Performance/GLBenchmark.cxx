// LAO pass: CPU reference vs the GL compute pass on the same CT, side by side in one process (issue
// benchmark, not a test). GL runs on whatever headless EGL gives: llvmpipe here, a GPU elsewhere.
// The GL pass computes every voxel; the CPU reference is shown both skipping the voxels no visible cell
// touches (its default) and computing every voxel (the like-for-like row). Then the packed layout under
// auto LOD (the CLI's default 256 MiB budget): the CPU fast method and the GL packed pass (every atlas
// texel, the exact method's blend at every sample).
// Usage: lao-bench-gl [--input DIR|FILE] [--preset NAME] [--engines cpu,cpu-every,gl,cpu-packed,gl-packed]
#include "LAOCore/LAOReference.h"
#include "LAOCore/PackedLAO.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLLAOPass.h"
#include "LAOGL/GLPackedLAOPass.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"

#include <epoxy/gl.h>

#include <chrono>
#include <cstdio>
#include <string>

using namespace lao;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void row(const char* engine, int directions, double s, double samples, double first) {
  std::printf("%-24s %-10d %9.2f %14.4g %12.4g %14.3f\n", engine, directions, s, samples, samples / s, first);
  std::fflush(stdout);
}

void cpuRow(const Volume& ct, const Preset& p, bool skip) {
  const auto t0 = std::chrono::steady_clock::now();
  LAOReference ref(ct, p.volumeProperty, p.lao);
  LAOComputeOptions o;
  o.skipEmpty = skip;
  ref.addDirections(1, o);
  const double first = since(t0);
  ref.computeAll(o);
  row(skip ? "CPU (skip invisible)" : "CPU (every voxel)", ref.directionCount(), since(t0), ref.raySamples(),
      first);
}

void glRow(const Volume& ct, const Preset& p) {
  const auto t0 = std::chrono::steady_clock::now();
  gl::GLLAOPass pass(ct, p.volumeProperty, p.lao);
  pass.addDirections(1);
  glFinish(); // the first direction done, not queued
  const double first = since(t0);
  pass.computeAll();
  glFinish();
  row("GL (every voxel, <= M)", pass.directionCount(), since(t0),
      pass.directionCount() * pass.raySamplesPerDirection(), first);
}

// LOD selection and packing included: what a TF change costs.
void cpuPackedRow(const BlockPyramid& pyramid, const Preset& p, const LODSettings& st) {
  const auto t0 = std::chrono::steady_clock::now();
  const PackedVolume pv(pyramid, selectLOD(pyramid, p.volumeProperty, p.lao, st).level);
  PackedLAO lao(pv, p.volumeProperty, p.lao);
  lao.addDirections(1);
  const double first = since(t0);
  lao.computeAll();
  row("CPU packed (auto LOD)", lao.directionCount(), since(t0), lao.raySamples(), first);
}

void glPackedRow(const BlockPyramid& pyramid, const Preset& p, const LODSettings& st) {
  const auto t0 = std::chrono::steady_clock::now();
  const PackedVolume pv(pyramid, selectLOD(pyramid, p.volumeProperty, p.lao, st).level);
  gl::GLPackedLAOPass pass(pv, p.volumeProperty, p.lao);
  pass.addDirections(1);
  glFinish();
  const double first = since(t0);
  pass.computeAll();
  glFinish();
  std::printf("%-24s %-10d %9.2f %14s %12s %14.3f  (%zu atlas texels)\n", "GL packed (auto LOD)",
              pass.directionCount(), since(t0), "-", "-", first, pv.atlas().size());
  std::fflush(stdout);
}
} // namespace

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
    LODSettings st;
    st.budgetBytes = std::size_t(256) << 20;
    for (const auto& [family, level] :
         {std::pair{RayFamily::OctahedronVertices, 1}, {RayFamily::IcosahedronVertices, 1}}) {
      p.lao.rayFamily = family;
      p.lao.subdivision = level;
      if (run("cpu")) cpuRow(ct, p, true);
      if (run("cpu-every")) cpuRow(ct, p, false);
      if (run("gl")) glRow(ct, p);
      if (run("cpu-packed")) cpuPackedRow(pyramid, p, st);
      if (run("gl-packed")) glPackedRow(pyramid, p, st);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-gl: %s\n", e.what());
    return 1;
  }
  return 0;
}
