// The GL passes behind LAOPass: full resolution (GLLAOPass) and packed (GLPackedLAOPass), with GLRenderPass
// as their renderer. Every call needs the pass's context current on this thread (the pipeline makes it so).
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/LightRegion.h"
#include "LAOCore/MultiresConstants.h"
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

// A region update's replay, one dispatch step at a time (a cancel is seen between them); `changes` moves
// the pass's light version.
template <typename Pass>
bool glRelightSteps(Pass& pass, int chunks, const LAOComputeOptions& o, long* changes) {
  for (; chunks > 0 && pass.relightPending() > 0; --chunks) {
    if (o.cancel && o.cancel->load()) return false;
    pass.relightStep(1);
    glFinish(); // as glDirections: the step's timing needs the work done
    ++*changes;
  }
  return true;
}

// Whether a GL pass set up as `now` can take `next` by a region update.
bool glCanTake(const LAOSetup& now, const LAOSetup& next, const char** why) {
  if (next.clipIndex.size() > LAO_MAX_CLIP_PLANES) {
    *why = "more clip planes than the GL pass takes";
    return false;
  }
  return now.sameRays(next, why);
}

// The renderer of either layout: GLRenderPass reads the textures the pass was made on, and the pass's state
// (`in`, which a region update changes).
template <typename Pass, typename Textures> class GLRenderer final : public FrameRenderer {
public:
  GLRenderer(const Pass& pass, const Textures& textures, const PassInputs& in)
      : pass_(pass), in_(in), render_(textures, in.vp, in.lao) {}
  RGBImage render(const Camera& camera, const RenderSettings& rs, bool needLight, std::size_t,
                  RenderStats* stats) override {
    if (!(render_.volumeProperty() == in_.vp) || !(render_.parameters() == in_.lao))
      render_.setState(in_.vp, in_.lao);
    RGBImage img = render_.render(camera, rs, needLight ? &pass_ : nullptr);
    if (stats) stats->samples = 0; // not counted on the GPU
    return img;
  }

private:
  const Pass& pass_;
  const PassInputs& in_;
  gl::GLRenderPass render_;
};

class GLFullPass final : public LAOPass {
public:
  GLFullPass(const PassInputs& in, const gl::GLVolumeTexture& ct)
      : in_(in), ct_(ct), lao_(ct, in.vp, in.lao) {}
  int directionCount() const override { return lao_.directionCount(); }
  int directionsDone() const override { return lao_.directionsDone(); }
  long lightVersion() const override { return lao_.directionsDone() + changes_; }
  bool addDirections(int n, const LAOComputeOptions& o) override { return glDirections(lao_, n, o); }
  LightVolume lightOnGrid() override { return lao_.download(); }
  // An upper bound: voxels x samples per ray (M + 1), as the GPU does not count.
  double raySamples() const override { return lao_.raySamplesPerDirection() * lao_.directionsDone(); }
  std::size_t pointsTraced() const override { return in_.ct ? in_.ct->geometry.voxelCount() : 0; }
  bool tracesAllVoxels() const override { return true; } // GL's full-resolution pass lights every voxel
  std::unique_ptr<FrameRenderer> makeRenderer() override {
    return std::make_unique<GLRenderer<gl::GLLAOPass, gl::GLVolumeTexture>>(lao_, ct_, in_);
  }

  // Region updates: LightRegion's voxels (no visibility term: GL lights every voxel), re-lit as whole
  // work-group tiles by the pass's own dispatches.
  bool relightsRegions() const override { return true; }
  bool canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const override {
    if (!in_.ct) {
      *why = "the CT was released (the table region reads it)";
      return false;
    }
    const LAOSetup& now = lao_.setup();
    const LAOSetup next(now.geometry, now.range, vp, p);
    return glCanTake(now, next, why);
  }
  std::size_t beginRelight(const VolumeProperty& vp, const LAOParameters& p) override;
  bool relightStep(int chunks, const LAOComputeOptions& o) override {
    return glRelightSteps(lao_, chunks, o, &changes_);
  }
  int relightPending() const override { return lao_.relightPending(); }
  std::size_t relightPoints() const override { return lao_.relightVoxels(); }

private:
  PassInputs in_;
  const gl::GLVolumeTexture& ct_;
  gl::GLLAOPass lao_;
  std::unique_ptr<BlockBounds> bounds_; // made at the first TF edit
  long changes_ = 0;                    // region updates and their steps: lightVersion() moves with them
};

