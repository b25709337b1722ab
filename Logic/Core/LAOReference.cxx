#include "LAOReference.h"

#include "Parallel.h"
#include "RayDirections.h"
#include "Sampling.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace lao {

// One ray direction in index space, sampled M times from t = a to t = R.
struct LAOReference::Ray {
  glm::vec3 firstOffset; // index-space offset of the first sample (t = a) from the voxel
  glm::vec3 step;        // index-space step Delta
  float lInner;          // l_i = s_i / (R - a) for 1 < i < M (Sec. 4.2); the end samples get half
};

LAOReference::LAOReference(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p)
    : ct_(ct), params_(p) {
  ct.geometry.validate("LAO input volume");
  const glm::ivec3 d = ct.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2)
    throw Error(
        cat("LAO input volume is ", d.x, "x", d.y, "x", d.z, ": expected at least 2 voxels per axis"));
  if (ct.voxels.size() != ct.geometry.voxelCount())
    throw Error(cat("LAO input volume holds ", ct.voxels.size(), " voxels, geometry says ",
                    ct.geometry.voxelCount()));
  vp.validate();
  p.validate();
  dirs_ = rayDirections(p.rayFamily, p.subdivision);
  weights_ = directionalWeights(dirs_, p.weightDirection, p.weightBias);

  // Base step from the finest spacing; M samples with equal steps so that sum l_i = 1 exactly.
  const glm::dvec3& sp = ct.geometry.spacing;
  const double length = p.radius - p.offset;
  const double target = p.stepFactor * std::min({sp.x, sp.y, sp.z});
  samples_ = std::max(2, static_cast<int>(std::ceil(length / target - 1e-9)) + 1);
  step_ = length / (samples_ - 1);

  const HURange range = scalarRange(ct);
  huLo_ = range.lo;
  table_ = makeLAOTable(vp, p, range, step_, opacityUnitDistance(p, ct.geometry));

  // A voxel's light is read by the renderer only through the 8 cells around it; a cell can be visible only
  // if some HU between its corner min and max has non-zero opacity in the (interpolated) render table.
  visiblePrefix_.assign(range.hi - range.lo + 2, 0);
  for (int hu = range.lo; hu <= range.hi; ++hu)
    visiblePrefix_[hu - range.lo + 1] =
        visiblePrefix_[hu - range.lo] + (vp.scalarOpacity.evaluate(hu) > 0.0 ? 1 : 0);

  if (p.clipMode == ClipMode::Cropped) {
    const Geometry& g = ct.geometry;
    for (const ClipPlane& c : p.clipPlanes) {
      const glm::dvec3 n = glm::normalize(c.normal);
      const glm::dvec3 ni = g.spacing * (glm::transpose(g.direction) * n);
      clipIndex_.emplace_back(glm::vec3(ni), static_cast<float>(glm::dot(n, g.origin - c.origin)));
    }
  }
  light_ = LightVolume(ct.geometry, glm::vec3(0.0f));
}

bool LAOReference::voxelClipped(const glm::vec3& ijk) const {
  for (const glm::vec4& c : clipIndex_)
    if (glm::dot(glm::vec3(c), ijk) + c.w < 0.0f) return true;
  return false;
}

// Eq. 6 with Eq. 8, second-order in the step: sample i's opacity covers its extent s_i (corrected by
// s_i / Delta_0, Sec. 4.2), split at the sample; the half before it attenuates its own light, so the
// transmittance at the sample is exact for a homogeneous medium (ours: trapezoidal optical depth).
glm::vec3 LAOReference::trace(const Ray& ray, const glm::vec3& start, long* samples) const {
  const glm::ivec3 dims = ct_.dims();
  const bool clip = !clipIndex_.empty();

  glm::vec3 pos = start + ray.firstOffset;
  float T = 1.0f, ambient = 0.0f;
  glm::vec3 emission(0.0f);
  const int M = samples_;
  int m = 0;
  for (; m < M; ++m, pos += ray.step) {
    const float l = (m == 0 || m == M - 1) ? 0.5f * ray.lInner : ray.lInner;
    if (!insideIndexBox(dims, pos) ||
        (clip && voxelClipped(pos))) { // outside or removed: empty space, light without absorption
      ambient += l * T;
      continue;
    }
    const LAOSample s = table_.lookup(trilinear<std::int16_t, float>(ct_, pos));
    if (m > 0) T *= s.halfT;
    ambient += l * T;
    emission += (l * T) * s.emission;
    if (m < M - 1) T *= s.halfT;
    if (T < 1e-6f) { // what is left can add at most T * (1 + c_E): below float resolution of the result
      ++m;
      break;
    }
  }
  *samples += m;
  return glm::vec3(ambient) + emission;
}

