// Analytic cases for the CPU LAO reference (docs/METHOD.md, Eq. 3-9).
#include "LAOCore/LAOReference.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/RayDirections.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lao;

namespace {
LAOParameters params(double R = 10.0, double a = 0.5) {
  LAOParameters p;
  p.radius = R;
  p.offset = a;
  p.opacityUnitDistance = 1.0;
  return p;
}
LAOComputeOptions exhaustive() {
  LAOComputeOptions o;
  o.skipEmpty = false;
  return o;
}
} // namespace

TEST(LAOReference, EmptyNeighbourhoodGivesOne) {
  const Volume v = test::makeVolume(test::cube(24), [](const glm::dvec3&) { return 0.0; });
  LAOReference lao(v, test::constantOpacity(0.0), params());
  const glm::vec3 A = lao.incidentLight({12, 12, 12});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(A[c], 1.0, 1e-6);
}

// Eq. 3 with Eq. 5 in a medium of constant extinction tau: A = (1 - exp(-tau L)) / (tau L), L = R - a.
TEST(LAOReference, HomogeneousMediumMatchesClosedForm) {
  const double alpha = 0.1, R = 10.0, a = 0.5;
  const double tau = -std::log(1.0 - alpha) / 1.0; // per mm, opacityUnitDistance = 1 mm
  const double L = R - a;
  const double expected = (1.0 - std::exp(-tau * L)) / (tau * L);
  const Volume v = test::makeVolume(test::cube(25), [](const glm::dvec3&) { return 100.0; });
  LAOParameters p = params(R, a);
  p.stepFactor = 0.25;
  LAOReference lao(v, test::constantOpacity(alpha), p);
  EXPECT_NEAR(lao.incidentLight({12, 12, 12}).x, expected, 1e-3);
  // Every direction sees the same medium, so each A_k matches too.
  for (int k = 0; k < lao.directionCount(); ++k)
    EXPECT_NEAR(lao.directionalLight({12, 12, 12}, k).x, expected, 1e-3);
}

// An opaque half-space through the voxel blocks the directions pointing into it: A = 1/2 plus the first
// sample's own light l_1 = Delta / (2 (R - a)) on the blocked half (it is lit before it attenuates).
TEST(LAOReference, OpaqueHalfSpaceGivesHalf) {
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.31, 0.52, 0.79)); // no ray direction lies in the plane
  const Geometry g = test::cube(31);
  const glm::dvec3 c = g.indexToPhysical(glm::dvec3(15));
  // HU = 1000 * signed distance: trilinear interpolation reproduces a linear field exactly.
  const Volume v = test::makeVolume(
      g, [&](const glm::dvec3& p) { return std::clamp(1000.0 * glm::dot(p - c, n), -30000.0, 30000.0); });
  for (RayFamily f : {RayFamily::OctahedronVertices, RayFamily::IcosahedronVertices}) {
    LAOParameters p = params(10.0, 0.5);
    p.rayFamily = f;
    LAOReference lao(v, test::stepOpacity(0.0, 1.0), p);
    const double l1 = lao.step() / (2.0 * (p.radius - p.offset));
    EXPECT_NEAR(lao.incidentLight({15, 15, 15}).x, 0.5 + 0.5 * l1, 1e-3) << toString(f);
  }
}

// A transparent luminous shell r1 < r < r2 around the voxel: every ray crosses r2 - r1 of it, so with
// c_E relative to 1/(R - a) (Eq. 8, ours) A = 1 + c_E (r2 - r1) / (R - a), in the emission color.
TEST(LAOReference, LuminousShellLightsTheCentre) {
  const double r1 = 3.0, r2 = 6.0, R = 10.0, a = 0.5;
  const Geometry g = test::cube(49, glm::dvec3(0.5));
  const glm::dvec3 c = g.indexToPhysical(glm::dvec3(24));
  // Radial HU profile with 1 mm linear ramps centred on r1 and r2: its integral along a ray is r2 - r1.
  const Volume v = test::makeVolume(g, [&](const glm::dvec3& p) {
    const double r = glm::length(p - c);
    return 1000.0 * std::clamp(std::min(r - r1 + 0.5, r2 + 0.5 - r), 0.0, 1.0);
  });
  LAOParameters p = params(R, a);
  p.emission.enabled = true;
  p.emission.color.points = {{0, {1.0, 0.5, 0.25}}, {1000, {1.0, 0.5, 0.25}}};
  p.emission.strength.points = {{0, 0.0}, {1000, 1.0}}; // linear in HU: interpolation keeps the integral
  p.emission.gain = 2.0;
  LAOReference lao(v, test::constantOpacity(0.0), p);
  const glm::vec3 A = lao.incidentLight({24, 24, 24});
  const double e = 2.0 * (r2 - r1) / (R - a);
  EXPECT_NEAR(A.r, 1.0 + e * 1.0, 0.02);
  EXPECT_NEAR(A.g, 1.0 + e * 0.5, 0.02);
  EXPECT_NEAR(A.b, 1.0 + e * 0.25, 0.02);
}