std::size_t GLFullPass::beginRelight(const VolumeProperty& vp, const LAOParameters& p) {
  const LAOSetup before = lao_.setup();
  const LAOSetup after(before.geometry, before.range, vp, p);
  const Geometry& g = before.geometry;
  RegionMask region(g.voxelCount(), 0);
  addClipRegion(before, after, region);
  if (!bounds_) bounds_ = std::make_unique<BlockBounds>(*in_.ct);
  addTableRegion(*in_.ct, *bounds_, before, after, region);
  const glm::ivec3 n = lao_.tileCounts(), d = g.dims;
  std::vector<std::uint8_t> tiles(static_cast<std::size_t>(n.x) * n.y * n.z, 0);
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y) {
      const std::uint8_t* row = region.data() + (static_cast<std::size_t>(z) * d.y + y) * d.x;
      std::uint8_t* tileRow =
          tiles.data() + (static_cast<std::size_t>(z / LAO_LAO_GROUP_Z) * n.y + y / LAO_LAO_GROUP_Y) * n.x;
      for (int x = 0; x < d.x; ++x) tileRow[x / LAO_LAO_GROUP_X] |= row[x];
    }
  lao_.takeState(vp, p);
  in_.vp = vp; // the renderer reads them too
  in_.lao = p;
  ++changes_;
  return lao_.queueTiles(tiles);
}

class GLPackedPass final : public LAOPass {
public:
  GLPackedPass(const PassInputs& in, const gl::GLPackedTextures& textures)
      : in_(in), textures_(textures), lao_(textures, in.vp, in.lao) {}
  int directionCount() const override { return lao_.directionCount(); }
  int directionsDone() const override { return lao_.directionsDone(); }
  long lightVersion() const override { return lao_.directionsDone() + changes_; }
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

  // Region updates: LightRegion's changed blocks, their atlas texels and block lights re-lit as whole
  // work-group tiles by the pass's own dispatches.
  bool relightsRegions() const override { return true; }
  bool canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const override {
    if (!(vp == in_.vp)) {
      *why = "the main TF changed (it decides the texels the packed pass lights)";
      return false;
    }
    const LAOSetup next(textures_.volume(), vp, p);
    return glCanTake(lao_.setup(), next, why);
  }
  std::size_t beginRelight(const VolumeProperty& vp, const LAOParameters& p) override;
  bool relightStep(int chunks, const LAOComputeOptions& o) override {
    return glRelightSteps(lao_, chunks, o, &changes_);
  }
  int relightPending() const override { return lao_.relightPending(); }
  std::size_t relightPoints() const override { return lao_.relightPoints(); }

private:
  void download() {
    if (downloaded_ == lightVersion()) return;
    lao_.download(&atlas_, &blocks_);
    downloaded_ = lightVersion();
  }
  PassInputs in_;
  const gl::GLPackedTextures& textures_;
  gl::GLPackedLAOPass lao_;
  std::vector<glm::vec3> atlas_, blocks_; // the GL packed light, for lightSlices()
  long downloaded_ = -1, changes_ = 0;
};

// Flags the tiles of a grid (tile counts n) that meet the box [lo, lo + size).
void flagTiles(const glm::ivec3& lo, int size, const glm::ivec3& n, std::vector<std::uint8_t>& tiles) {
  const glm::ivec3 g(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z), t0 = lo / g,
                                                                         t1 = (lo + size - 1) / g;
  for (int z = t0.z; z <= t1.z; ++z)
    for (int y = t0.y; y <= t1.y; ++y)
      for (int x = t0.x; x <= t1.x; ++x) tiles[(static_cast<std::size_t>(z) * n.y + y) * n.x + x] = 1;
}

std::size_t GLPackedPass::beginRelight(const VolumeProperty& vp, const LAOParameters& p) {
  const PackedVolume& pv = textures_.volume();
  const BlockPyramid& py = pv.pyramid();
  const LAOSetup before = lao_.setup(), after(pv, vp, p);
  // lao_packed.comp lights removed texels within one block of the kept region (kRemovedReach).
  const std::vector<std::uint8_t> blocks = changedBlocks(py, before, after, multires::kBlockSize);
  const glm::ivec3 na = lao_.atlasTiles(), nb = lao_.blockTiles();
  std::vector<std::uint8_t> atlasTiles(static_cast<std::size_t>(na.x) * na.y * na.z, 0),
      blockTiles(static_cast<std::size_t>(nb.x) * nb.y * nb.z, 0);
  const glm::ivec3 counts = py.blockCounts();
  for (int b = 0; b < py.blockCount(); ++b) {
    if (!blocks[static_cast<std::size_t>(b)]) continue;
    const glm::ivec3 at(b % counts.x, b / counts.x % counts.y, b / (counts.x * counts.y));
    flagTiles(at, 1, nb, blockTiles);
    if (pv.level(b) != multires::kEmptyLevel)
      flagTiles(pv.atlasOffset(b), multires::samplesPerEdge(pv.level(b)), na, atlasTiles);
  }
  lao_.takeState(vp, p);
  in_.vp = vp; // the renderer reads them too
  in_.lao = p;
  ++changes_;
  return lao_.queueTiles(atlasTiles, blockTiles);
}
} // namespace

std::unique_ptr<LAOPass> makeGLFullPass(const PassInputs& in, const gl::GLVolumeTexture& ct) {
  return std::make_unique<GLFullPass>(in, ct);
}
std::unique_ptr<LAOPass> makeGLPackedPass(const PassInputs& in, const gl::GLPackedTextures& textures) {
  return std::make_unique<GLPackedPass>(in, textures);
}

} // namespace lao
