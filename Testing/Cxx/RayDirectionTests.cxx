#include "LAOCore/Error.h"
#include "LAOCore/RayDirections.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lao;

namespace {
struct Case {
  RayFamily family;
  int counts[4];
};
const Case kCases[] = {
    {RayFamily::TetrahedronVertices, {4, 10, 34, 130}},   {RayFamily::OctahedronVertices, {6, 18, 66, 258}},
    {RayFamily::IcosahedronVertices, {12, 42, 162, 642}}, {RayFamily::TetrahedronFaces, {4, 16, 64, 256}},
    {RayFamily::OctahedronFaces, {8, 32, 128, 512}},      {RayFamily::IcosahedronFaces, {20, 80, 320, 1280}}};
} // namespace

TEST(RayDirections, CountsMatchTheTable) {
  for (const Case& c : kCases)
    for (int level = 0; level < 4; ++level)
      EXPECT_EQ(rayDirections(c.family, level).size(), static_cast<std::size_t>(c.counts[level]))
          << toString(c.family) << " level " << level;
}

TEST(RayDirections, UnitLengthDistinctAndZeroMean) {
  for (const Case& c : kCases)
    for (int level = 0; level < 3; ++level) {
      const auto d = rayDirections(c.family, level);
      glm::dvec3 mean(0.0);
      double closest = 2.0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        EXPECT_NEAR(glm::length(d[i]), 1.0, 1e-12);
        mean += d[i];
        for (std::size_t j = i + 1; j < d.size(); ++j) closest = std::min(closest, glm::length(d[i] - d[j]));
      }
      mean /= static_cast<double>(d.size());
      EXPECT_LT(glm::length(mean), 1e-9) << toString(c.family) << " level " << level;
      // Near-uniform: no two directions closer than 0.4 x the ideal spacing sqrt(4 pi / K).
      EXPECT_GT(closest, 0.4 * std::sqrt(4.0 * M_PI / d.size())) << toString(c.family) << " level " << level;
    }
}

TEST(RayDirections, WeightsAverageOneAndFavourTheDirection) {
  const auto d = rayDirections(RayFamily::IcosahedronVertices, 1);
  const auto w = directionalWeights(d, {0, 0, 1}, 0.6);
  double sum = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    sum += w[k];
    for (std::size_t j = 0; j < d.size(); ++j)
      if (d[k].z > d[j].z + 1e-9) {
        EXPECT_GT(w[k], w[j]);
      }
  }
  EXPECT_NEAR(sum / d.size(), 1.0, 1e-12);
  for (double x : directionalWeights(d, {0, 0, 1}, 0.0)) EXPECT_EQ(x, 1.0);
}

TEST(RayDirections, RejectsBadLevel) {
  EXPECT_THROW(rayDirections(RayFamily::OctahedronVertices, 5), Error);
  EXPECT_THROW(rayDirections(RayFamily::OctahedronVertices, -1), Error);
}
