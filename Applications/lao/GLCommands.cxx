#include "CliSupport.h"

#include "Error.h"
#include "GLContext.h"
#include "GLLAOPass.h"
#include "GLPackedLAOPass.h"
#include "GLRenderPass.h"

#include <iostream>
#include <memory>

namespace lao::cli {

namespace {
bool softwareRenderer(const std::string& renderer) {
  for (const char* sw : {"llvmpipe", "softpipe", "SwiftShader", "swrast"})
    if (renderer.find(sw) != std::string::npos) return true;
  return false;
}

// A headless context for the chosen back end, or null when the CPU should be used (see CliSupport.h).
std::unique_ptr<gl::HeadlessContext> contextFor(const Setup& s) {
  if (s.backend == "cpu") return nullptr;
  try {
    auto t0 = std::chrono::steady_clock::now();
    auto context = gl::HeadlessContext::create();
    const gl::GLInfo& info = context->info();
    if (s.backend == "auto" && softwareRenderer(info.renderer)) {
      std::cerr << "lao: OpenGL is software rendering (" << info.renderer
                << "): using the faster CPU engine (--backend gl forces GL)\n";
      return nullptr;
    }
    if (s.verbose)
      std::cerr << cat("GL: ", info.platform, ", ", info.renderer, ", OpenGL ", info.version, " (",
                       secondsSince(t0), " s)\n");
    return context;
  } catch (const Error& e) {
    if (s.backend == "gl") throw;
    std::cerr << "lao: GL unavailable (" << e.what() << "); using the CPU engine\n";
    return nullptr;
  }
}

// Runs the first --progressive (or all) directions of a GL pass: one direction, then as many per call as
// take about a quarter second (the packed pass stores once per call into its half-float atlas).
template <typename Pass> int runDirections(Pass& pass, const Setup& s, const std::string& what) {
  const int n = s.progressive ? std::min(s.progressive, pass.directionCount()) : pass.directionCount();
  ProgressBar bar(
      cat(what, " (", n, " of ", pass.directionCount(), " rays, R ", s.preset.lao.radius, " mm)"));
  int chunk = 1;
  while (pass.directionsDone() < n) {
    const int count = std::min(chunk, n - pass.directionsDone());
    const auto tk = std::chrono::steady_clock::now();
    pass.addDirections(count);
    glFinish(); // timing needs the work done, not queued
    const double seconds = secondsSince(tk);
    if (s.verbose)
      std::cerr << cat("GL: directions ", pass.directionsDone() - count + 1, "-", pass.directionsDone(),
                       " in ", seconds, " s\n");
    bar(static_cast<double>(pass.directionsDone()) / n);
    chunk = std::max(1, static_cast<int>(0.25 / std::max(seconds / count, 1e-9)));
  }
  return n;
}
} // namespace

bool computeLAOOnGL(const Volume& ct, const Setup& s, LightVolume* out) {
  const auto context = contextFor(s);
  if (!context) return false;
  auto t0 = std::chrono::steady_clock::now();
  gl::GLLAOPass pass(ct, s.preset.volumeProperty, s.preset.lao);
  if (s.verbose) std::cerr << cat("GL: shaders and uploads in ", secondsSince(t0), " s\n");
  t0 = std::chrono::steady_clock::now();
  const int n = runDirections(pass, s, "LAO on GL");
  std::cerr << cat("LAO (GL): ", n, " directions, ", n * pass.raySamplesPerDirection() / 1e6,
                   " M ray samples (at most) in ", secondsSince(t0), " s on ", context->info().renderer,
                   "\n");
  *out = pass.download();
  return true;
}

bool renderOnGL(const Volume& ct, const Setup& s, const RenderSettings& rs, const Camera& cam, bool needLight,
                RGBImage* img, double* seconds) {
  const auto context = contextFor(s);
  if (!context) return false;
  const gl::GLVolumeTexture volume(ct); // one upload, read by both passes
  std::unique_ptr<gl::GLLAOPass> light;
  if (needLight) {
    const auto t0 = std::chrono::steady_clock::now();
    light = std::make_unique<gl::GLLAOPass>(volume, s.preset.volumeProperty, s.preset.lao);
    const int n = runDirections(*light, s, "LAO on GL");
    std::cerr << cat("LAO (GL): ", n, " directions in ", secondsSince(t0), " s on ", context->info().renderer,
                     "\n");
  }
  const gl::GLRenderPass pass(volume, s.preset.volumeProperty, s.preset.lao);
  const auto t0 = std::chrono::steady_clock::now();
  *img = pass.render(cam, rs, light.get());
  *seconds = secondsSince(t0);
  if (s.verbose) std::cerr << cat("GL: ", gl::uploadedBytes() / 1048576.0, " MiB uploaded\n");
  return true;
}

bool renderPackedOnGL(const PackedVolume& pv, const Setup& s, const RenderSettings& rs, const Camera& cam,
                      bool needLight, RGBImage* img, double* seconds) {
  const auto context = contextFor(s);
  if (!context) return false;
  const gl::GLPackedTextures textures(pv); // one upload, read by both passes
  std::unique_ptr<gl::GLPackedLAOPass> light;
  if (needLight) {
    const auto t0 = std::chrono::steady_clock::now();
    light = std::make_unique<gl::GLPackedLAOPass>(textures, s.preset.volumeProperty, s.preset.lao);
    const int n = runDirections(*light, s, "LAO on GL, packed");
    std::cerr << cat("LAO (GL, packed): ", n, " directions in ", secondsSince(t0), " s on ",
                     context->info().renderer, "\n");
  }
  const gl::GLRenderPass pass(textures, s.preset.volumeProperty, s.preset.lao);
  const auto t0 = std::chrono::steady_clock::now();
  *img = pass.render(cam, rs, light.get());
  *seconds = secondsSince(t0);
  if (s.verbose) std::cerr << cat("GL: ", gl::uploadedBytes() / 1048576.0, " MiB uploaded\n");
  return true;
}

bool packedLightOnGL(const PackedVolume& pv, const Setup& s, std::vector<glm::vec3>* atlasLight,
                     std::vector<glm::vec3>* blockLight) {
  const auto context = contextFor(s);
  if (!context) return false;
  const auto t0 = std::chrono::steady_clock::now();
  gl::GLPackedLAOPass pass(pv, s.preset.volumeProperty, s.preset.lao);
  const int n = runDirections(pass, s, "LAO on GL, packed");
  std::cerr << cat("LAO (GL, packed): ", n, " directions over a ", pv.atlasSize().x, "x", pv.atlasSize().y,
                   "x", pv.atlasSize().z, " atlas in ", secondsSince(t0), " s on ", context->info().renderer,
                   "\n");
  pass.download(atlasLight, blockLight);
  return true;
}

} // namespace lao::cli
