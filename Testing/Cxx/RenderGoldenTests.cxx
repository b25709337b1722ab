// Golden image: the head phantom with the ct-bone preset, clipped, LAO-shaded, against a stored baseline.
// Metric: PSNR >= 40 dB (8-bit RGB). Regenerate after an intended change with LAO_UPDATE_BASELINES=1 and
// look at the new image before committing it.
#include "ImageMetrics.h"
#include "LAOReference.h"
#include "Phantom.h"
#include "Presets.h"
#include "Renderer.h"
#include "VolumeIO.h"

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

// In cropped mode the removed half no longer occludes what the cut exposes, so the image is brighter than
// in context mode, where the removed tissue still casts its ambient shadow.
TEST(RenderGolden, CroppedModeLightsTheCutFace) {
  const RGBImage cropped = renderPhantom(Shading::LAO, ClipMode::Cropped);
  const RGBImage context = renderPhantom(Shading::LAO, ClipMode::Context);
  const double lc = meanLuminance(cropped, 0, 0, 96, 96), lx = meanLuminance(context, 0, 0, 96, 96);
  EXPECT_GT(lc, 1.05 * lx) << "cropped " << lc << " vs context " << lx;
}
