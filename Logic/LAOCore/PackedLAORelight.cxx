// Region updates of the packed fast pass (docs/METHOD.md, "Re-lighting a region"): the new state is planned
// again (its texels and field), the points out of reach of the change keep their light, the others replay
// the pass's direction steps on the new plan's engine, so the light equals a full packed pass bit for bit.
#include "LAOCore/Error.h"
#include "LAOCore/LightRegion.h"
#include "LAOCore/PackedLAO.h"
#include "LAOCore/PackedLAOPlan.h"

#include <algorithm>

namespace lao {

bool PackedLAO::canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const {
  if (method_ != PackedLAOMethod::Fast || lightLOD_.on()) {
    *why = "the packed pass re-lights a region with the fast method and light LOD off only";
    return false;
  }
  if (!(vp == vp_)) {
    *why = "the main TF changed (it decides the texels the packed pass lights)";
    return false;
  }
  const LAOSetup next(pv_, vp, p);
  return setup_.sameRays(next, why);
}

std::size_t PackedLAO::beginRelight(const VolumeProperty& vp, const LAOParameters& p) {
  LAOSetup next(pv_, vp, p);
  PackedLAOPlan plan = planPackedLAO(pv_, vp, next, lightLOD_);
  const Geometry& g = next.geometry;
  // A point off the voxel grid is looked up at the voxel below it: one diagonal more reach covers it.
  const double extra = glm::length(g.spacing);
  if (pendingRegion_.empty()) assignLarge(pendingRegion_, g.voxelCount(), std::uint8_t(0)); // else: merge
  addClipRegion(setup_, next, extra, pendingRegion_);
  addBlockTableRegion(pv_.pyramid(), setup_, next, extra, pendingRegion_);

  auto engine = std::make_unique<LAOReference>(std::move(plan.field), next, std::move(plan.runs));
  // Each point is looked up where its rays start. A removed texel starts at its projection onto the cut,
  // up to its interpolation reach away, and that projection itself moves with the planes: after a clip
  // change every such point is re-lit (a few, beside the cuts).
  const std::vector<glm::vec3> at = engine->pointPositions();
  const std::vector<std::uint8_t>& projected = engine->pointsProjected();
  pendingClip_ = pendingClip_ || next.clipIndex != setup_.clipIndex; // a queued clip change merges too
  std::vector<std::uint8_t> queued(at.size(), 0);
  const glm::ivec3 d = g.dims;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const glm::ivec3 v = glm::clamp(glm::ivec3(glm::floor(at[i])), glm::ivec3(0), d - 1);
    queued[i] = pendingRegion_[(static_cast<std::size_t>(v.z) * d.y + v.y) * d.x + v.x] ||
                (pendingClip_ && projected[i]);
  }
  // Slots lit before and not now go back to 1, as a new pass leaves them; the new plan's points start from
  // their slot's light (the queued ones are re-lit).
  const std::size_t atlasTexels = atlasLight_.size(), slots = atlasTexels + blockLight_.size();
  std::vector<std::uint8_t> lit(slots, 0);
  for (const auto& [slot, count] : plan.segments)
    std::fill_n(lit.begin() + static_cast<std::ptrdiff_t>(slot), slot < atlasTexels ? count : 1, 1);
  for (const auto& [slot, count] : runSlots_)
    for (int i = 0; i < (slot < atlasTexels ? count : 1); ++i)
      if (!lit[slot + i])
        (slot < atlasTexels ? atlasLight_[slot + i] : blockLight_[slot - atlasTexels]) = glm::vec3(1.0f);
  std::vector<glm::vec3> light(at.size());
  std::size_t k = 0;
  for (const auto& [slot, count] : plan.segments)
    for (int i = 0; i < count; ++i, ++k)
      light[k] = slot < atlasTexels ? atlasLight_[slot + i] : blockLight_[slot - atlasTexels];
  relightPoints_ = engine->resume(std::move(light), history_, std::move(queued));
  engine_ = std::move(engine);
  runSlots_ = std::move(plan.segments);
  points_ = engine_->pointLight().size();
  setup_ = std::move(next);
  vp_ = vp;
  copyEngineLight();
  ++lightVersion_;
  if (engine_->relightPending() == 0) std::vector<std::uint8_t>().swap(pendingRegion_), pendingClip_ = false;
  return relightPoints_;
}

bool PackedLAO::relightStep(int chunks, const LAOComputeOptions& opt) {
  if (!engine_ || engine_->relightPending() == 0) return true;
  if (!engine_->relightStep(chunks, opt)) return false;
  copyEngineLight();
  ++lightVersion_;
  if (engine_->relightPending() == 0) {
    std::vector<std::uint8_t>().swap(pendingRegion_);
    pendingClip_ = false;
    if (done_ == directionCount()) engine_.reset(); // as a complete pass: its field is 2 B a voxel
  }
  return true;
}

} // namespace lao