TEST(LAOReference, AbsorptionTFReplacesOpacityInsideLAO) {
  const Volume v = test::makeVolume(test::cube(25), [](const glm::dvec3&) { return 100.0; });
  LAOParameters p = params();
  const VolumeProperty vp = test::constantOpacity(0.0); // the renderer sees nothing...
  LAOReference plain(v, vp, p);
  p.absorption.enabled = true;
  p.absorption.opacity.points = {{-4000, 0.2}, {4000, 0.2}}; // ...but the LAO pass absorbs
  LAOReference absorbing(v, vp, p);
  EXPECT_NEAR(plain.incidentLight({12, 12, 12}).x, 1.0, 1e-6);
  const double tau = -std::log(0.8), L = p.radius - p.offset;
  EXPECT_NEAR(absorbing.incidentLight({12, 12, 12}).x, (1.0 - std::exp(-tau * L)) / (tau * L), 2e-3);
}

// Eq. 9 after K single-direction steps equals Eq. 7, for uniform and directional weights.
TEST(LAOReference, ProgressiveEqualsFullSum) {
  const Geometry g = test::cube(12);
  const Volume v =
      test::makeVolume(g, [](const glm::dvec3& p) { return 40.0 * (p.x + 2.0 * p.y) - 15.0 * p.z; });
  VolumeProperty vp = test::constantOpacity(0.0);
  vp.scalarOpacity.points = {{-400, 0.0}, {600, 0.6}};
  LAOParameters p = params(4.0, 0.5);
  p.weightBias = 0.5;
  LAOReference lao(v, vp, p);
  LAOComputeOptions o = exhaustive();
  o.threads = 2;
  for (int k = 0; k < lao.directionCount(); ++k) ASSERT_TRUE(lao.addDirections(1, o));
  EXPECT_EQ(lao.directionsDone(), lao.directionCount());
  double maxErr = 0.0;
  for (int k = 0; k < 12; k += 3)
    for (int j = 0; j < 12; j += 2)
      for (int i = 0; i < 12; ++i)
        maxErr = std::max(maxErr, static_cast<double>(
                                      std::abs(lao.result().at(i, j, k).x - lao.incidentLight({i, j, k}).x)));
  EXPECT_LT(maxErr, 1e-5);
}

// The row kernel (rows sharing their trilinear weights) against the per-voxel trace(), with emission and a
// cropping plane: every kept voxel, all three channels.
TEST(LAOReference, RowKernelMatchesPerVoxelTraceWithEmissionAndClip) {
  const Volume v = test::makeVolume(test::cube(14), [](const glm::dvec3& q) {
    return 60.0 * q.x - 35.0 * q.y + 20.0 * q.z + 150.0 * std::sin(q.x * q.y / 9.0);
  });
  VolumeProperty vp = test::constantOpacity(0.0);
  vp.scalarOpacity.points = {{-400, 0.0}, {600, 0.5}};
  LAOParameters p = params(4.0, 0.5);
  p.emission.enabled = true;
  p.emission.color.points = {{-400, {1.0, 0.2, 0.1}}, {800, {0.1, 0.4, 1.0}}};
  p.emission.strength.points = {{-400, 0.0}, {200, 1.0}, {800, 0.3}};
  p.clipPlanes.push_back({glm::dvec3(0, 0, 4.5), glm::dvec3(0, 0.6, 0.8)});
  LAOReference lao(v, vp, p);
  ASSERT_TRUE(lao.computeAll(exhaustive()));
  double maxErr = 0.0, maxEmission = 0.0;
  int kept = 0;
  for (int k = 0; k < 14; ++k)
    for (int j = 0; j < 14; ++j)
      for (int i = 0; i < 14; ++i) {
        if (0.6 * j + 0.8 * (k - 4.5) < 0.0) continue; // removed: it takes its projection's light instead
        ++kept;
        const glm::vec3 row = lao.result().at(i, j, k), voxel = lao.incidentLight({i, j, k});
        maxErr = std::max(maxErr, static_cast<double>(glm::length(row - voxel)));
        maxEmission = std::max(maxEmission, static_cast<double>(voxel.b - voxel.r));
      }
  ASSERT_GT(kept, 1000);
  EXPECT_GT(maxEmission, 0.01) << "the emission colour must show, or the test proves little";
  EXPECT_LT(maxErr, 1e-5);
}

