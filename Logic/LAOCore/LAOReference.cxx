#include "LAOCore/LAOReference.h"

#include "LAOCore/LightRegion.h"
#include "LAOCore/Parallel.h"
#include "LAOCore/Sampling.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace lao {

PaddedField::PaddedField(const Geometry& g, HURange range) : geometry_(g), range_(range) {
  // Slack past the last voxel: the row kernel's padding lanes read up to 7 strides past a row's end.
  const std::size_t n = static_cast<std::size_t>(g.dims.x + 2) * (g.dims.y + 2) * (g.dims.z + 2) + kSlack;
  // calloc: large blocks come as untouched zero pages, so a field filled only near the work costs only that.
  voxels_.reset(static_cast<std::int16_t*>(std::calloc(n, sizeof(std::int16_t))));
  if (!voxels_) throw Error(cat("out of memory for a ", g.dims.x, "x", g.dims.y, "x", g.dims.z, " field"));
  adviseHugePages(voxels_.get(), n * sizeof(std::int16_t));
}

PaddedField::PaddedField(const Volume& ct) : PaddedField(ct.geometry, scalarRange(ct)) {
  const glm::ivec3 d = ct.dims();
  std::int16_t* out = data();
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y) std::copy_n(&ct.voxels[ct.index(0, y, z)], d.x, out + index(0, y, z));
  replicateBorder();
}

void PaddedField::replicateBorder() {
  const glm::ivec3 d = geometry_.dims;
  std::int16_t* v = data();
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y) {
      v[index(-1, y, z)] = v[index(0, y, z)];
      v[index(d.x, y, z)] = v[index(d.x - 1, y, z)];
    }
  const std::size_t row = static_cast<std::size_t>(d.x) + 2;
  for (int z = 0; z < d.z; ++z) {
    std::copy_n(v + index(-1, 0, z), row, v + index(-1, -1, z));
    std::copy_n(v + index(-1, d.y - 1, z), row, v + index(-1, d.y, z));
  }
  const std::size_t plane = row * (static_cast<std::size_t>(d.y) + 2);
  std::copy_n(v + index(-1, -1, 0), plane, v + index(-1, -1, -1));
  std::copy_n(v + index(-1, -1, d.z - 1), plane, v + index(-1, -1, d.z));
}

namespace {
const Geometry& checkedGrid(const Geometry& g) {
  g.validate("LAO input volume");
  const glm::ivec3 d = g.dims;
  if (d.x < 2 || d.y < 2 || d.z < 2)
    throw Error(
        cat("LAO input volume is ", d.x, "x", d.y, "x", d.z, ": expected at least 2 voxels per axis"));
  return g;
}
const Volume& checkedVolume(const Volume& ct) {
  checkedGrid(ct.geometry);
  if (ct.voxels.size() != ct.geometry.voxelCount())
    throw Error(cat("LAO input volume holds ", ct.voxels.size(), " voxels, geometry says ",
                    ct.geometry.voxelCount()));
  return ct;
}
} // namespace

LAOReference::LAOReference(LAOSetup setup) : setup_(std::move(setup)) {
  checkedGrid(setup_.geometry);
  for (const glm::vec3& e : setup_.emission)
    for (int c = 0; c < 3; ++c) emissionPlanar_[c].push_back(e[c]);
}

LAOReference::LAOReference(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p)
    : LAOReference(LAOSetup(checkedVolume(ct).geometry, scalarRange(ct), vp, p)) {
  ct_ = &ct;
  vp_ = vp;
  padded_ = PaddedField(ct);
}

LAOReference::~LAOReference() = default;
LAOReference::LAOReference(LAOReference&&) noexcept = default;

// The light volume exists from the first result() or addDirections(): incidentLight() alone (lao info
// --lao-error) needs none, and it is 12 bytes a voxel.
const LightVolume& LAOReference::result() const {
  if (light_.voxels.empty() && !pointMode_)
    light_ = LightVolume(setup_.geometry, glm::vec3(1.0f)); // skipped voxels keep 1 (unoccluded)
  return light_;
}

