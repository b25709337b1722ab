// Golden image: the head phantom with the ct-bone preset, clipped, LAO-shaded, against a stored baseline.
// Metric: PSNR >= 40 dB (8-bit RGB). Regenerate after an intended change with LAO_UPDATE_BASELINES=1 and
// look at the new image before committing it.
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/Phantom.h"
#include "LAOCore/Renderer.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace lao;

namespace {
RGBImage renderPhantom(Shading shading, ClipMode mode = ClipMode::Cropped) {
  const Volume ct = makeHeadPhantom(48);
  Preset p = findPreset("ct-bone");
  p.lao.clipPlanes = {{{0, 0, 0}, {-1, 0, 0}}}; // keep the patient's right half: the cut face looks left
  p.lao.clipMode = mode;
  LAOReference lao(ct, p.volumeProperty, p.lao);
  if (!lao.computeAll()) throw Error("LAO cancelled");
  RenderSettings rs;
  rs.width = rs.height = 96;
  rs.shading = shading;
  const Camera cam = Camera::fromView(ViewPreset::Left, ct.geometry, Projection::Orthographic);
  return renderVolume(ct, p.volumeProperty, p.lao, &lao.result(), cam, rs);
}
} // namespace

TEST(RenderGolden, HeadPhantomMatchesBaseline) {
  const std::string baseline = std::string(LAO_BASELINE_DIR) + "/head-phantom-lao.png";
  const RGBImage img = renderPhantom(Shading::LAO);
  if (std::getenv("LAO_UPDATE_BASELINES")) {
    writePng(img, baseline);
    GTEST_SKIP() << "baseline written to " << baseline;
  }
  ASSERT_TRUE(std::filesystem::exists(baseline)) << baseline;
  const double db = psnr(img, readPng(baseline));
  EXPECT_GE(db, 40.0) << "rendered image differs from " << baseline;
}

// A tissue slab cut in half: in cropped mode the removed half casts no ambient shadow on the cut face, so the
// face is brighter than in context mode, where the removed tissue still occludes it.
TEST(RenderGolden, CroppedModeLightsTheCutFace) {
  const Volume ct = makeHeadPhantom(48);
  Geometry g = ct.geometry;
  Volume slab(g);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        slab.at(i, j, k) = (j > 12 && j < 36 && k > 6 && k < 42) ? 1200 : -1000;
  Preset p = findPreset("ct-bone");
  p.lao.clipPlanes = {{g.indexToPhysical(glm::dvec3(24, 0, 0)), {-1, 0, 0}}}; // the cut face looks left (+x)
  RenderSettings rs;
  rs.width = rs.height = 96;
  rs.shading = Shading::LAO;
  const Camera cam = Camera::fromView(ViewPreset::Left, g, Projection::Orthographic);
  double lum[2];
  for (int m = 0; m < 2; ++m) {
    p.lao.clipMode = m == 0 ? ClipMode::Cropped : ClipMode::Context;
    LAOReference lao(slab, p.volumeProperty, p.lao);
    ASSERT_TRUE(lao.computeAll());
    lum[m] =
        meanLuminance(renderVolume(slab, p.volumeProperty, p.lao, &lao.result(), cam, rs), 36, 36, 60, 60);
  }
  EXPECT_GT(lum[0], 1.3 * lum[1]) << "cropped " << lum[0] << " vs context " << lum[1];
}
