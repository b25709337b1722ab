// Slice stripes: LAO on anisotropic CT must not show the slice period on surfaces (docs/METHOD.md,
// "Light reconstruction").
#include "LAOCore/Camera.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/Sampling.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

using namespace lao;

namespace {
constexpr double kRadius = 18.0, kSide = 48.0;

// A ball of radius 18 mm centred at (24, 24, 24) + shift: HU rises linearly with depth, 1000 HU per `ramp`
// mm, clamped to [-1000, 1000]. The grid does not move with the ball.
Volume ball(glm::dvec3 spacing, glm::dvec3 shift, double ramp = 1.5) {
  Geometry g;
  g.spacing = spacing;
  g.dims = glm::ivec3(glm::round(glm::dvec3(kSide) / spacing)) + 1;
  return test::makeVolume(g, [&](const glm::dvec3& p) {
    const double d = kRadius - glm::length(p - glm::dvec3(kSide / 2) - shift);
    return std::clamp(1000.0 * d / ramp, -1000.0, 1000.0);
  });
}

struct Look {
  bool quadratic = true; // RenderSettings::quadraticLight
  int subdivision = 0;   // sliceSubdivision(): 0 auto, 1 off
};

RGBImage renderBall(const Volume& input, ViewPreset view, Look look) {
  const Volume ct = subdivideSlices(input, sliceSubdivision(input.geometry, look.subdivision));
  const VolumeProperty vp = test::stepOpacity(0.0, 300.0);
  LAOParameters p;
  p.opacityUnitDistance = 1.0;
  LAOReference lao(ct, vp, p);
  EXPECT_TRUE(lao.computeAll());
  RenderSettings rs;
  rs.width = rs.height = 200;
  rs.shading = Shading::LAO;
  rs.stepFactor = 0.25;
  rs.quadraticLight = look.quadratic;
  rs.exposure = 1.0; // white tissue: A above 1/2 would clip at the default 2
  const Camera cam = Camera::fromView(view, ct.geometry, Projection::Orthographic);
  return renderVolume(ct, vp, p, &lao.result(), cam, rs);
}

// How much the image of the ball depends on where its surface falls between the grid planes across the
// view: the ball moves by half the grid spacing along the view axis, which leaves an exact orthographic image
// unchanged. RMS luminance difference (8-bit units) over the inner 80% of the disk (its rim is silhouette).
double phaseSensitivity(glm::dvec3 spacing, ViewPreset view, int axis, Look look, double ramp = 1.5) {
  glm::dvec3 shift(0.0);
  shift[axis] = 0.5 * spacing[axis];
  const RGBImage a = renderBall(ball(spacing, glm::dvec3(0.0), ramp), view, look),
                 b = renderBall(ball(spacing, shift, ramp), view, look);
  double sq = 0.0;
  int n = 0;
  const double c = 0.5 * (a.width - 1), r = 0.8 * kRadius / kSide * a.width;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (std::hypot(x - c, y - c) > r) continue;
      auto lum = [&](const RGBImage& im) {
        const std::uint8_t* p = im.pixel(x, y);
        return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      };
      sq += (lum(a) - lum(b)) * (lum(a) - lum(b));
      ++n;
    }
  return std::sqrt(sq / n);
}
} // namespace

// The test: the same physical ball sampled at 1x1x1 and at 1x1x3 mm, seen from above and moved by
// half a slice. Its edge ramps over 9 mm (1000 HU per 4.5 mm): what a CT with 3 mm slices can hold (its
// slice profile blurs an edge about that much); a sharper edge aliases in the samples themselves, which no
// reconstruction undoes (the 1.5 mm ramp below stays at 4.6 with the light on 1 mm slices).
TEST(Stripes, ThickSlicesStripeAtMostTwiceAsMuchAsThinOnes) {
  const Look before{false, 1}, now{};
  const double isoBefore = phaseSensitivity({1, 1, 1}, ViewPreset::Superior, 2, before, 4.5),
               thickBefore = phaseSensitivity({1, 1, 3}, ViewPreset::Superior, 2, before, 4.5),
               iso = phaseSensitivity({1, 1, 1}, ViewPreset::Superior, 2, now, 4.5),
               thick = phaseSensitivity({1, 1, 3}, ViewPreset::Superior, 2, now, 4.5);
  std::printf(
      "slice-phase sensitivity, 1x1x3 against 1x1x1: trilinear read, no subdivision %.2f / %.2f = %.2fx; "
      "now %.2f / %.2f = %.2fx\n",
      thickBefore, isoBefore, thickBefore / isoBefore, thick, iso, thick / iso);
  EXPECT_GT(thickBefore, 2.0 * isoBefore); // the measure sees the stripes the issue reports
  EXPECT_LE(thick, 2.0 * iso);
}