void LAOReference::lightOnly(const glm::ivec3& lo, const glm::ivec3& hi) {
  if (pointMode_ || done_ > 0)
    throw Error("LAOReference::lightOnly: only before the first direction of a full-resolution pass");
  litLo_ = lo;
  litHi_ = hi;
  activeFor_ = -1; // the runs are made again, within the box
}

LightVolume LAOReference::takeResult() {
  result();
  LightVolume out = std::move(light_);
  light_ = LightVolume();
  ++lightVersion_;
  return out;
}

LAOReference::LAOReference(PaddedField field, const LAOSetup& setup, std::vector<Run> points)
    : LAOReference(setup) { // results go to pointLight_
  if (!field.geometry().sameGrid(setup_.geometry) || field.range().lo != setup_.range.lo ||
      field.range().hi != setup_.range.hi)
    throw Error(cat("LAO point mode: field of HU [", field.range().lo, ", ", field.range().hi,
                    "] on its own grid, expected the setup's grid and HU [", setup_.range.lo, ", ",
                    setup_.range.hi, "]"));
  padded_ = std::move(field);
  pointMode_ = true;
  // Points removed by a clip plane take the light of their projection onto the cut (single-point runs);
  // the others keep their rows. Offsets follow the caller's point order.
  const std::vector<glm::vec4>& clip = setup_.clipIndex;
  runs_.clear();
  activeCount_ = 0;
  for (const Run& r : points) {
    if (r.count < 1 || r.stride < 1)
      throw Error(cat("LAO point run of ", r.count, " points, stride ", r.stride));
    for (int i = 0; i < r.count;) {
      const glm::vec3 pt = r.start + glm::vec3(static_cast<float>(i * r.stride), 0.0f, 0.0f);
      if (removedByClip(clip, pt)) {
        runs_.push_back({projectToKept(clip, pt), 1, r.stride, activeCount_, activeCount_});
        projected_.resize(activeCount_ + 1, 0);
        projected_[activeCount_] = 1;
        ++activeCount_;
        ++i;
        continue;
      }
      int e = i + 1;
      while (e < r.count &&
             !removedByClip(clip, r.start + glm::vec3(static_cast<float>(e * r.stride), 0.0f, 0.0f)))
        ++e;
      // From the row's origin (the first point position of this stride and phase): a point's arithmetic
      // does not depend on where its run begins, so another plan's runs over it give the same bits.
      const float x0 = r.start.x - static_cast<float>(r.stride) * std::floor(r.start.x / r.stride);
      const int first = static_cast<int>(std::lround((pt.x - x0) / r.stride));
      runs_.push_back({glm::vec3(x0, pt.y, pt.z), e - i, r.stride, activeCount_, activeCount_, first});
      activeCount_ += static_cast<std::size_t>(e - i);
      i = e;
    }
  }
  assignLarge(pointLight_, activeCount_, glm::vec3(0.0f));
  projected_.resize(activeCount_, 0);
}

LAOReference::Ray LAOReference::rayFor(int k) const {
  const glm::dvec3 s = setup_.indexDirection(k);
  return {glm::vec3(s * setup_.offset), glm::vec3(s * setup_.step), setup_.lightPerStep()};
}

// Samples 0..n-1 of a ray lie inside the volume and the kept half-spaces; the region is convex and holds
// the voxel itself, so once a ray leaves it, it never comes back.
int LAOReference::insideCount(const Ray& ray, const glm::vec3& q) const {
  const glm::ivec3 d = setup_.geometry.dims;
  float mMax = static_cast<float>(setup_.steps);
  for (int a = 0; a < 3; ++a) {
    if (q[a] < 0.0f || q[a] > static_cast<float>(d[a] - 1)) return 0; // the first sample is already outside
    const float v = ray.step[a];
    if (v > 0.0f)
      mMax = std::min(mMax, (static_cast<float>(d[a] - 1) - q[a]) / v);
    else if (v < 0.0f)
      mMax = std::min(mMax, -q[a] / v);
  }
  for (const glm::vec4& c : setup_.clipIndex) {
    const float at0 = glm::dot(glm::vec3(c), q) + c.w, dn = glm::dot(glm::vec3(c), ray.step);
    if (dn < 0.0f)
      mMax = std::min(mMax, -at0 / dn);
    else if (at0 < 0.0f)
      return 0;
  }
  return mMax < 0.0f ? 0 : static_cast<int>(mMax) + 1;
}

