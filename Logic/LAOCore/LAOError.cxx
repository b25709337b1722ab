#include "LAOCore/LAOError.h"

#include "LAOCore/Error.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/Parallel.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace lao {

namespace {
float luminanceOf(const glm::vec3& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; // Rec. 709
}

// Reservoir sampling (Algorithm R) over the visible voxels in index order: one pass, O(n) memory, and the
// same sample for the same volume, TF and seed on every machine (mt19937_64 and the integer draws are
// specified by the standard; uniform_int_distribution is not, so the draw is a plain modulo).
std::vector<std::size_t> sampleVisible(const Volume& ct, const VolumeProperty& vp, int n, std::uint64_t seed,
                                       std::size_t* population) {
  const HURange r = scalarRange(ct);
  std::vector<std::uint8_t> drawn(static_cast<std::size_t>(r.hi - r.lo + 1));
  for (int hu = r.lo; hu <= r.hi; ++hu) drawn[hu - r.lo] = vp.scalarOpacity.evaluate(hu) > 0.0;
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> pick;
  std::size_t seen = 0;
  for (std::size_t i = 0; i < ct.voxels.size(); ++i) {
    if (!drawn[ct.voxels[i] - r.lo]) continue;
    if (pick.size() < static_cast<std::size_t>(n))
      pick.push_back(i);
    else if (const std::size_t j = rng() % (seen + 1); j < pick.size())
      pick[j] = i;
    ++seen;
  }
  *population = seen;
  std::sort(pick.begin(), pick.end());
  return pick;
}
} // namespace

ErrorStatistics errorStatistics(std::vector<double> d) {
  ErrorStatistics s;
  if (d.empty()) return s;
  double sq = 0.0;
  for (double v : d) sq += v * v, s.mean += v, s.max = std::max(s.max, v);
  s.rms = std::sqrt(sq / d.size());
  s.mean /= d.size();
  // Nearest rank: the smallest value at or above 95% of the sample.
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * d.size())) - 1;
  std::nth_element(d.begin(), d.begin() + rank, d.end());
  s.p95 = d[rank];
  return s;
}

LAOErrorReport measureLAOError(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p,
                               const LAOErrorOptions& o) {
  if (o.samples < 1) throw Error(cat("LAO error sample of ", o.samples, " voxels: expected at least 1"));
  LAOParameters dense = p;
  dense.rayFamily = o.referenceFamily;
  dense.subdivision = o.referenceLevel;
  const LAOReference ours(ct, vp, p), reference(ct, vp, dense);
  LAOErrorReport rep;
  rep.directions = ours.directionCount();
  rep.referenceDirections = reference.directionCount();
  const std::vector<std::size_t> pick = sampleVisible(ct, vp, o.samples, o.seed, &rep.visibleVoxels);
  if (pick.empty()) throw Error("LAO error: the transfer function shows no voxel of this volume");
  rep.samples.resize(pick.size());
  const glm::ivec3 d = ct.dims();
  parallelFor(static_cast<long>(pick.size()), defaultThreadCount(), nullptr, [&](long i) {
    const std::size_t at = pick[i], sy = static_cast<std::size_t>(d.x), sz = sy * d.y;
    LAOErrorSample& s = rep.samples[i];
    s.voxel =
        glm::ivec3(static_cast<int>(at % sy), static_cast<int>(at / sy % d.y), static_cast<int>(at / sz));
    s.light = ours.incidentLight(s.voxel);
    s.reference = reference.incidentLight(s.voxel);
    const glm::vec3 c(vp.color.evaluate(ct.voxels[at]));
    const float e = static_cast<float>(o.exposure);
    s.luminance = std::min(1.0f, luminanceOf(e * c * s.light));
    s.referenceLuminance = std::min(1.0f, luminanceOf(e * c * s.reference));
  });
  std::vector<double> dA, dY;
  for (const LAOErrorSample& s : rep.samples) {
    dA.push_back(std::abs(luminanceOf(s.light) - luminanceOf(s.reference)));
    dY.push_back(std::abs(s.luminance - s.referenceLuminance));
    rep.meanLight += luminanceOf(s.reference) / rep.samples.size();
  }
  rep.light = errorStatistics(std::move(dA));
  rep.luminance = errorStatistics(std::move(dY));
  return rep;
}

} // namespace lao
