// The synthetic head: the fast build (supersampling only near a surface) equals the plain 3x3x3 mean of
// the tissue model at every voxel, and a slab keeps the cube's spacing and centre.
#include "LAOCore/Phantom.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace lao;

namespace {
std::int16_t bruteForce(const Geometry& g, int i, int j, int k) {
  const double h = g.spacing.x / 3.0;
  const glm::dvec3 c = g.indexToPhysical(glm::dvec3(i, j, k));
  double sum = 0.0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) sum += headPhantomHU(c + h * glm::dvec3(dx, dy, dz));
  return static_cast<std::int16_t>(std::lround(sum / 27.0));
}
} // namespace

TEST(Phantom, EqualsTheSupersampledModelAtEveryVoxel) {
  for (const glm::ivec3 dims : {glm::ivec3(16), glm::ivec3(41, 37, 29)}) {
    const Volume v = makeHeadPhantom(dims);
    ASSERT_EQ(v.dims(), dims);
    long mismatches = 0, partial = 0;
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          const std::int16_t want = bruteForce(v.geometry, i, j, k);
          mismatches += v.at(i, j, k) != want;
          partial += want != std::lround(headPhantomHU(v.geometry.indexToPhysical(glm::dvec3(i, j, k))));
        }
    EXPECT_EQ(mismatches, 0) << dims.x << "x" << dims.y << "x" << dims.z;
    EXPECT_GT(partial, 0) << "the supersampled edges differ from the centre samples somewhere";
  }
}

TEST(Phantom, SlabKeepsTheSpacingOfItsLargestSide) {
  const Volume cube = makeHeadPhantom(64), slab = makeHeadPhantom(glm::ivec3(64, 64, 32));
  EXPECT_DOUBLE_EQ(slab.geometry.spacing.z, cube.geometry.spacing.x);
  // Centred on the head: the slab's middle slices are the cube's.
  for (int j = 0; j < 64; j += 7)
    for (int i = 0; i < 64; i += 5) EXPECT_EQ(slab.at(i, j, 15), cube.at(i, j, 31));
  EXPECT_THROW(makeHeadPhantom(glm::ivec3(64, 64, 8)), Error);
}

// A slab of slices (what lao phantom writes at a time) is the same slices of the whole volume, made from
// the brute-force model wherever a slab begins.
TEST(Phantom, SlabsOfSlicesAreTheWholeVolumesSlices) {
  const glm::ivec3 dims(23, 19, 17);
  const Geometry g = headPhantomGeometry(dims);
  std::vector<std::int16_t> slab(static_cast<std::size_t>(dims.x) * dims.y * 5);
  for (int z0 = 0; z0 < dims.z; z0 += 5) {
    const int z1 = std::min(dims.z, z0 + 5);
    headPhantomSlices(g, z0, z1, slab.data());
    for (int k = z0; k < z1; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i)
          ASSERT_EQ(slab[(static_cast<std::size_t>(k - z0) * dims.y + j) * dims.x + i],
                    bruteForce(g, i, j, k))
              << i << "," << j << "," << k;
  }
  EXPECT_THROW(headPhantomGeometry(glm::ivec3(64, 64, kPhantomMaxSide + 1)), Error);
}
