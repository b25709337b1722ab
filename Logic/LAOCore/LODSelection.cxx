#include "LAOCore/LODSelection.h"

#include "LAOCore/Classification.h"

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

namespace {
std::size_t texelsAt(int level) {
  const std::size_t n = samplesPerEdge(level);
  return n * n * n;
}

// err[b][L]: total squared significance error of block b at level L (sum over its voxels, from its joint
// histograms; L = 0 is exact, and a level is never worse than a coarser one), for the blocks that are not
// empty (some HU of their [min, max] has non-zero significance; listed in nonEmpty).
struct LevelErrors {
  std::vector<std::array<double, kLevels>> err;
  std::vector<int> nonEmpty;
};
LevelErrors levelErrors(const BlockPyramid& py, const std::vector<float>& alpha, int lo) {
  const int nb = py.blockCount();
  // Prefix count of HU with non-zero significance: a block is empty iff none lies in [min, max].
  std::vector<int> prefix(alpha.size() + 1, 0);
  for (std::size_t i = 0; i < alpha.size(); ++i) prefix[i + 1] = prefix[i] + (alpha[i] > 0.0f);
  LevelErrors out;
  out.err.resize(nb);
  for (int b = 0; b < nb; ++b) {
    if (prefix[py.maximum(b) - lo + 1] - prefix[py.minimum(b) - lo] == 0) continue;
    out.nonEmpty.push_back(b);
    std::array<double, kHistogramBins> a;
    for (int i = 0; i < kHistogramBins; ++i) {
      const double v = py.binValue(b, i) - lo;
      const int k = std::min(static_cast<int>(v), static_cast<int>(alpha.size()) - 1);
      a[i] = alpha[k];
    }
    std::array<double, kLevels>& err = out.err[b];
    err[0] = 0.0;
    for (int l = 1; l < kLevels; ++l) {
      const std::uint16_t* J = py.jointHistogram(b, l);
      double e = 0.0;
      for (int i = 0; i < kHistogramBins; ++i)
        for (int j = 0; j < kHistogramBins; ++j)
          e += J[i * kHistogramBins + j] * (a[i] - a[j]) * (a[i] - a[j]);
      err[l] = e;
    }
    // The histogram estimate can be non-monotonic.
    for (int l = kLevels - 2; l >= 0; --l) err[l] = std::min(err[l], err[l + 1]);
  }
  return out;
}

// Greedy refinement from the non-empty blocks' coarsest level: the block with the best error reduction per
// added byte first (ties to the lower index), while the budget allows; a refinement that does not fit is
// dropped, a smaller one of another block may still fit.
void refineUnderBudget(const LevelErrors& e, const LODSettings& settings, std::size_t budget,
                       LODSelection& out) {
  struct Step {
    double gain;
    int block;
    bool operator<(const Step& o) const { return gain < o.gain || (gain == o.gain && block > o.block); }
  };
  std::priority_queue<Step> queue;
  auto push = [&](int b) {
    const int l = out.level[b];
    if (l <= settings.minLevel) return;
    const double added = static_cast<double>(texelsAt(l - 1) - texelsAt(l));
    queue.push({(e.err[b][l] - e.err[b][l - 1]) / added, b});
  };
  for (int b : e.nonEmpty) push(b);
  while (!queue.empty()) {
    const Step s = queue.top();
    queue.pop();
    const int l = out.level[s.block];
    const std::size_t more = texelsAt(l - 1) - texelsAt(l);
    if ((out.texels + more) * LODSettings::kBytesPerTexel > budget) continue;
    out.level[s.block] = static_cast<std::uint8_t>(l - 1);
    out.texels += more;
    push(s.block);
  }
}

// The selection's level histogram, bytes, data reduction and mean error per voxel.
void summarize(const BlockPyramid& py, const LevelErrors& e, LODSelection& out) {
  double total = 0.0, voxels = 0.0;
  for (int b = 0; b < py.blockCount(); ++b) {
    voxels += py.voxelCount(b);
    if (isEmptyLevel(out.level[b]))
      ++out.histogram[kLevels];
    else {
      ++out.histogram[out.level[b]];
      total += e.err[b][out.level[b]];
    }
  }
  out.bytes = out.texels * LODSettings::kBytesPerTexel;
  out.reduction = out.bytes ? static_cast<double>(out.fullBytes) / out.bytes : 0.0;
  out.error = voxels > 0 ? total / voxels : 0.0;
}
} // namespace

LODSelection selectLOD(const BlockPyramid& py, const VolumeProperty& vp, const LAOParameters& p,
                       const LODSettings& settings) {
  settings.validate();
  const int nb = py.blockCount();
  const HURange range = scalarRange(py);
  const LevelErrors errors = levelErrors(py, significanceTable(vp, p, range.lo, range.hi), range.lo);

  // Empty blocks at the empty level, the others at the coarsest allowed; then refined under the budget.
  LODSelection out;
  const int emptyValue =
      settings.emptyLevel == kEmptyLevel ? kEmptyLevel : (kEmptyFlag | settings.emptyLevel);
  out.level.assign(nb, static_cast<std::uint8_t>(emptyValue));
  const std::size_t emptyTexels = settings.emptyLevel == kEmptyLevel ? 0 : texelsAt(settings.emptyLevel);
  out.texels = (nb - errors.nonEmpty.size()) * emptyTexels;
  for (int b : errors.nonEmpty) {
    out.level[b] = static_cast<std::uint8_t>(settings.maxLevel);
    out.texels += texelsAt(settings.maxLevel);
  }
  out.fullBytes = static_cast<std::size_t>(nb) * texelsAt(0) * LODSettings::kBytesPerTexel;
  const std::size_t budget = settings.budgetBytes ? settings.budgetBytes : static_cast<std::size_t>(-1);
  if (out.texels * LODSettings::kBytesPerTexel > budget)
    throw Error(cat("LOD budget ", budget, " bytes is below the minimum of ",
                    out.texels * LODSettings::kBytesPerTexel, " bytes for ", errors.nonEmpty.size(),
                    " non-empty blocks at ", samplesPerEdge(settings.maxLevel), "^3"));
  refineUnderBudget(errors, settings, budget, out);
  summarize(py, errors, out);
  return out;
}

} // namespace lao
