// LAO drawn by VTK's GPU ray caster (Logic/LAOVTK/LAOVolumeRendering) against the project's own CPU renderer
// with the same camera, TF and light, and the LAO effects measured in the VTK image. Needs an X server
// (ctest runs these under xvfb-run); without one each test skips saying so.
#include "LAOCore/Error.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/Phantom.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOVTK/LAOVolumeRendering.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace lao;
namespace fs = std::filesystem;

namespace {
#define REQUIRE_DISPLAY()                                                                                    \
  try {                                                                                                      \
    lao::vtk::requireDisplay();                                                                              \
  } catch (const EnvironmentError& e) {                                                                      \
    GTEST_SKIP() << e.what();                                                                                \
  }

struct Scene {
  std::shared_ptr<const Volume> ct;
  VolumeProperty vp;
  LAOParameters lao;
};

// The light from the pipeline (CPU engine, full resolution), then both renderers on the same camera.
struct Pair {
  RGBImage own, vtk;
};
Pair renderBoth(const Scene& s, const Camera& cam, const RenderSettings& rs) {
  Pipeline p;
  p.setEngine(Engine::CPU);
  p.setVolume(s.ct);
  p.setVolumeProperty(s.vp);
  p.setParameters(s.lao);
  const bool light = rs.shading == Shading::LAO || rs.shading == Shading::LAOPhong;
  if (light) {
    EXPECT_TRUE(p.computeAll().complete());
  }
  Pair out;
  RenderSettings own = rs;
  own.terminationOpacity = 1.0 - 1.0 / 255.0; // VTK's g_opacityThreshold
  out.own = p.render(cam, own);
  lao::vtk::LAOVolume v;
  v.setVolume(*s.ct);
  const LightSnapshot snap = light ? p.light() : LightSnapshot{};
  v.setLight(snap.light.get());
  v.setTransferFunctions(s.vp, s.lao);
  v.setShading(rs);
  v.setClipPlanes(s.lao.clipPlanes);
  lao::vtk::OffscreenView view(rs.width, rs.height, rs.background);
  view.add(v);
  out.vtk = view.render(cam);
  return out;
}

RenderSettings settings(int size, Shading s = Shading::LAO) {
  RenderSettings r;
  r.width = r.height = size;
  r.shading = s;
  return r;
}

Scene headPhantom() {
  Scene s;
  s.ct = std::make_shared<const Volume>(makeHeadPhantom(64));
  const Preset p = findPreset("ct-bone");
  s.vp = p.volumeProperty;
  s.lao = p.lao;
  return s;
}

// A tissue slab facing the anterior camera with a cylindrical pit drilled into it (as RendererTests).
Scene pit() {
  Scene s;
  s.ct = std::make_shared<const Volume>(test::makeVolume(test::cube(48), [](const glm::dvec3& p) {
    const bool slab = p.y >= 16.0 && p.y <= 44.0 && p.x >= 2.0 && p.x <= 45.0 && p.z >= 2.0 && p.z <= 45.0;
    const bool hole = std::hypot(p.x - 23.5, p.z - 23.5) < 4.0 && p.y < 30.0;
    return slab && !hole ? 1000.0 : 0.0;
  }));
  s.vp = test::stepOpacity(200.0, 600.0);
  s.vp.color.points = {{-4000, {0.9, 0.9, 0.9}}, {4000, {0.9, 0.9, 0.9}}};
  s.lao.radius = 10.0;
  return s;
}
} // namespace

// What bounds the agreement: VTK starts each ray at its box entry and steps from there (ours samples a
// global grid t = n * step), samples its TF from >= 1024-entry tables over the HU range (ours: per HU),
// and composites in an 8-bit framebuffer. No jitter on either side.
TEST(VTKRender, MatchesOwnRendererOnHeadPhantom) {
  REQUIRE_DISPLAY();
  const Scene s = headPhantom();
  for (ViewPreset view : {ViewPreset::Anterior, ViewPreset::Left}) {
    const Camera cam = Camera::fromView(view, s.ct->geometry, Projection::Orthographic);
    const Pair p = renderBoth(s, cam, settings(256));
    const double db = psnr(p.own, p.vtk);
    std::printf("head phantom, %s: PSNR %.2f dB\n", toString(view), db);
    EXPECT_GE(db, 30.0) << toString(view);
    EXPECT_GT(meanLuminance(p.vtk, 96, 96, 160, 160), 40.0); // the head is there, lit
  }
}

TEST(VTKRender, MatchesOwnRendererWithClipPlanesAndEmission) {
  REQUIRE_DISPLAY();
  Scene s = headPhantom();
  const Geometry& g = s.ct->geometry;
  const glm::dvec3 centre = g.indexToPhysical(glm::dvec3(g.dims - 1) * 0.5);
  s.lao.clipPlanes = {{centre, {-1, 0, 0.3}}}; // removes the patient's left side, obliquely
  s.lao.emission.enabled = true;               // the skull glows red
  s.lao.emission.color.points = {{300, {1, 0.1, 0}}, {2000, {1, 0.1, 0}}};
  s.lao.emission.strength.points = {{300, 0}, {700, 0.6}, {2000, 0.6}};
  for (ClipMode mode : {ClipMode::Cropped, ClipMode::Context}) {
    s.lao.clipMode = mode;
    const Camera cam = Camera::fromView(ViewPreset::Left, g, Projection::Perspective);
    const Pair p = renderBoth(s, cam, settings(256));
    const double db = psnr(p.own, p.vtk);
    std::printf("head phantom, clipped (%s), emission: PSNR %.2f dB\n", toString(mode), db);
    EXPECT_GE(db, 30.0) << toString(mode);
  }
}

