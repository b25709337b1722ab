// Region updates of the reference pass (docs/METHOD.md, "Re-lighting a region"): a TF or clip-plane change
// re-traces only the voxels LightRegion.h finds, replaying the pass's own direction steps, so the light
// equals a full pass of the new state bit for bit.
#include "LAOCore/LAOReference.h"
#include "LAOCore/LightRegion.h"
#include "LAOCore/Parallel.h"

#include <algorithm>
#include <thread>

#include "LAOCore/Error.h"

namespace lao {

bool LAOReference::canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const {
  if (pointMode_ || !ct_) {
    *why = "the point mode re-lights only by a full pass";
    return false;
  }
  const LAOSetup next(setup_.geometry, setup_.range, vp, p);
  return setup_.sameRays(next, why);
}

void LAOReference::takeState(LAOSetup setup, const VolumeProperty& vp) {
  setup_ = std::move(setup);
  vp_ = vp;
  for (int c = 0; c < 3; ++c) {
    emissionPlanar_[c].clear();
    for (const glm::vec3& e : setup_.emission) emissionPlanar_[c].push_back(e[c]);
  }
}

std::size_t LAOReference::beginRelight(const VolumeProperty& vp, const LAOParameters& p) {
  LAOSetup next(setup_.geometry, setup_.range, vp, p);
  if (done_ == 0 || activeFor_ == -1) { // nothing traced yet: the runs are built at the first step
    const bool opacityChanged = !(vp.scalarOpacity == vp_.scalarOpacity);
    takeState(std::move(next), vp);
    if (opacityChanged) visible_.clear();
    activeFor_ = -1;
    return 0;
  }
  const std::size_t n = setup_.geometry.voxelCount();
  if (relightRegion_.empty()) assignLarge(relightRegion_, n, std::uint8_t(0)); // else: merge with the queued
  addClipRegion(setup_, next, relightRegion_);
  if (!bounds_) bounds_ = std::make_unique<BlockBounds>(*ct_);
  addTableRegion(*ct_, *bounds_, setup_, next, relightRegion_);
  const bool opacityChanged = !(vp.scalarOpacity == vp_.scalarOpacity);
  if (activeFor_ == 1 && opacityChanged) { // the main TF decides which voxels the pass skips
    std::vector<std::uint8_t> visible = visibleVoxels(*ct_, vp);
    addChangedVisibility(visible_, visible, relightRegion_);
    visible_ = std::move(visible);
  }
  takeState(std::move(next), vp);
  buildActive(activeFor_ == 1);
  queueRegion();
  return relightCount_;
}

void LAOReference::queueRegion() {
  relightRuns_.clear();
  relightCount_ = 0;
  const std::uint8_t* in = relightRegion_.data();
  for (const Run& r : runs_) { // the active runs cut to the region, each part keeping its row's start
    for (int i = 0; i < r.count;) {
      if (!in[r.target + i]) {
        ++i;
        continue;
      }
      const int i0 = i;
      while (i < r.count && in[r.target + i]) ++i;
      Run part = r;
      part.first = r.first + i0;
      part.count = i - i0;
      part.offset = relightCount_;
      part.target = r.target + i0;
      relightRuns_.push_back(part);
      relightCount_ += static_cast<std::size_t>(part.count);
    }
  }
  // The region starts over at zero directions: light 1, as a new pass shows it (never the old state's).
  relightVoxels_ = 0;
  glm::vec3* light = output();
  for (std::size_t v = 0; v < relightRegion_.size(); ++v)
    if (in[v]) light[v] = glm::vec3(1.0f), ++relightVoxels_;
  assignLarge(relightScratch_, relightCount_, glm::vec3(0.0f));
  relightNext_ = 0;
  ++lightVersion_;
}

glm::vec3* LAOReference::output() {
  if (pointMode_) return pointLight_.data();
  result();
  return light_.voxels.data();
}

std::vector<glm::vec3> LAOReference::pointPositions() const {
  std::vector<glm::vec3> out(activeCount_);
  for (const Run& r : runs_)
    for (int i = 0; i < r.count; ++i)
      out[r.offset + i] = r.start + glm::vec3(static_cast<float>((r.first + i) * r.stride), 0.0f, 0.0f);
  return out;
}

std::size_t LAOReference::resume(std::vector<glm::vec3> light, std::vector<std::pair<int, int>> history,
                                 std::vector<std::uint8_t> queued) {
  if (!pointMode_ || light.size() != activeCount_ || queued.size() != activeCount_)
    throw Error(cat("LAO resume: ", light.size(), " lights and ", queued.size(), " flags for ", activeCount_,
                    " points of a point-mode pass"));
  pointLight_ = std::move(light);
  history_ = std::move(history);
  done_ = history_.empty() ? 0 : history_.back().first + history_.back().second;
  relightRegion_ = std::move(queued);
  queueRegion();
  return relightCount_;
}

int LAOReference::relightPending() const {
  return relightNext_ < 0 ? 0 : static_cast<int>(history_.size()) - relightNext_;
}

bool LAOReference::relightStep(int chunks, const LAOComputeOptions& opt) {
  const unsigned threads = opt.threads ? opt.threads : defaultThreadCount();
  for (; chunks > 0 && relightPending() > 0; --chunks) {
    const auto [k0, n] = history_[static_cast<std::size_t>(relightNext_)];
    const int k1 = k0 + n;
    std::vector<Ray> rays;
    std::vector<float> w;
    for (int q = 0; q < n; ++q) {
      rays.push_back(rayFor(k0 + q));
      w.push_back(static_cast<float>(setup_.weights[k0 + q]));
    }
    std::atomic<long> samples{0};
    const long runs = static_cast<long>(relightRuns_.size());
    parallelFor(runs, threads, opt.cancel, [&](long r) {
      const Run& run = relightRuns_[r];
      long local = 0;
      std::fill_n(relightScratch_.data() + run.offset, run.count, glm::vec3(0.0f));
      traceRun(run, rays.data(), w.data(), n, relightScratch_.data() + run.offset, &local);
      samples += local;
    });
    if (opt.cancel && opt.cancel->load()) return false;
    // Eq. 9's commit with the step's own k0 and n: the same float expressions as addDirections.
    const float keep = static_cast<float>(k0) / k1, add = 1.0f / k1;
    parallelFor(runs, threads, nullptr, [&](long r) {
      const Run& run = relightRuns_[r];
      glm::vec3* out = output() + run.target;
      const glm::vec3* in = relightScratch_.data() + run.offset;
      for (int i = 0; i < run.count; ++i) out[i] = keep * out[i] + add * in[i];
    });
    samplesTaken_ += static_cast<double>(samples.load());
    ++relightNext_;
    ++lightVersion_;
  }
  if (relightPending() == 0 && relightNext_ >= 0) { // done: the region is the new state's light
    relightNext_ = -1;
    std::vector<std::uint8_t>().swap(relightRegion_);
    std::vector<Run>().swap(relightRuns_);
    std::vector<glm::vec3>().swap(relightScratch_);
  }
  return true;
}

} // namespace lao
