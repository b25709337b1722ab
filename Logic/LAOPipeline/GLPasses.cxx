// The GL passes behind LAOPass: full resolution (GLLAOPass) and packed (GLPackedLAOPass), with GLRenderPass
// as their renderer. Every call needs the pass's context current on this thread (the pipeline makes it so).
#include "LAOGL/GLLAOPass.h"
#include "LAOGL/GLPackedLAOPass.h"
#include "LAOGL/GLRenderPass.h"
#include "LAOPipeline/PassImpl.h"

#include <epoxy/gl.h>

namespace lao {
namespace {

// GL dispatches one direction at a time, so a cancel is seen between directions.
template <typename Pass> bool glDirections(Pass& pass, int n, const LAOComputeOptions& o) {
  for (int i = 0; i < n; ++i) {
    if (o.cancel && o.cancel->load()) return false;
    pass.addDirections(1);
    glFinish(); // the timing of step() needs the work done, not queued
    if (o.progress) o.progress(static_cast<double>(i + 1) / n);
  }
  return true;
}

// The renderer of either layout: GLRenderPass reads the textures the pass was made on.
template <typename Pass, typename Textures> class GLRenderer final : public FrameRenderer {
public:
  GLRenderer(const Pass& pass, const Textures& textures, const PassInputs& in)
      : pass_(pass), render_(textures, in.vp, in.lao) {}
  RGBImage render(const Camera& camera, const RenderSettings& rs, bool needLight, std::size_t,
                  RenderStats* stats) override {
    RGBImage img = render_.render(camera, rs, needLight ? &pass_ : nullptr);
    if (stats) stats->samples = 0; // not counted on the GPU
    return img;
  }

private:
  const Pass& pass_;
  gl::GLRenderPass render_;
};

class GLFullPass final : public LAOPass {
public:
  GLFullPass(const PassInputs& in, const gl::GLVolumeTexture& ct)
      : in_(in), ct_(ct), lao_(ct, in.vp, in.lao) {}
  int directionCount() const override { return lao_.directionCount(); }
  int directionsDone() const override { return lao_.directionsDone(); }
  bool addDirections(int n, const LAOComputeOptions& o) override { return glDirections(lao_, n, o); }
  LightVolume lightOnGrid() override { return lao_.download(); }
  // An upper bound: voxels x samples per ray (M + 1), as the GPU does not count.
  double raySamples() const override { return lao_.raySamplesPerDirection() * lao_.directionsDone(); }
  std::size_t pointsTraced() const override { return in_.ct ? in_.ct->geometry.voxelCount() : 0; }
  bool tracesAllVoxels() const override { return true; } // GL's full-resolution pass lights every voxel
  std::unique_ptr<FrameRenderer> makeRenderer() override {
    return std::make_unique<GLRenderer<gl::GLLAOPass, gl::GLVolumeTexture>>(lao_, ct_, in_);
  }

private:
  PassInputs in_;
  const gl::GLVolumeTexture& ct_;
  gl::GLLAOPass lao_;
};

class GLPackedPass final : public LAOPass {
public:
  GLPackedPass(const PassInputs& in, const gl::GLPackedTextures& textures)
      : in_(in), textures_(textures), lao_(textures, in.vp, in.lao) {}
  int directionCount() const override { return lao_.directionCount(); }
  int directionsDone() const override { return lao_.directionsDone(); }
  bool addDirections(int n, const LAOComputeOptions& o) override { return glDirections(lao_, n, o); }
  LightVolume lightOnGrid() override {
    download();
    return textures_.volume().reconstructField(atlas_, blocks_);
  }
  bool lightSlices(int z0, int z1, glm::vec3* out) override { // one download for all the slabs of a light
    download();
    textures_.volume().reconstructFieldSlices(atlas_, blocks_, z0, z1, out);
    return true;
  }
  double raySamples() const override { return 0.0; }
  std::size_t pointsTraced() const override {
    const glm::ivec3 a = textures_.volume().atlasSize();
    return static_cast<std::size_t>(a.x) * a.y * a.z;
  }
  bool tracesAllVoxels() const override { return false; }
  std::unique_ptr<FrameRenderer> makeRenderer() override {
    return std::make_unique<GLRenderer<gl::GLPackedLAOPass, gl::GLPackedTextures>>(lao_, textures_, in_);
  }

private:
  void download() {
    if (downloaded_ == lao_.directionsDone()) return;
    lao_.download(&atlas_, &blocks_);
    downloaded_ = lao_.directionsDone();
  }
  PassInputs in_;
  const gl::GLPackedTextures& textures_;
  gl::GLPackedLAOPass lao_;
  std::vector<glm::vec3> atlas_, blocks_; // the GL packed light, for lightSlices()
  int downloaded_ = -1;
};
} // namespace

std::unique_ptr<LAOPass> makeGLFullPass(const PassInputs& in, const gl::GLVolumeTexture& ct) {
  return std::make_unique<GLFullPass>(in, ct);
}
std::unique_ptr<LAOPass> makeGLPackedPass(const PassInputs& in, const gl::GLPackedTextures& textures) {
  return std::make_unique<GLPackedPass>(in, textures);
}

} // namespace lao