// Eq. 6 with Eq. 8, second-order in the step: sample i's opacity covers its extent s_i (corrected by
// s_i / Delta_0, Sec. 4.2), split at the sample; the half before it attenuates its own light, so the
// transmittance at the sample is exact for a homogeneous medium (ours: trapezoidal optical depth).
// Samples outside the volume or in removed tissue are empty space: light without absorption.
template <bool Emission>
glm::vec3 LAOReference::trace(const Ray& ray, const glm::vec3& start, long* samples) const {
  const glm::vec3 q = start + ray.firstOffset;
  const int n = insideCount(ray, q), M = setup_.samplesPerRay();
  const glm::ivec3 d = setup_.geometry.dims;
  const std::size_t sy = static_cast<std::size_t>(d.x) + 2, sz = sy * (static_cast<std::size_t>(d.y) + 2);
  const std::int16_t* vox = padded_.data() + padded_.index(0, 0, 0);
  const float* halfT = setup_.halfT.data();
  const glm::vec3* emis = setup_.emission.data();
  const float lo = static_cast<float>(setup_.range.lo), l = ray.lInner;
  float T = 1.0f, ambient = 0.0f, lsum = 0.0f;
  glm::vec3 emission(0.0f);
  glm::vec3 p = q;
  int m = 0;
  for (; m < n; ++m, p += ray.step) {
    // Trilinear HU (Sampling.h inlined: this loop is the whole cost of the pass).
    const int x0 = std::min(static_cast<int>(p.x), d.x - 2), y0 = std::min(static_cast<int>(p.y), d.y - 2),
              z0 = std::min(static_cast<int>(p.z), d.z - 2);
    const float fx = p.x - x0, fy = p.y - y0, fz = p.z - z0;
    const std::int16_t* c = vox + static_cast<std::ptrdiff_t>(z0 * sz + y0 * sy + x0);
    const float c00 = c[0] + fx * (c[1] - c[0]), c10 = c[sy] + fx * (c[sy + 1] - c[sy]);
    const float c01 = c[sz] + fx * (c[sz + 1] - c[sz]), c11 = c[sz + sy] + fx * (c[sz + sy + 1] - c[sz + sy]);
    const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    // Table read with linear interpolation; HU lies in [lo, hi] and the table has one spare entry.
    const float t = c0 + fz * (c1 - c0) - lo;
    const int i = static_cast<int>(t);
    const float f = t - i;
    const float h = halfT[i] + f * (halfT[i + 1] - halfT[i]);
    const float w = (m == 0 || m == M - 1) ? 0.5f * l : l;
    if (m > 0) T *= h;
    ambient += w * T;
    if constexpr (Emission) emission += (w * T) * (emis[i] + f * (emis[i + 1] - emis[i]));
    lsum += w;
    if (m < M - 1) T *= h;
    if (T < 1e-6f) { // what is left adds at most T * (1 + c_E): below float resolution of the result
      ++m;
      break;
    }
  }
  *samples += m;
  ambient += T * std::max(0.0f, 1.0f - lsum); // the rest of the ray runs through empty space
  return glm::vec3(ambient) + emission;
}

glm::vec3 LAOReference::trace(const Ray& ray, const glm::vec3& start, long* samples) const {
  return setup_.emissive ? trace<true>(ray, start, samples) : trace<false>(ray, start, samples);
}

