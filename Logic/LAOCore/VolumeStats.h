#pragma once
// What every front end reads of a CT besides its voxels: the HU range (the TF editors' axis, the tables'
// extent) and the histogram behind the TF editors. Computed once per volume and kept with it
// (Image::derived), so a render, a step or a panel refresh reads it instead of scanning the voxels.
#include "LAOCore/Classification.h"
#include "LAOCore/Volume.h"

#include <cstddef>
#include <vector>

namespace lao {

struct VolumeStats {
  static constexpr int kBins = 256;
  HURange range; // [min, max] of the voxels
};

// The volume's statistics: scanned at the first call, then the kept ones (throws for an empty volume).
// scalarRange(v) (Classification.h) is volumeStats(v).range.
const VolumeStats& volumeStats(const Volume& v);
// kBins counts over the HU range, made at the first call (the TF editors'; batch runs never scan for it).
std::shared_ptr<const std::vector<double>> volumeHistogram(const Volume& v);
long volumeStatsScans(); // range scans done so far in this process (tests: once per volume)

// The one histogram: `bins` counts of value(i), i < n, over [lo, hi] (values outside go to the end bins).
template <typename Value>
std::vector<double> histogram(std::size_t n, Value value, double lo, double hi,
                              int bins = VolumeStats::kBins) {
  std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
  const double scale = bins / (hi > lo ? hi - lo : 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double b = (value(i) - lo) * scale;
    counts[b <= 0 ? 0 : b >= bins - 1 ? bins - 1 : static_cast<std::size_t>(b)] += 1.0;
  }
  return counts;
}

} // namespace lao