TEST(LAOReference, PartialResultIsRunningMean) {
  const Volume v = test::makeVolume(test::cube(10), [](const glm::dvec3& p) { return 50.0 * p.x; });
  VolumeProperty vp = test::constantOpacity(0.0);
  vp.scalarOpacity.points = {{0, 0.0}, {450, 0.9}};
  LAOReference lao(v, vp, params(3.0, 0.5));
  ASSERT_TRUE(lao.addDirections(3, exhaustive()));
  const glm::ivec3 x(4, 5, 5);
  const double mean =
      (lao.directionalLight(x, 0).x + lao.directionalLight(x, 1).x + lao.directionalLight(x, 2).x) / 3.0;
  EXPECT_NEAR(lao.result().at(x.x, x.y, x.z).x, mean, 1e-5);
}

TEST(LAOReference, CancelLeavesPreviousResult) {
  const Volume v = test::makeVolume(test::cube(16), [](const glm::dvec3& p) { return 10.0 * p.x; });
  LAOReference lao(v, test::constantOpacity(0.3), params(4.0, 0.5));
  ASSERT_TRUE(lao.addDirections(1, exhaustive()));
  const LightVolume before = lao.result();
  std::atomic<bool> cancel{true};
  LAOComputeOptions o = exhaustive();
  o.cancel = &cancel;
  EXPECT_FALSE(lao.addDirections(2, o));
  EXPECT_EQ(lao.directionsDone(), 1);
  EXPECT_EQ(lao.result().voxels, before.voxels);
}