// The light read alone, without subdivision, on the sharp-edged ball: the slice period and the rings.
TEST(Stripes, QuadraticLightCutsTheSlicePeriodOnThickSlices) {
  const double linear = phaseSensitivity({1, 1, 3}, ViewPreset::Superior, 2, {false, 1}),
               quadratic = phaseSensitivity({1, 1, 3}, ViewPreset::Superior, 2, {true, 1}),
               subdivided = phaseSensitivity({1, 1, 3}, ViewPreset::Superior, 2, {true, 0});
  std::printf(
      "slice phase at 1x1x3, 1.5 mm edge: linear read %.2f, quadratic %.2f, quadratic + subdivision %.2f\n",
      linear, quadratic, subdivided);
  EXPECT_LT(quadratic, 0.4 * linear);
  EXPECT_LT(subdivided, quadratic);
}

TEST(Stripes, QuadraticLightCutsRingsOnIsotropicData) {
  const double linear = phaseSensitivity({1, 1, 1}, ViewPreset::Left, 0, {false, 1}),
               quadratic = phaseSensitivity({1, 1, 1}, ViewPreset::Left, 0, {true, 1});
  std::printf("in-plane phase sensitivity at 1x1x1: linear light %.2f, quadratic %.2f\n", linear, quadratic);
  EXPECT_LT(quadratic, 0.4 * linear);
}

TEST(SliceSubdivision, KeepsTheTrilinearFieldAndThePhysicalExtent) {
  Geometry g;
  g.dims = {6, 5, 4};
  g.spacing = {0.8, 0.8, 2.5};
  g.origin = {-3, 7, 11};
  g.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  const Volume v =
      test::makeVolume(g, [](const glm::dvec3& p) { return 37.0 * p.x - 11.0 * p.z * p.z + 500; });
  EXPECT_EQ(sliceSubdivision(g, 0), 3); // 2.5 / 0.8 = 3.1
  EXPECT_EQ(sliceSubdivision(g, 1), 1);
  g.spacing.z = 1.1;
  EXPECT_EQ(sliceSubdivision(g, 0), 1); // below 1.5x: left as it is
  g.spacing.z = 9.0;
  EXPECT_EQ(sliceSubdivision(g, 0), 4); // at most 4
  EXPECT_THROW(sliceSubdivision(g, 5), Error);
  const Volume s = subdivideSlices(v, 3);
  ASSERT_EQ(s.dims(), glm::ivec3(6, 5, 10));
  EXPECT_DOUBLE_EQ(s.geometry.spacing.z, 2.5 / 3);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        const glm::dvec3 p = s.geometry.indexToPhysical(glm::dvec3(i, j, k));
        const glm::vec3 q(v.geometry.physicalToIndex(p)); // the same point on the input grid
        EXPECT_NEAR(s.at(i, j, k), (trilinear<std::int16_t, float>(v, q)), 0.5f) << i << "," << j << "," << k;
      }
  EXPECT_EQ(s.geometry.indexToPhysical(glm::dvec3(0, 0, 9)), v.geometry.indexToPhysical(glm::dvec3(0, 0, 3)));
}

namespace {
// The largest periodic component (amplitude of a DFT bin other than the mean's) of the luminance down the
// middle image row across a flat slab face tilted by atan(0.25) about y, relative to the row's mean. The
// face crosses the z planes every 4 mm in x, so a light read that depends on that phase shows a 4 mm
// period. Seen from above with the given ray set.
double slabPeak(RayFamily family, int level, bool quadratic) {
  Geometry g;
  g.spacing = glm::dvec3(1.0);
  g.dims = glm::ivec3(49);
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.25, 0.0, 1.0)), c(24.0);
  const Volume ct = test::makeVolume(g, [&](const glm::dvec3& p) {
    return std::clamp(1000.0 * -glm::dot(p - c, n) / 1.5, -1000.0, 1000.0);
  });
  const VolumeProperty vp = test::stepOpacity(0.0, 300.0);
  LAOParameters p;
  p.opacityUnitDistance = 1.0;
  p.rayFamily = family;
  p.subdivision = level;
  LAOReference lao(ct, vp, p);
  EXPECT_TRUE(lao.computeAll());
  RenderSettings rs;
  rs.width = rs.height = 200;
  rs.stepFactor = 0.25;
  rs.quadraticLight = quadratic;
  rs.exposure = 1.0;
  const RGBImage img = renderVolume(ct, vp, p, &lao.result(),
                                    Camera::fromView(ViewPreset::Superior, g, Projection::Orthographic), rs);
  // The middle 70% of the face's width in the image: away from the volume's sides, where rays leave it.
  const std::uint8_t* mid = img.pixel(0, img.height / 2);
  int x0 = 0, x1 = img.width - 1;
  while (x0 < x1 && mid[3 * x0 + 1] == 0) ++x0;
  while (x1 > x0 && mid[3 * x1 + 1] == 0) --x1;
  const int margin = (x1 - x0) * 15 / 100;
  std::vector<double> row;
  for (int x = x0 + margin; x <= x1 - margin; ++x) {
    const std::uint8_t* px = img.pixel(x, img.height / 2);
    row.push_back(0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]);
  }
  const double N = static_cast<double>(row.size());
  double mean = 0.0, peak = 0.0;
  for (double v : row) mean += v / N;
  for (int f = 2; f <= static_cast<int>(N) / 2; ++f) { // f = 1: the slow trend across the face
    std::complex<double> sum(0.0);
    for (std::size_t i = 0; i < row.size(); ++i)
      sum += (row[i] - mean) * std::polar(1.0, -2.0 * M_PI * f * static_cast<double>(i) / N);
    peak = std::max(peak, 2.0 * std::abs(sum) / N);
  }
  return peak / mean;
}
} // namespace