glm::vec3 LAOReference::directionalLight(const glm::ivec3& v, int k) const {
  if (k < 0 || k >= directionCount())
    throw Error(cat("LAO direction ", k, ": expected 0 to ", directionCount() - 1));
  const Geometry& g = ct_.geometry;
  const glm::dvec3 stepIdx = g.physicalToIndexVector(dirs_[k]);
  const Ray ray{glm::vec3(stepIdx * params_.offset), glm::vec3(stepIdx * step_),
                static_cast<float>(step_ / (params_.radius - params_.offset))};
  long n = 0;
  return trace(ray, glm::vec3(v), &n);
}

glm::vec3 LAOReference::incidentLight(const glm::ivec3& v) const {
  glm::dvec3 sum(0.0);
  for (int k = 0; k < directionCount(); ++k) sum += weights_[k] * glm::dvec3(directionalLight(v, k));
  return glm::vec3(sum / static_cast<double>(directionCount()));
}

bool LAOReference::voxelVisible(int i, int j, int k) const {
  const glm::ivec3 d = ct_.dims();
  int lo = 32767, hi = -32768;
  for (int z = std::max(0, k - 1); z <= std::min(d.z - 1, k + 1); ++z)
    for (int y = std::max(0, j - 1); y <= std::min(d.y - 1, j + 1); ++y)
      for (int x = std::max(0, i - 1); x <= std::min(d.x - 1, i + 1); ++x) {
        const int h = ct_.at(x, y, z);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
  return visiblePrefix_[hi - huLo_ + 1] - visiblePrefix_[lo - huLo_] > 0;
}

bool LAOReference::addDirections(int n, const LAOComputeOptions& opt) {
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return true;
  const Geometry& g = ct_.geometry;
  const glm::ivec3 d = ct_.dims();
  const double inv = 1.0 / (params_.radius - params_.offset);
  std::vector<Ray> rays;
  std::vector<float> blend; // weight of direction done_+q in the running mean, Eq. 9 unrolled
  for (int q = 0; q < n; ++q) {
    const glm::dvec3 s = g.physicalToIndexVector(dirs_[done_ + q]);
    rays.push_back({glm::vec3(s * params_.offset), glm::vec3(s * step_), static_cast<float>(step_ * inv)});
  }
  // After n more steps from k0: A = (k0 A^{k0} + sum_q w_q A_q) / (k0 + n).
  const int k0 = done_, k1 = done_ + n;
  const float keep = static_cast<float>(k0) / k1;

  std::vector<glm::vec3> scratch(light_.voxels.size()); // new directions land here; committed only at the end
  std::atomic<long> rowsDone{0};
  std::atomic<long> samples{0};
  const long rows = static_cast<long>(d.y) * d.z;
  const std::thread::id caller = std::this_thread::get_id();
  parallelFor(rows, opt.threads ? opt.threads : defaultThreadCount(), opt.cancel, [&](long row) {
    const int j = static_cast<int>(row % d.y), k = static_cast<int>(row / d.y);
    long local = 0;
    for (int i = 0; i < d.x; ++i) {
      glm::vec3& out = scratch[light_.index(i, j, k)];
      const glm::vec3 v(i, j, k);
      if ((opt.skipEmpty && !voxelVisible(i, j, k)) || (!clipIndex_.empty() && voxelClipped(v))) {
        out = glm::vec3(-1.0f); // marker: never rendered, stored as unoccluded (1)
        continue;
      }
      glm::vec3 sum(0.0f);
      for (int q = 0; q < n; ++q) sum += static_cast<float>(weights_[k0 + q]) * trace(rays[q], v, &local);
      out = sum;
    }
    samples += local;
    const long doneNow = ++rowsDone;
    if (opt.progress && std::this_thread::get_id() == caller)
      opt.progress(static_cast<double>(doneNow) / rows);
  });
  if (opt.cancel && opt.cancel->load()) return false;

  // Commit: skipped voxels hold 1 whatever k is; the others follow Eq. 9.
  const float add = 1.0f / k1;
  parallelFor(d.z, opt.threads ? opt.threads : defaultThreadCount(), nullptr, [&](long k) {
    const std::size_t b = static_cast<std::size_t>(k) * d.x * d.y,
                      e = b + static_cast<std::size_t>(d.x) * d.y;
    for (std::size_t i = b; i < e; ++i) {
      const glm::vec3 s = scratch[i];
      light_.voxels[i] = s.x < 0.0f ? glm::vec3(1.0f) : keep * light_.voxels[i] + add * s;
    }
  });
  done_ = k1;
  samplesTaken_ += static_cast<double>(samples.load());
  if (opt.progress) opt.progress(1.0);
  return true;
}

} // namespace lao
