// lao info --lao-error (LAOError.h) on phantoms whose incident light has a closed form per direction.
#include "LAOCore/LAOError.h"
#include "LAOCore/RayDirections.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace lao;

namespace {
LAOParameters params() {
  LAOParameters p;
  p.radius = 6.0;
  p.offset = 0.5;
  p.stepFactor = 0.1;
  p.opacityUnitDistance = 1.0;
  return p;
}

// Eq. 3 with Eq. 5 along one ray in a medium of extinction tau (per mm) that ends at te (mm from the voxel;
// empty space beyond): A_k = (1/L) [int_a^min(te,R) exp(-tau (t - a)) dt + exp(-tau (te - a)) (R - te)+].
double rayLight(double tau, double a, double R, double te) {
  const double L = R - a, end = std::clamp(te, a, R);
  const double inMedium = (1.0 - std::exp(-tau * (end - a))) / tau;
  return (inMedium + std::exp(-tau * (end - a)) * (R - end)) / L;
}

// A of the direction set at voxel v of a unit-spaced box filled with the medium: each ray leaves the index
// box [0, n - 1]^3 at te.
double boxLight(const std::vector<glm::dvec3>& dirs, const glm::ivec3& v, int n, double tau,
                const LAOParameters& p) {
  double sum = 0.0;
  for (const glm::dvec3& k : dirs) {
    double te = 1e300;
    for (int a = 0; a < 3; ++a) {
      if (k[a] > 1e-12) te = std::min(te, (n - 1 - v[a]) / k[a]);
      if (k[a] < -1e-12) te = std::min(te, -v[a] / k[a]);
    }
    sum += rayLight(tau, p.offset, p.radius, te);
  }
  return sum / static_cast<double>(dirs.size());
}
} // namespace

TEST(LAOError, EmptyTissueIsExactWithEveryRaySet) {
  const Volume v = test::makeVolume(test::cube(20), [](const glm::dvec3&) { return 0.0; });
  VolumeProperty vp = test::constantOpacity(0.0);
  vp.scalarOpacity.points = {{-4000, 1e-9}, {4000, 1e-9}}; // drawn, but nothing absorbs
  LAOErrorOptions o;
  o.samples = 50;
  const LAOErrorReport r = measureLAOError(v, vp, params(), o);
  ASSERT_EQ(r.samples.size(), 50u);
  EXPECT_EQ(r.visibleVoxels, 8000u);
  EXPECT_NEAR(r.meanLight, 1.0, 1e-5);
  EXPECT_LT(r.light.max, 1e-5);
}

// A homogeneous box: at every sampled voxel both ray sets match their closed forms, and the reported
// error statistics are those of the closed forms' difference.
TEST(LAOError, HomogeneousBoxMatchesTheClosedFormPerVoxel) {
  const int n = 24;
  const double alpha = 0.1, tau = -std::log(1.0 - alpha);
  const Volume v = test::makeVolume(test::cube(n), [](const glm::dvec3&) { return 100.0; });
  const LAOParameters p = params();
  LAOErrorOptions o;
  o.samples = 300;
  o.seed = 7;
  const LAOErrorReport r = measureLAOError(v, test::constantOpacity(alpha), p, o);
  ASSERT_EQ(r.samples.size(), 300u);
  EXPECT_EQ(r.directions, 20);
  EXPECT_EQ(r.referenceDirections, 642);
  const auto ours = rayDirections(p.rayFamily, p.subdivision);
  const auto dense = rayDirections(RayFamily::IcosahedronVertices, 3);
  std::vector<double> diff;
  int nearFace = 0;
  for (const LAOErrorSample& s : r.samples) {
    const double a18 = boxLight(ours, s.voxel, n, tau, p), a642 = boxLight(dense, s.voxel, n, tau, p);
    EXPECT_NEAR(s.light.x, a18, 0.005) << s.voxel.x << "," << s.voxel.y << "," << s.voxel.z;
    EXPECT_NEAR(s.reference.x, a642, 0.005) << s.voxel.x << "," << s.voxel.y << "," << s.voxel.z;
    diff.push_back(std::abs(a18 - a642));
    nearFace += glm::any(glm::lessThan(s.voxel, glm::ivec3(6))) ||
                glm::any(glm::greaterThan(s.voxel, glm::ivec3(n - 7)));
  }
  EXPECT_GT(nearFace, 100); // the sample covers voxels whose rays leave the box, where the sets differ
  const ErrorStatistics e = errorStatistics(diff);
  EXPECT_GT(e.max, 0.01); // the 18-ray set does err there: the comparison below is not 0 == 0
  EXPECT_NEAR(r.light.rms, e.rms, 0.005);
  EXPECT_NEAR(r.light.p95, e.p95, 0.005);
}

TEST(LAOError, TheSampleIsSeededAndRestrictedToDrawnTissue) {
  const Geometry g = test::cube(20);
  // Drawn tissue only in the half x >= 10 (HU 100); the rest is air the TF hides.
  const Volume v = test::makeVolume(g, [](const glm::dvec3& q) { return q.x >= 10.0 ? 100.0 : -1000.0; });
  const VolumeProperty vp = test::stepOpacity(0.0, 1.0);
  LAOErrorOptions o;
  o.samples = 100;
  const LAOErrorReport a = measureLAOError(v, vp, params(), o), b = measureLAOError(v, vp, params(), o);
  o.seed = 2;
  const LAOErrorReport c = measureLAOError(v, vp, params(), o);
  EXPECT_EQ(a.visibleVoxels, 4000u);
  bool sameAsB = true, sameAsC = true;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_GE(a.samples[i].voxel.x, 10);
    sameAsB = sameAsB && a.samples[i].voxel == b.samples[i].voxel && a.samples[i].light == b.samples[i].light;
    sameAsC = sameAsC && a.samples[i].voxel == c.samples[i].voxel;
  }
  EXPECT_TRUE(sameAsB);
  EXPECT_FALSE(sameAsC);
  EXPECT_THROW(
      measureLAOError(test::makeVolume(g, [](const glm::dvec3&) { return -1000.0; }), vp, params(), o),
      Error);
}
