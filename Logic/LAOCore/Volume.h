#pragma once
// One image type for every voxel grid: CT in HU, incident light, masks. Geometry follows ITK/DICOM:
// physical = origin + direction * (spacing .* index), in LPS patient coordinates (mm). Slicer shows RAS:
// RAS = diag(-1,-1,1) * LPS; the NRRD writer records "space: left-posterior-superior" so Slicer converts.
#include "LAOCore/Error.h"
#include "LAOCore/LargeBuffer.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace lao {

struct VolumeStats; // VolumeStats.h: the HU range

// Data derived from the voxels, kept with them (as VTK's GetScalarRange caches): made at the first read
// (volumeStats()), dropped by Image::modified() and never copied (a copy computes its own). Thread-safe.
class DerivedCache {
public:
  DerivedCache() = default;
  DerivedCache(const DerivedCache&) {}
  DerivedCache(DerivedCache&&) noexcept {}
  DerivedCache& operator=(const DerivedCache&) {
    reset();
    return *this;
  }
  DerivedCache& operator=(DerivedCache&&) noexcept {
    reset();
    return *this;
  }
  void reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.reset();
    histogram_.reset();
    display_.reset();
  }
  template <typename Make> std::shared_ptr<const VolumeStats> stats(Make make) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stats_) stats_ = make();
    return stats_;
  }
  template <typename Make> std::shared_ptr<const std::vector<double>> histogram(Make make) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!histogram_) histogram_ = make();
    return histogram_;
  }

  // The HU on a display grid (DisplayVolume.h, displayHU): one step kept.
  template <typename Make>
  std::shared_ptr<const std::vector<std::int16_t>> display(int step, Make make) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!display_ || displayStep_ != step) display_ = make(), displayStep_ = step;
    return display_;
  }

private:
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const VolumeStats> stats_;
  mutable std::shared_ptr<const std::vector<double>> histogram_;
  mutable std::shared_ptr<const std::vector<std::int16_t>> display_;
  mutable int displayStep_ = 0;
};

struct Geometry {
  glm::ivec3 dims{0};        // voxels along i, j, k
  glm::dvec3 spacing{1.0};   // mm between voxel centres along i, j, k
  glm::dvec3 origin{0.0};    // LPS position of voxel (0,0,0) centre, mm
  glm::dmat3 direction{1.0}; // columns: LPS unit vectors of the i, j, k axes

  std::size_t voxelCount() const {
    return static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) *
           static_cast<std::size_t>(dims.z);
  }
  glm::dvec3 indexToPhysical(const glm::dvec3& ijk) const { return origin + direction * (spacing * ijk); }
  // direction is orthonormal (checked by validate()), so its inverse is its transpose.
  glm::dvec3 physicalToIndex(const glm::dvec3& p) const {
    return (glm::transpose(direction) * (p - origin)) / spacing;
  }
  // A physical direction (mm) expressed as a step in continuous index units.
  glm::dvec3 physicalToIndexVector(const glm::dvec3& v) const {
    return (glm::transpose(direction) * v) / spacing;
  }
  // Throws lao::Error when dims/spacing are not positive or direction is not orthonormal.
  void validate(const char* what) const;
  bool sameGrid(const Geometry& o, double tol = 1e-6) const;
};

template <typename T> struct Image {
  Geometry geometry;
  std::vector<T> voxels; // i fastest, then j, then k
  DerivedCache derived;  // HU range, histogram (VolumeStats.h); modified() after changing read voxels

  Image() = default;
  explicit Image(const Geometry& g, const T& fill = T{}) : geometry(g) {
    assignLarge(voxels, g.voxelCount(), fill);
  }

  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * geometry.dims.y + j) * geometry.dims.x + i;
  }
  T& at(int i, int j, int k) { return voxels[index(i, j, k)]; }
  const T& at(int i, int j, int k) const { return voxels[index(i, j, k)]; }
  const glm::ivec3& dims() const { return geometry.dims; }
  void modified() { derived.reset(); } // the voxels changed after their statistics were read
};

using Volume = Image<std::int16_t>;   // CT in Hounsfield units
using LightVolume = Image<glm::vec3>; // LAO incident light, RGB (ambient grey + gathered emission)

// Slice subdivision (ours; docs/METHOD.md, "Light reconstruction"). The light lives on the CT grid, and on
// slices much thicker than the in-plane spacing it cannot follow a surface between two slices: the image
// steps at the slice period. Subdividing each slice gap into n linear steps keeps the trilinear field
// exactly (up to rounding to int16) and gives the light n times as many slices.
// requested: 0 = auto (the slice spacing over the finer in-plane spacing, rounded, 1 below 1.5, at most 4),
// else that factor (1 = off).
int sliceSubdivision(const Geometry& g, int requested);
// The volume with n - 1 linear slices between every two (dims.z -> (dims.z - 1) n + 1, spacing.z / n,
// same origin and axes). n = 1 returns a copy.
Volume subdivideSlices(const Volume& v, int n);

} // namespace lao