glm::vec3 LAOReference::directionalLight(const glm::ivec3& v, int k) const {
  if (k < 0 || k >= directionCount())
    throw Error(cat("LAO direction ", k, ": expected 0 to ", directionCount() - 1));
  long n = 0;
  return trace(rayFor(k), glm::vec3(v), &n);
}

glm::vec3 LAOReference::incidentLight(const glm::ivec3& v) const {
  glm::dvec3 sum(0.0);
  for (int k = 0; k < directionCount(); ++k) sum += setup_.weights[k] * glm::dvec3(directionalLight(v, k));
  return glm::vec3(sum / static_cast<double>(directionCount()));
}

bool LAOReference::addDirections(int n, const LAOComputeOptions& opt) {
  if (relightPending() > 0)
    throw Error("LAO: addDirections while a region update is queued (relightStep first)");
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return true;
  std::vector<Ray> rays;
  for (int q = 0; q < n; ++q) rays.push_back(rayFor(done_ + q));
  // After n more steps from k0: A = (k0 A^{k0} + sum_q w_q A_q) / (k0 + n).
  const int k0 = done_, k1 = done_ + n;
  const float keep = static_cast<float>(k0) / k1;

  if (activeFor_ == -1 && !pointMode_) buildActive(opt.skipEmpty);
  if (!pointMode_ && activeFor_ != static_cast<int>(opt.skipEmpty))
    throw Error("LAO: skipEmpty changed between addDirections calls; start a new LAOReference instead");
  std::vector<float> w(static_cast<std::size_t>(n));
  for (int q = 0; q < n; ++q) w[q] = static_cast<float>(setup_.weights[k0 + q]);

  // The new directions land in a compact buffer over the active voxels, committed only at the end.
  // Kept between calls: progressive callers add one direction at a time, and a fresh buffer would cost its
  // page faults every time. Each run clears its own part below.
  if (scratch_.size() != activeCount_) assignLarge(scratch_, activeCount_, glm::vec3(0.0f));
  std::vector<glm::vec3>& scratch = scratch_;
  std::atomic<long> runsDone{0};
  std::atomic<long> samples{0};
  const long runs = static_cast<long>(runs_.size());
  const std::thread::id caller = std::this_thread::get_id();
  const unsigned threads = opt.threads ? opt.threads : defaultThreadCount();
  // Runs go out in chunks of neighbours: fewer shared counters to bounce between cores (the packed path
  // has 10^5 short runs), and a core's consecutive runs read nearby field.
  constexpr long kChunk = 16;
  parallelFor((runs + kChunk - 1) / kChunk, threads, opt.cancel, [&](long c) {
    long local = 0;
    const long r1 = std::min(runs, (c + 1) * kChunk);
    for (long r = c * kChunk; r < r1; ++r) {
      const Run& run = runs_[r];
      std::fill_n(scratch.data() + run.offset, run.count, glm::vec3(0.0f));
      traceRun(run, rays.data(), w.data(), n, scratch.data() + run.offset, &local);
    }
    samples += local;
    const long doneNow = runsDone += r1 - c * kChunk;
    if (opt.progress && std::this_thread::get_id() == caller && c % 4 == 0)
      opt.progress(static_cast<double>(doneNow) / runs);
  });
  if (opt.cancel && opt.cancel->load()) return false;

  // Commit Eq. 9 on the active voxels; the others hold 1 whatever k is.
  if (!pointMode_) result();
  const float add = 1.0f / k1;
  parallelFor(runs, threads, nullptr, [&](long r) {
    const Run& run = runs_[r];
    glm::vec3* out = pointMode_ ? &pointLight_[run.offset] : &light_.voxels[run.target];
    const glm::vec3* in = scratch.data() + run.offset;
    for (int i = 0; i < run.count; ++i) out[i] = keep * out[i] + add * in[i];
  });
  done_ = k1;
  history_.emplace_back(k0, n);
  ++lightVersion_;
  samplesTaken_ += static_cast<double>(samples.load());
  if (opt.progress) opt.progress(1.0);
  return true;
}

} // namespace lao
