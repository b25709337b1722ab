// The CPU passes behind LAOPass: the full-resolution reference (LAOReference) and the packed fast pass
// (PackedLAO), with their renderers (renderVolume, PackedRenderer).
#include "LAOCore/PackedLAO.h"
#include "LAOPipeline/PassImpl.h"

#include <limits>
#include <utility>

namespace lao {
namespace {

// What both CPU passes forward to their LAOReference or PackedLAO alike: progress, region updates.
template <typename Lao> class CPUPass : public LAOPass {
public:
  template <typename... Args>
  CPUPass(const PassInputs& in, bool relights, Args&&... args)
      : in_(in), lao_(std::forward<Args>(args)...), relights_(relights) {}
  int directionCount() const override { return lao_.directionCount(); }
  int directionsDone() const override { return lao_.directionsDone(); }
  long lightVersion() const override { return lao_.lightVersion(); }
  double raySamples() const override { return lao_.raySamples(); }
  bool relightsRegions() const override { return relights_; }
  bool canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const override {
    return lao_.canRelight(vp, p, why);
  }
  std::size_t beginRelight(const VolumeProperty& vp, const LAOParameters& p) override {
    in_.vp = vp; // the renderer reads them too
    in_.lao = p;
    return lao_.beginRelight(vp, p);
  }
  bool relightStep(int chunks, const LAOComputeOptions& o) override { return lao_.relightStep(chunks, o); }
  int relightPending() const override { return lao_.relightPending(); }
  std::size_t relightPoints() const override { return lao_.relightPoints(); }
  const PassInputs& inputs() const { return in_; }

protected:
  PassInputs in_;
  Lao lao_;
  bool relights_;
};

class CPUFullPass final : public CPUPass<LAOReference> {
public:
  explicit CPUFullPass(const PassInputs& in) : CPUPass(in, true, *in.ct, in.vp, in.lao) {}
  bool addDirections(int n, const LAOComputeOptions& o) override {
    LAOComputeOptions opt = o;
    opt.skipEmpty = !in_.traceAll;
    return lao_.addDirections(n, opt);
  }
  LightVolume lightOnGrid() override { return lao_.result(); }
  std::size_t pointsTraced() const override { return in_.ct->geometry.voxelCount(); }
  bool tracesAllVoxels() const override { return in_.traceAll; }
  std::unique_ptr<FrameRenderer> makeRenderer() override;
  const LightVolume& light() const { return lao_.result(); }
};

class CPUFullRenderer final : public FrameRenderer {
public:
  explicit CPUFullRenderer(const CPUFullPass& pass) : pass_(pass) {}
  RGBImage render(const Camera& camera, const RenderSettings& rs, bool needLight, std::size_t,
                  RenderStats* stats) override {
    const PassInputs& in = pass_.inputs();
    return renderVolume(*in.ct, in.vp, in.lao, needLight ? &pass_.light() : nullptr, camera, rs, stats);
  }

private:
  const CPUFullPass& pass_;
};

std::unique_ptr<FrameRenderer> CPUFullPass::makeRenderer() {
  return std::make_unique<CPUFullRenderer>(*this);
}

// The fast method traces through the CT grid reconstructed from the atlas (2 B a voxel, padded); when that
// does not fit the memory limit beside the pyramid, the atlas and the light, the exact method blends the
// packed volume at every sample instead (no field; slower, and no region updates).
std::size_t fieldBytes(const PackedVolume& pv) {
  const glm::ivec3 d = pv.pyramid().geometry().dims + 2;
  return static_cast<std::size_t>(d.x) * d.y * d.z * sizeof(std::int16_t);
}
bool fieldFits(const PassInputs& in, const PackedVolume& pv) {
  if (in.lod.light.on() || in.memoryLimit == std::numeric_limits<std::size_t>::max()) return true;
  // The packed light (12 B a slot), and as much again for the fast method's engine (its points' light and
  // runs), beside the atlas and what the pyramid still holds.
  const std::size_t light = (pv.atlas().size() + static_cast<std::size_t>(pv.pyramid().blockCount())) * 12,
                    held = pv.bytes() + pv.pyramid().bytes() + 2 * light;
  // The field and half as much again: the plan's runs and segments, the engine's scratch (measured on a
  // 320^3 phantom, test Pipeline.AStreamedRunStaysWithinItsMemoryLimit).
  return held + fieldBytes(pv) * 3 / 2 <= in.memoryLimit;
}

class CPUPackedPass final : public CPUPass<PackedLAO> {
public:
  // Light LOD's grids are planned per state, and the exact method has no plan: no region updates with them.
  CPUPackedPass(const PassInputs& in, const PackedVolume& packed)
      : CPUPass(in, !in.lod.light.on() && fieldFits(in, packed), packed, in.vp, in.lao,
                fieldFits(in, packed) ? PackedLAOMethod::Fast : PackedLAOMethod::Exact, in.lod.light),
        packed_(packed) {}
  std::string method() const override {
    return relights_ || in_.lod.light.on()
               ? std::string()
               : cat("exact method: the fast method's field of ", fieldBytes(packed_) / 1048576,
                     " MiB does not fit the memory limit");
  }
  bool addDirections(int n, const LAOComputeOptions& o) override { return lao_.addDirections(n, o); }
  LightVolume lightOnGrid() override { return lao_.toLightVolume(); }
  bool lightSlices(int z0, int z1, glm::vec3* out) override {
    packed_.reconstructFieldSlices(lao_.atlasLight(), lao_.blockLight(), z0, z1, out);
    return true;
  }
  std::size_t pointsTraced() const override { return lao_.texelCount(); }
  std::size_t lightBytes() const override { return lao_.lightBytes(); }
  bool tracesAllVoxels() const override { return false; } // what the renderer can read
  std::unique_ptr<FrameRenderer> makeRenderer() override;
  const PackedLAO& lao() const { return lao_; }
  const PackedVolume& packed() const { return packed_; }

private:
  const PackedVolume& packed_;
};

// The first frame of a pass blends per sample: a one-frame run (lao render) never pays for the caches, which
// cost more than they save on one frame of a large volume. The second makes them, within the room given.
class CPUPackedRenderer final : public FrameRenderer {
public:
  explicit CPUPackedRenderer(const CPUPackedPass& pass) : pass_(pass) {}
  RGBImage render(const Camera& camera, const RenderSettings& rs, bool, std::size_t cacheRoom,
                  RenderStats* stats) override {
    const PassInputs& in = pass_.inputs();
    if (!renderer_ || frames_ == 1) {
      renderer_.reset();
      renderer_ = std::make_unique<PackedRenderer>(pass_.packed(), in.vp, in.lao, &pass_.lao(),
                                                   frames_ == 0 ? 0 : cacheRoom);
    } else if (lightVersion_ != pass_.lightVersion()) {
      renderer_->updateLight(pass_.lao());
    }
    if (!(renderer_->parameters() == in.lao)) renderer_->setParameters(in.lao); // after a region update
    ++frames_;
    lightVersion_ = pass_.lightVersion();
    return renderer_->render(camera, rs, stats);
  }
  std::size_t cacheBytes() const override { return renderer_ ? renderer_->cacheBytes() : 0; }

private:
  const CPUPackedPass& pass_;
  std::unique_ptr<PackedRenderer> renderer_;
  long frames_ = 0, lightVersion_ = -1;
};

std::unique_ptr<FrameRenderer> CPUPackedPass::makeRenderer() {
  return std::make_unique<CPUPackedRenderer>(*this);
}
} // namespace

std::unique_ptr<LAOPass> makeCPUFullPass(const PassInputs& in) {
  return std::make_unique<CPUFullPass>(in);
}
std::unique_ptr<LAOPass> makeCPUPackedPass(const PassInputs& in, const PackedVolume& packed) {
  return std::make_unique<CPUPackedPass>(in, packed);
}

} // namespace lao
