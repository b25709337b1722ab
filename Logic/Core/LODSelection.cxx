#include "LODSelection.h"

#include "Classification.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace lao {

using namespace multires;

void LODSettings::validate() const {
  if (minLevel < 0 || minLevel > kCoarsestNonEmpty)
    throw Error(cat("LOD minLevel ", minLevel, ": expected 0 to ", kCoarsestNonEmpty));
  if (emptyLevel != kEmptyLevel && (emptyLevel < 0 || emptyLevel >= kLevels))
    throw Error(cat("LOD emptyLevel ", emptyLevel, ": expected 0 to ", kLevels - 1, " or ", kEmptyLevel,
                    " (not stored)"));
  if (maxLevel < minLevel || maxLevel > kCoarsestNonEmpty)
    throw Error(cat("LOD maxLevel ", maxLevel, ": expected ", minLevel, " to ", kCoarsestNonEmpty,
                    " (non-empty blocks keep at least 4^3 samples)"));
}

std::vector<float> significanceTable(const VolumeProperty& vp, const LAOParameters& p, int lo, int hi) {
  std::vector<float> a(static_cast<std::size_t>(hi - lo + 1));
  for (int h = lo; h <= hi; ++h) {
    double s = std::clamp(vp.scalarOpacity.evaluate(h), 0.0, 1.0);
    if (p.absorption.enabled) s = std::max(s, std::clamp(p.absorption.opacity.evaluate(h), 0.0, 1.0));
    glm::dvec3 c;
    if (emissionStrength(p, h, &c) > 0.0 && glm::length(c) > 0.0) s = 1.0;
    a[h - lo] = static_cast<float>(s);
  }
  return a;
}

LODSelection selectLOD(const BlockPyramid& py, const VolumeProperty& vp, const LAOParameters& p,
                       const LODSettings& settings) {
  settings.validate();
  const int nb = py.blockCount();
  int lo = 32767, hi = -32768;
  for (int b = 0; b < nb; ++b) lo = std::min<int>(lo, py.minimum(b)), hi = std::max<int>(hi, py.maximum(b));
  const std::vector<float> alpha = significanceTable(vp, p, lo, hi);
  // Prefix count of HU with non-zero significance: a block is empty iff none lies in [min, max].
  std::vector<int> prefix(alpha.size() + 1, 0);
  for (std::size_t i = 0; i < alpha.size(); ++i) prefix[i + 1] = prefix[i] + (alpha[i] > 0.0f);
  auto texels = [](int level) {
    const std::size_t n = samplesPerEdge(level);
    return n * n * n;
  };

  LODSelection out;
  const int emptyValue =
      settings.emptyLevel == kEmptyLevel ? kEmptyLevel : (kEmptyFlag | settings.emptyLevel);
  out.level.assign(nb, static_cast<std::uint8_t>(emptyValue));
  const std::size_t emptyTexels = settings.emptyLevel == kEmptyLevel ? 0 : texels(settings.emptyLevel);
  // err[b][L]: total squared opacity error of block b at level L (sum over its voxels), L = 0 is exact.
  std::vector<std::array<double, kLevels>> err(nb);
  std::vector<int> nonEmpty;
  for (int b = 0; b < nb; ++b) {
    if (prefix[py.maximum(b) - lo + 1] - prefix[py.minimum(b) - lo] == 0) {
      out.texels += emptyTexels;
      continue;
    }
    nonEmpty.push_back(b);
    std::array<double, kHistogramBins> a;
    for (int i = 0; i < kHistogramBins; ++i) {
      const double v = py.binValue(b, i) - lo;
      const int k = std::min(static_cast<int>(v), static_cast<int>(alpha.size()) - 1);
      a[i] = alpha[k];
    }
    err[b][0] = 0.0;
    for (int l = 1; l < kLevels; ++l) {
      const std::uint16_t* J = py.jointHistogram(b, l);
      double e = 0.0;
      for (int i = 0; i < kHistogramBins; ++i)
        for (int j = 0; j < kHistogramBins; ++j)
          e += J[i * kHistogramBins + j] * (a[i] - a[j]) * (a[i] - a[j]);
      err[b][l] = e;
    }
    // A level is never worse than a coarser one (the histogram estimate can be non-monotonic).
    for (int l = kLevels - 2; l >= 0; --l) err[b][l] = std::min(err[b][l], err[b][l + 1]);
    out.level[b] = static_cast<std::uint8_t>(settings.maxLevel);
    out.texels += texels(settings.maxLevel);
  }
  out.fullBytes = static_cast<std::size_t>(nb) * texels(0) * LODSettings::kBytesPerTexel;
  const std::size_t budget = settings.budgetBytes ? settings.budgetBytes : static_cast<std::size_t>(-1);
  if (out.texels * LODSettings::kBytesPerTexel > budget)
    throw Error(cat("LOD budget ", budget, " bytes is below the minimum of ",
                    out.texels * LODSettings::kBytesPerTexel, " bytes for ", nonEmpty.size(),
                    " non-empty blocks at ", samplesPerEdge(settings.maxLevel), "^3"));

  // Greedy: refine the block with the best error reduction per added byte; ties go to the lower index.
  struct Step {
    double gain;
    int block;
    bool operator<(const Step& o) const { return gain < o.gain || (gain == o.gain && block > o.block); }
  };
  std::priority_queue<Step> queue;
  auto push = [&](int b) {
    const int l = out.level[b];
    if (l <= settings.minLevel) return;
    const double added = static_cast<double>(texels(l - 1) - texels(l));
    queue.push({(err[b][l] - err[b][l - 1]) / added, b});
  };
  for (int b : nonEmpty) push(b);
  while (!queue.empty()) {
    const Step s = queue.top();
    queue.pop();
    const int l = out.level[s.block];
    const std::size_t more = texels(l - 1) - texels(l);
    if ((out.texels + more) * LODSettings::kBytesPerTexel > budget) continue; // a smaller refinement may fit
    out.level[s.block] = static_cast<std::uint8_t>(l - 1);
    out.texels += more;
    push(s.block);
  }

  double total = 0.0, voxels = 0.0;
  for (int b = 0; b < nb; ++b) {
    voxels += py.voxelCount(b);
    if (isEmptyLevel(out.level[b]))
      ++out.histogram[kLevels];
    else {
      ++out.histogram[out.level[b]];
      total += err[b][out.level[b]];
    }
  }
  out.bytes = out.texels * LODSettings::kBytesPerTexel;
  out.reduction = out.bytes ? static_cast<double>(out.fullBytes) / out.bytes : 0.0;
  out.error = voxels > 0 ? total / voxels : 0.0;
  return out;
}

} // namespace lao
