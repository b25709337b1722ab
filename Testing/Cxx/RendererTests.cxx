// CPU renderer: camera model, clipping, shading modes (measured contrasts, not looks).
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/Renderer.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

using namespace lao;

namespace {
// A tissue slab facing the anterior camera (front face y = 16 mm) with a cylindrical pit of radius 4 mm
// and depth 14 mm drilled into it along +y at x = z = 23.5 mm.
Volume pitPhantom() {
  return test::makeVolume(test::cube(48), [](const glm::dvec3& p) {
    const bool slab = p.y >= 16.0 && p.y <= 44.0 && p.x >= 2.0 && p.x <= 45.0 && p.z >= 2.0 && p.z <= 45.0;
    const bool pit = std::hypot(p.x - 23.5, p.z - 23.5) < 4.0 && p.y < 30.0;
    return slab && !pit ? 1000.0 : 0.0;
  });
}
VolumeProperty grey() {
  VolumeProperty vp = test::stepOpacity(200.0, 600.0);
  vp.color.points = {{-4000, {0.9, 0.9, 0.9}}, {4000, {0.9, 0.9, 0.9}}};
  return vp;
}
LAOParameters laoParams() {
  LAOParameters p;
  p.radius = 10.0;
  p.offset = 0.5;
  return p;
}
RenderSettings small(Shading s) {
  RenderSettings r;
  r.width = r.height = 64;
  r.shading = s;
  return r;
}
} // namespace

TEST(Camera, AnteriorViewLooksPosteriorWithSuperiorUp) {
  const Camera c = Camera::fromView(ViewPreset::Anterior, test::cube(10), Projection::Orthographic);
  glm::dvec3 o, d, o2, d2;
  c.ray(0, 0, 10, 10, &o, &d);
  EXPECT_NEAR(d.y, 1.0, 1e-12); // towards posterior (+y in LPS)
  c.ray(9, 9, 10, 10, &o2, &d2);
  EXPECT_GT(o2.x, o.x); // screen right = patient left (+x)
  EXPECT_LT(o2.z, o.z); // screen top = superior
  EXPECT_NEAR(glm::length(o - o2), std::sqrt(2.0) * 2.0 * c.parallelScale * 0.9, 1e-9);
}

TEST(Camera, PerspectiveCentreRayHitsFocalPoint) {
  const Camera c = Camera::fromView(ViewPreset::Left, test::cube(20), Projection::Perspective);
  glm::dvec3 o, d;
  c.ray(50, 50, 101, 101, &o, &d);
  const glm::dvec3 toFocal = glm::normalize(c.focalPoint - o);
  EXPECT_NEAR(glm::dot(toFocal, d), 1.0, 1e-12);
  EXPECT_NEAR(d.x, -1.0, 1e-12); // the left view looks from the patient's left (+x) towards -x
  EXPECT_THROW(parseViewPreset("diagonal"), Error);
}

// LAO darkens the pit bottom relative to the flat front face; unshaded rendering does not.
TEST(Renderer, LAODarkensCavity) {
  const Volume v = pitPhantom();
  const VolumeProperty vp = grey();
  LAOReference lao(v, vp, laoParams());
  ASSERT_TRUE(lao.computeAll());
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Orthographic);
  const RGBImage none = renderVolume(v, vp, laoParams(), nullptr, cam, small(Shading::None));
  const RGBImage shaded = renderVolume(v, vp, laoParams(), &lao.result(), cam, small(Shading::LAO));
  // Pit centre projects to the image centre (32, 32); the flat face is sampled 11 px (14 mm) to the side.
  auto contrast = [](const RGBImage& im) {
    return 1.0 - meanLuminance(im, 31, 31, 33, 33) / meanLuminance(im, 42, 30, 46, 34);
  };
  EXPECT_NEAR(contrast(none), 0.0, 0.02);
  EXPECT_GT(contrast(shaded), 0.3);
  EXPECT_GT(meanLuminance(shaded, 42, 30, 46, 34), 60.0); // the flat face is lit, not black
}

TEST(Renderer, ClipPlaneRemovesHalf) {
  const Volume v = test::makeVolume(test::cube(32), [](const glm::dvec3&) { return 1000.0; });
  LAOParameters p = laoParams();
  p.clipPlanes = {{{15.5, 0, 0}, {1, 0, 0}}}; // keep x >= 15.5 mm: the patient's left half
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Orthographic);
  const RGBImage img = renderVolume(v, grey(), p, nullptr, cam, small(Shading::None));
  EXPECT_LT(meanLuminance(img, 12, 28, 28, 36), 1.0);   // screen left = patient right: removed
  EXPECT_GT(meanLuminance(img, 36, 28, 52, 36), 200.0); // kept half, unshaded 0.9 grey
}

TEST(Renderer, AbsorptionTFChangesLAOButNotOpacity) {
  const Volume v = pitPhantom();
  const VolumeProperty vp = grey();
  LAOParameters p = laoParams();
  p.absorption.enabled = true;
  p.absorption.opacity.points = {{-4000, 0.02}, {4000, 0.02}}; // faint fog occludes inside LAO only
  LAOReference plain(v, vp, laoParams()), fog(v, vp, p);
  ASSERT_TRUE(plain.computeAll());
  ASSERT_TRUE(fog.computeAll());
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Orthographic);
  // Unshaded images (opacity and color only) are identical...
  EXPECT_EQ(renderVolume(v, vp, laoParams(), nullptr, cam, small(Shading::None)).rgb,
            renderVolume(v, vp, p, nullptr, cam, small(Shading::None)).rgb);
  // ...while the LAO-shaded ones differ measurably.
  const RGBImage a = renderVolume(v, vp, laoParams(), &plain.result(), cam, small(Shading::LAO));
  const RGBImage b = renderVolume(v, vp, p, &fog.result(), cam, small(Shading::LAO));
  EXPECT_LT(psnr(a, b), 40.0);
}