TEST(VTKRender, MatchesOwnRendererOnHeadCT) {
  REQUIRE_DISPLAY();
  const std::string dir = std::string(LAO_SHARED_DATA) + "/ct/slicer_ctheadaxial_64";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " is absent (the shared CT data)";
  Scene s;
  s.ct = std::make_shared<const Volume>(readVolume(dir).volume);
  const Preset p = findPreset("ct-bone");
  s.vp = p.volumeProperty;
  s.lao = p.lao;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, s.ct->geometry, Projection::Orthographic);
  const Pair r = renderBoth(s, cam, settings(256));
  const double db = psnr(r.own, r.vtk);
  std::printf("head CT 64^3, anterior: PSNR %.2f dB\n", db);
  EXPECT_GE(db, 30.0);
}

// LAO darkens the pit's bottom against the flat front face in VTK's image; unshaded it does not.
TEST(VTKRender, LAODarkensCavity) {
  REQUIRE_DISPLAY();
  const Scene s = pit();
  const Camera cam = Camera::fromView(ViewPreset::Anterior, s.ct->geometry, Projection::Orthographic);
  auto contrast = [](const RGBImage& im) {
    return 1.0 - meanLuminance(im, 31, 31, 33, 33) / meanLuminance(im, 42, 30, 46, 34);
  };
  const double lao = contrast(renderBoth(s, cam, settings(64)).vtk);
  const double none = contrast(renderBoth(s, cam, settings(64, Shading::None)).vtk);
  std::printf("pit contrast in the VTK image: LAO %.3f, unshaded %.3f\n", lao, none);
  EXPECT_GT(lao, 0.3);
  EXPECT_LT(std::abs(none), 0.05);
}

TEST(VTKRender, EmissionBrightensTheEmittingTissue) {
  REQUIRE_DISPLAY();
  Scene s = headPhantom();
  const Camera cam = Camera::fromView(ViewPreset::Anterior, s.ct->geometry, Projection::Orthographic);
  const RGBImage plain = renderBoth(s, cam, settings(128)).vtk;
  s.lao.emission.enabled = true;
  s.lao.emission.color.points = {{300, {1, 0.2, 0.1}}, {2000, {1, 0.2, 0.1}}};
  s.lao.emission.strength.points = {{300, 0}, {700, 0.8}, {2000, 0.8}};
  const RGBImage glow = renderBoth(s, cam, settings(128)).vtk;
  long brighter = 0, darker = 0;
  for (std::size_t i = 0; i < plain.rgb.size(); i += 3) {
    brighter += glow.rgb[i] > plain.rgb[i] + 20;
    darker += glow.rgb[i] + 2 < plain.rgb[i];
  }
  std::printf("emission: %ld pixels brighter in red, %ld darker\n", brighter, darker);
  EXPECT_GT(brighter, 1000); // the skull (about 40% of the 128^2 image) glows
  EXPECT_EQ(darker, 0);
}

// The absorption TF acts inside the LAO pass only: the unshaded VTK images are identical, the LAO ones
// differ.
TEST(VTKRender, AbsorptionChangesLAOButNotOpacity) {
  REQUIRE_DISPLAY();
  Scene s = pit(), fog = pit();
  fog.lao.absorption.enabled = true;
  fog.lao.absorption.opacity.points = {{-4000, 0.02}, {4000, 0.02}};
  const Camera cam = Camera::fromView(ViewPreset::Anterior, s.ct->geometry, Projection::Orthographic);
  EXPECT_EQ(renderBoth(s, cam, settings(64, Shading::None)).vtk.rgb,
            renderBoth(fog, cam, settings(64, Shading::None)).vtk.rgb);
  EXPECT_LT(psnr(renderBoth(s, cam, settings(64)).vtk, renderBoth(fog, cam, settings(64)).vtk), 40.0);
}

// Every shading mode of the own renderer through VTK's ray caster (the gradient of phong and lao+phong by
// central differences in the replacement), the same camera.
TEST(VTKRender, MatchesOwnRendererInEveryShadingMode) {
  REQUIRE_DISPLAY();
  const Scene s = headPhantom();
  const Camera cam = Camera::fromView(ViewPreset::Left, s.ct->geometry, Projection::Orthographic);
  for (Shading mode : {Shading::LAO, Shading::LAOPhong, Shading::Phong, Shading::None}) {
    const Pair p = renderBoth(s, cam, settings(256, mode));
    const double db = psnr(p.own, p.vtk);
    std::printf("head phantom, left, %s: PSNR %.2f dB\n", toString(mode), db);
    EXPECT_GE(db, 30.0) << toString(mode);
  }
}