TEST(LAOReference, ReportsProgressUpToOne) {
  const Volume v = test::makeVolume(test::cube(8), [](const glm::dvec3&) { return 0.0; });
  LAOReference lao(v, test::constantOpacity(0.1), params(2.0, 0.5));
  double last = 0.0;
  bool monotonic = true;
  LAOComputeOptions o = exhaustive();
  o.progress = [&](double f) {
    monotonic = monotonic && f >= last;
    last = f;
  };
  ASSERT_TRUE(lao.computeAll(o));
  EXPECT_TRUE(monotonic);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

// Skipping voxels that no visible cell touches must not change any voxel that is rendered, up to float
// rounding: a run's first voxel moves, and with it the float sum that places each sample (1 ulp).
TEST(LAOReference, SkipEmptyKeepsVisibleVoxels) {
  const Geometry g = test::cube(20);
  const Volume v = test::makeVolume(
      g, [](const glm::dvec3& p) { return glm::length(p - glm::dvec3(9.5)) < 5.0 ? 500.0 : -1000.0; });
  VolumeProperty vp = test::stepOpacity(0.0, 100.0);
  LAOReference full(v, vp, params(4.0, 0.5)), skipping(v, vp, params(4.0, 0.5));
  ASSERT_TRUE(full.computeAll(exhaustive()));
  ASSERT_TRUE(skipping.computeAll({}));
  long skipped = 0;
  for (int k = 1; k < 19; ++k)
    for (int j = 1; j < 19; ++j)
      for (int i = 1; i < 19; ++i) {
        const bool nearSurface = std::abs(glm::length(glm::dvec3(i, j, k) - glm::dvec3(9.5)) - 5.0) < 1.5;
        if (nearSurface) {
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(full.result().at(i, j, k)[c], skipping.result().at(i, j, k)[c], 1e-6f);
        }
        skipped +=
            skipping.result().at(i, j, k) == glm::vec3(1.0f) && full.result().at(i, j, k) != glm::vec3(1.0f);
      }
  EXPECT_GT(skipped, 0); // the far air was really skipped
}

// Rays run in physical space: a ball sampled at 1.2 mm isotropic and at 0.8 x 0.8 x 2.4 mm gives the same
// light at the same physical point (round neighbourhood, not an ellipsoid). The probe points lie on both
// grids.
TEST(LAOReference, AnisotropicSpacingGivesSamePhysicalResult) {
  const glm::dvec3 centre(24.0, 24.0, 24.0);
  // A soft ball (2.5 mm ramps) so that both grids represent the object itself alike.
  auto ball = [&](const glm::dvec3& p) {
    return 400.0 * std::clamp(5.0 - glm::length(p - centre), -2.5, 2.5);
  };
  const Volume iso = test::makeVolume(test::cube(41, glm::dvec3(1.2)), ball);
  Geometry ga;
  ga.dims = {61, 61, 21};
  ga.spacing = {0.8, 0.8, 2.4};
  const Volume aniso = test::makeVolume(ga, ball);
  LAOParameters p = params(8.0, 0.5);
  p.rayFamily = RayFamily::IcosahedronVertices;
  p.subdivision = 2;
  p.stepFactor = 0.25;
  const VolumeProperty vp = test::stepOpacity(-1000.0, 2000.0);
  LAOReference a(iso, vp, p), b(aniso, vp, p);
  // 2.2 mm from the ball's surface along x, y and z: an ellipsoidal neighbourhood would see z differently.
  for (const glm::dvec3 q :
       {centre + glm::dvec3(7.2, 0, 0), centre + glm::dvec3(0, 0, 7.2), centre + glm::dvec3(0, -7.2, 0)}) {
    const glm::ivec3 vi(glm::round(iso.geometry.physicalToIndex(q)));
    const glm::ivec3 va(glm::round(aniso.geometry.physicalToIndex(q)));
    ASSERT_LT(glm::length(iso.geometry.indexToPhysical(glm::dvec3(vi)) - q), 1e-9);
    ASSERT_LT(glm::length(aniso.geometry.indexToPhysical(glm::dvec3(va)) - q), 1e-9);
    const double A = a.incidentLight(vi).x, B = b.incidentLight(va).x;
    EXPECT_LT(A, 0.95); // really occluded
    // Bound: the 2.4 mm grid's trilinear reconstruction of the ramp (measured 0.016 along z); a neighbourhood
    // built in index units would reach 3x further along z and differ by far more.
    EXPECT_NEAR(A, B, 0.025) << "at " << q.x << "," << q.y << "," << q.z;
  }
}

TEST(LAOReference, ClipPlaneCroppedRemovesOcclusion) {
  // Opaque slab z >= 8 mm above a voxel at z = 5; a clip plane keeping z <= 7 removes it in cropped mode.
  const Volume v =
      test::makeVolume(test::cube(16), [](const glm::dvec3& p) { return p.z >= 8.0 ? 1000.0 : 0.0; });
  LAOParameters p = params(6.0, 0.5);
  p.clipPlanes = {{{0, 0, 7.0}, {0, 0, -1}}};
  p.clipMode = ClipMode::Context;
  LAOReference context(v, test::stepOpacity(100.0, 100.0), p);
  p.clipMode = ClipMode::Cropped;
  LAOReference cropped(v, test::stepOpacity(100.0, 100.0), p);
  EXPECT_LT(context.incidentLight({8, 8, 5}).x, 0.9);
  EXPECT_NEAR(cropped.incidentLight({8, 8, 5}).x, 1.0, 1e-6);
}

TEST(LAOReference, RejectsBadParameters) {
  const Volume v = test::makeVolume(test::cube(8), [](const glm::dvec3&) { return 0.0; });
  LAOParameters p = params();
  p.radius = -1.0;
  try {
    LAOReference lao(v, test::constantOpacity(0.1), p);
    FAIL() << "negative radius accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  Volume flat(test::cube(1));
  EXPECT_THROW(LAOReference(flat, test::constantOpacity(0.1), params()), Error);
}

// A removed voxel next to the cut takes the light of its projection onto the cut, so trilinear reads
// across the cut face see continuous light instead of a bright rim of unoccluded (A = 1) voxels.
TEST(LAOReference, RemovedVoxelsNextToTheCutTakeTheCutsLight) {
  const Volume v = test::makeVolume(test::cube(24), [](const glm::dvec3&) { return 500.0; });
  LAOParameters p = params(6.0, 0.5);
  p.clipPlanes = {{{10.5, 0, 0}, {1, 0, 0}}}; // keep x >= 10.5
  LAOReference lao(v, test::constantOpacity(0.2), p);
  ASSERT_TRUE(lao.computeAll());
  const glm::vec3 removed = lao.result().at(10, 12, 12), kept = lao.result().at(11, 12, 12);
  EXPECT_LT(removed.x, 0.9f);                             // not the unoccluded 1 of a skipped voxel
  EXPECT_NEAR(removed.x, kept.x, 0.15);                   // close to its kept neighbour (one voxel apart)
  EXPECT_EQ(lao.result().at(3, 12, 12), glm::vec3(1.0f)); // far from the cut: never read
}

// The row kernel's padded copy: every voxel in place, the padding layer the nearest voxel, the range kept.
// The one set-up every pass reads (LAOSetup.h): M equal steps spanning R - a exactly, each at most
// stepFactor x the finest spacing and M as small as that allows; the two absorption forms from the same
// alpha (halfT = exp(-tau Delta / (2 Delta_0)) up to float rounding, below alpha = 1); one spare entry
// repeating the top HU.
TEST(LAOSetup, StepsSpanTheRayAndBothAbsorptionFormsAgree) {
  const Geometry g = test::cube(8, glm::dvec3(0.7, 0.9, 1.6));
  LAOParameters p = params(7.3, 0.6);
  p.stepFactor = 0.45;
  p.absorption.enabled = true;
  p.absorption.opacity.points = {{-100, 0.0}, {100, 0.5}, {300, 1.0}};
  const LAOSetup s(g, {-200, 400}, test::constantOpacity(0.0), p);
  const double length = p.radius - p.offset, target = p.stepFactor * 0.7;
  EXPECT_NEAR(s.steps * s.step, length, 1e-12);
  EXPECT_LE(s.step, target * (1 + 1e-9));
  EXPECT_GT(length / (s.steps - 1), target) << "M is not the smallest count";
  EXPECT_EQ(s.samplesPerRay(), s.steps + 1);
  EXPECT_FLOAT_EQ(s.lightPerStep(), static_cast<float>(1.0 / s.steps));
  ASSERT_EQ(s.halfT.size(), 602u);
  ASSERT_EQ(s.tau.size(), s.halfT.size());
  ASSERT_EQ(s.emission.size(), s.halfT.size());
  for (std::size_t i = 0; i + 1 < s.tau.size(); ++i) {
    const double alpha = laoOpacity(test::constantOpacity(0.0), p, s.range.lo + static_cast<int>(i));
    EXPECT_FLOAT_EQ(s.tau[i], static_cast<float>(-std::log(std::max(1e-12, 1.0 - alpha)))) << i;
    if (alpha < 0.999) { // tau stops at -ln(1e-12) where alpha = 1, halfT goes to 0
      EXPECT_NEAR(s.halfT[i], std::exp(-s.tau[i] * s.step / (2.0 * s.unit)), 1e-6) << i;
    }
  }
  EXPECT_EQ(s.tau.back(), s.tau[s.tau.size() - 2]);
  EXPECT_EQ(s.halfT.back(), s.halfT[s.halfT.size() - 2]);
  EXPECT_EQ(s.halfT[500], 0.0f) << "opaque HU: no light through half a step";
  EXPECT_FALSE(s.emissive);
  // The reference reads exactly this set-up.
  const Volume v = test::makeVolume(g, [](const glm::dvec3& q) { return 100.0 * q.x - 200.0; });
  const LAOReference lao(v, test::constantOpacity(0.0), p);
  EXPECT_EQ(lao.samplesPerRay(), s.samplesPerRay());
  EXPECT_EQ(lao.step(), s.step);
  EXPECT_EQ(lao.setup().range.lo, scalarRange(v).lo);
  EXPECT_EQ(lao.setup().range.hi, scalarRange(v).hi);
}

TEST(PaddedField, CopiesVoxelsAndReplicatesTheBorder) {
  Geometry g;
  g.dims = {5, 4, 3};
  const Volume v = test::makeVolume(g, [](const glm::dvec3& p) { return p.x + 10 * p.y + 100 * p.z - 50; });
  const PaddedField f(v);
  EXPECT_EQ(f.range().lo, -50);
  EXPECT_EQ(f.range().hi, 4 + 30 + 200 - 50);
  for (int z = -1; z <= g.dims.z; ++z)
    for (int y = -1; y <= g.dims.y; ++y)
      for (int x = -1; x <= g.dims.x; ++x)
        ASSERT_EQ(f.data()[f.index(x, y, z)],
                  v.at(std::clamp(x, 0, 4), std::clamp(y, 0, 3), std::clamp(z, 0, 2)))
            << x << "," << y << "," << z;
  const PaddedField empty(g, {0, 0});
  for (std::size_t i = 0; i < 7 * 6 * 5; ++i) ASSERT_EQ(empty.data()[i], 0);
}

TEST(LAOReference, TakeResultMovesTheLightOut) {
  const Volume v =
      test::makeVolume(test::cube(16), [](const glm::dvec3& p) { return p.x > 8 ? 1000.0 : 0.0; });
  LAOReference lao(v, test::stepOpacity(500, 10), params(4.0, 0.5));
  lao.computeAll();
  const LightVolume copy = lao.result();
  const long version = lao.lightVersion();
  const LightVolume taken = lao.takeResult();
  EXPECT_EQ(taken.voxels, copy.voxels);
  EXPECT_TRUE(taken.geometry.sameGrid(copy.geometry));
  EXPECT_GT(lao.lightVersion(), version); // what a holder of the old light checks
}