// Measured: 18 rays (octahedron level 1) 6.8% linear, 1.1% quadratic; the default 20 rays 13.5% and 4.4%.
TEST(Stripes, TiltedSlabFaceShowsNoPeriodicPattern) {
  for (auto [family, level] :
       {std::pair{RayFamily::OctahedronVertices, 1}, {RayFamily::IcosahedronFaces, 0}}) {
    const double linear = slabPeak(family, level, false), quadratic = slabPeak(family, level, true);
    std::printf("%s:%d  largest periodic component: linear light %.4f, quadratic %.4f of the mean\n",
                toString(family), level, linear, quadratic);
    EXPECT_LT(quadratic, 0.06) << toString(family);
    EXPECT_LT(quadratic, 0.4 * linear) << toString(family);
  }
}

// The jitter and the quadratic read are functions of the pixel and the grid: two LAO passes and two renders
// of the same state are bit-identical (the threads split the work differently each time), and the jitter
// does move the samples (the image differs without it).
TEST(Stripes, RendersAndLAOPassesAreDeterministic) {
  const Volume ct = ball({1, 1, 2}, glm::dvec3(0.3, -0.2, 0.1));
  const VolumeProperty vp = test::stepOpacity(0.0, 300.0);
  LAOParameters p;
  LAOReference a(ct, vp, p), b(ct, vp, p);
  ASSERT_TRUE(a.computeAll());
  ASSERT_TRUE(b.computeAll());
  EXPECT_TRUE(a.result().voxels == b.result().voxels);
  RenderSettings rs;
  rs.width = rs.height = 64;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, ct.geometry, Projection::Perspective);
  const RGBImage first = renderVolume(ct, vp, p, &a.result(), cam, rs),
                 second = renderVolume(ct, vp, p, &b.result(), cam, rs);
  EXPECT_EQ(first.rgb, second.rgb);
  rs.jitter = false;
  EXPECT_NE(renderVolume(ct, vp, p, &a.result(), cam, rs).rgb, first.rgb);
}

// The image metric the VTK and 3D Slicer views are held to (periodicComponent): a stripe of known amplitude
// reads as that amplitude over the mean, along the stripe's direction only; a flat image reads 0.
TEST(Stripes, PeriodicComponentMeasuresAKnownStripe) {
  RGBImage img(64, 48);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto v = static_cast<std::uint8_t>(std::lround(100.0 + 20.0 * std::cos(2.0 * M_PI * 8 * x / 64)));
      std::uint8_t* p = img.pixel(x, y);
      p[0] = p[1] = p[2] = v;
    }
  EXPECT_NEAR(periodicComponent(img, 0, 0, 64, 48, false), 0.2, 0.01); // rows see 8 cycles of +-20 on 100
  EXPECT_NEAR(periodicComponent(img, 0, 0, 64, 48, true), 0.0, 1e-9);  // columns are constant
  EXPECT_NEAR(periodicComponent(img, 0, 0, 64, 48, false, 9), 0.0, 0.01) << "8 cycles are below minCycles 9";
  RGBImage dark(16, 16); // below minMean: no line counts
  EXPECT_EQ(periodicComponent(dark, 0, 0, 16, 16, false), 0.0);
  EXPECT_NEAR(meanHue(img, 0, 0, 64, 48), 0.0, 1e-9); // grey
  std::uint8_t* p = dark.pixel(0, 0);
  p[0] = 200, p[1] = 100, p[2] = 0; // orange: 30 degrees
  EXPECT_NEAR(meanHue(dark, 0, 0, 1, 1), 30.0, 1e-9);
}