TEST(Renderer, EmissionAddsItsColour) {
  const Volume v = test::makeVolume(test::cube(24), [](const glm::dvec3&) { return 1000.0; });
  VolumeProperty vp = grey();
  vp.color.points = {{-4000, {0.2, 0.2, 0.2}}, {4000, {0.2, 0.2, 0.2}}};
  LAOParameters p = laoParams();
  p.emission.enabled = true;
  p.emission.color.points = {{0, {1, 0, 0}}, {2000, {1, 0, 0}}};
  p.emission.strength.points = {{0, 0.5}, {2000, 0.5}};
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Orthographic);
  const RGBImage img = renderVolume(v, vp, p, nullptr, cam, small(Shading::None));
  const std::uint8_t* c = img.pixel(32, 32);
  EXPECT_NEAR(c[0], std::lround(0.7 * 255), 2); // 0.2 + 0.5 emission
  EXPECT_NEAR(c[1], std::lround(0.2 * 255), 2);
}

TEST(Renderer, RejectsMissingLightVolume) {
  const Volume v = test::makeVolume(test::cube(8), [](const glm::dvec3&) { return 0.0; });
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Orthographic);
  EXPECT_THROW(renderVolume(v, grey(), laoParams(), nullptr, cam, small(Shading::LAO)), Error);
  RenderSettings bad = small(Shading::None);
  bad.width = 0;
  EXPECT_THROW(renderVolume(v, grey(), laoParams(), nullptr, cam, bad), Error);
}

// What a camera reset frames: the voxels the TF shows, not the scanned box.
TEST(Renderer, VisibleIndexBoxIsTheShownTissue) {
  const Volume v = test::makeVolume(test::cube(32), [](const glm::dvec3& p) {
    return p.x >= 3 && p.x <= 9 && p.y >= 20 && p.y <= 30 && p.z >= 5 && p.z <= 6 ? 500.0 : -1000.0;
  });
  glm::ivec3 lo, hi;
  ASSERT_TRUE(visibleIndexBox(v, test::stepOpacity(0.0, 100.0), &lo, &hi));
  EXPECT_EQ(lo, glm::ivec3(3, 20, 5));
  EXPECT_EQ(hi, glm::ivec3(9, 30, 6));
  // A TF that shows nothing: no box, the outputs stay.
  EXPECT_FALSE(visibleIndexBox(v, test::stepOpacity(1000.0, 100.0), &lo, &hi));
  EXPECT_EQ(lo, glm::ivec3(3, 20, 5));
  // The framing follows: the box's camera is closer than the volume's.
  const Camera all = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective);
  const Camera box = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective, lo, hi);
  EXPECT_LT(glm::length(box.position - box.focalPoint), 0.5 * glm::length(all.position - all.focalPoint));
  EXPECT_NEAR(box.focalPoint.x, 6.0, 1e-9);
}

// Framing (`lao render --fit tissue`): tissue in one corner of the scanned box fills at least 80% of the
// image along the side that limits the fit (the shorter side for a square box), in both projections and for a
// wide image; the volume's bounding sphere (the old default) leaves it small. Measured: the bounding box of
// the pixels that are not background.
TEST(Renderer, FitTissueFillsTheView) {
  const Volume v = test::makeVolume(test::cube(64), [](const glm::dvec3& p) {
    return p.x >= 4 && p.x <= 22 && p.y >= 40 && p.y <= 58 && p.z >= 6 && p.z <= 20 ? 1000.0 : -1000.0;
  });
  const VolumeProperty vp = test::stepOpacity(0.0, 100.0);
  glm::ivec3 lo, hi;
  ASSERT_TRUE(visibleIndexBox(v, vp, &lo, &hi));
  auto filled = [&](const Camera& cam, int w, int h) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.shading = Shading::None;
    const RGBImage img = renderVolume(v, vp, LAOParameters{}, nullptr, cam, rs);
    int x0 = w, x1 = -1, y0 = h, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (img.pixel(x, y)[0] > 20)
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    // The side that limits the fit: the tissue spans that much of the image there.
    return std::max((x1 - x0 + 1) / static_cast<double>(w), (y1 - y0 + 1) / static_cast<double>(h));
  };
  for (Projection pr : {Projection::Orthographic, Projection::Perspective})
    for (const glm::ivec2 size : {glm::ivec2(64, 64), glm::ivec2(96, 48)}) {
      const Camera cam =
          Camera::fitBox(ViewPreset::Anterior, v.geometry, pr, lo, hi, static_cast<double>(size.x) / size.y);
      const double f = filled(cam, size.x, size.y);
      EXPECT_GE(f, 0.8) << (pr == Projection::Perspective ? "perspective " : "orthographic ") << size.x << "x"
                        << size.y;
      EXPECT_LE(f, 1.0);
    }
  const Camera sphere = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Orthographic);
  EXPECT_LT(filled(sphere, 64, 64), 0.4);
}
