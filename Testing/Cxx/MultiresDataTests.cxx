// Packed multiresolution LAO and rendering against the full-resolution reference on the real pancreas CT
// (bone preset), on its 32 central slices to keep the run short. Tolerances (measured values in
// BENCHMARKS.md): at full LOD (empty blocks too) the packed path is the reference (|dA| <= 2e-3, PSNR >= 45
// dB); at a 10% budget mean |dA| <= 0.02 over the voxels the reference computes and the render keeps PSNR >=
// 33 dB; with the light LOD (contrast 0.7) fewer than 90% of the points are traced, mean |dA| <= 0.01 and the
// render keeps PSNR >= 40 dB (measured 85%, 0.0057, 49.2 dB).
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/PackedLAO.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace lao;

namespace {
const std::string kPancreas = (fs::path(LAO_SHARED_DATA) / "ct" / "pancreas_ct_cb_001").string();

struct Fixture {
  Volume ct;
  Preset preset;
  std::unique_ptr<LAOReference> ref;
  RGBImage refImage;
  Camera cam;
  RenderSettings rs;
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    const Volume full = readVolume(kPancreas).volume;
    Geometry g = full.geometry;
    const int k0 = (g.dims.z - 32) / 2;
    g.dims.z = 32;
    g.origin = full.geometry.indexToPhysical(glm::dvec3(0, 0, k0));
    x.ct = Volume(g);
    const std::size_t plane = static_cast<std::size_t>(g.dims.x) * g.dims.y;
    std::copy_n(full.voxels.begin() + k0 * plane, 32 * plane, x.ct.voxels.begin());
    x.preset = findPreset("ct-bone");
    x.ref = std::make_unique<LAOReference>(x.ct, x.preset.volumeProperty, x.preset.lao);
    x.ref->computeAll();
    x.rs.width = x.rs.height = 256;
    x.cam = Camera::fromView(ViewPreset::Anterior, g, Projection::Orthographic);
    x.refImage = renderVolume(x.ct, x.preset.volumeProperty, x.preset.lao, &x.ref->result(), x.cam, x.rs);
    return x;
  }();
  return f;
}

struct Comparison {
  double mean = 0.0, max = 0.0, psnr = 0.0, reduction = 0.0;
  std::size_t traced = 0; // points the LAO pass traced
};

Comparison compare(double budgetFraction, int emptyLevel = multires::kCoarsestNonEmpty,
                   LightLOD lightLOD = {}) {
  Fixture& f = fixture();
  const BlockPyramid py(f.ct);
  LODSettings st;
  st.emptyLevel = emptyLevel;
  st.budgetBytes = static_cast<std::size_t>(
      budgetFraction * selectLOD(py, f.preset.volumeProperty, f.preset.lao, {}).fullBytes);
  const LODSelection sel = selectLOD(py, f.preset.volumeProperty, f.preset.lao, st);
  const PackedVolume pv(py, sel.level);
  PackedLAO lao(pv, f.preset.volumeProperty, f.preset.lao, PackedLAOMethod::Fast, lightLOD);
  lao.computeAll();
  const LightVolume light = lao.toLightVolume();
  Comparison c;
  long n = 0;
  for (std::size_t i = 0; i < light.voxels.size(); ++i)
    if (f.ref->result().voxels[i] != glm::vec3(1.0f)) {
      const double d = glm::length(light.voxels[i] - f.ref->result().voxels[i]) / std::sqrt(3.0);
      c.mean += d;
      c.max = std::max(c.max, d);
      ++n;
    }
  c.mean /= std::max(1L, n);
  c.psnr = psnr(f.refImage, renderPacked(pv, f.preset.volumeProperty, f.preset.lao, &lao, f.cam, f.rs));
  c.reduction = sel.reduction;
  c.traced = lao.texelCount();
  return c;
}
} // namespace

#define REQUIRE_DATA()                                                                                       \
  if (!fs::is_directory(kPancreas))                                                                          \
  GTEST_SKIP() << "pancreas CT not found at '" << kPancreas                                                  \
               << "' (set the CMake cache variable LAO_SHARED_DATA)"

TEST(MultiresData, FullLODPackedEqualsReference) {
  REQUIRE_DATA();
  const Comparison c = compare(1.0, 0); // every block, empty ones too, at 16^3
  EXPECT_LE(c.max, 2e-3);
  EXPECT_GE(c.psnr, 45.0);
}

TEST(MultiresData, TenPercentBudgetStaysClose) {
  REQUIRE_DATA();
  const Comparison c = compare(0.1);
  std::printf("10%% budget: reduction %.2fx, mean |dA| %.4f, max |dA| %.3f, PSNR %.2f dB\n", c.reduction,
              c.mean, c.max, c.psnr);
  EXPECT_GE(c.reduction, 9.0);
  EXPECT_LE(c.mean, 0.02);
  EXPECT_GE(c.psnr, 33.0);
}

TEST(MultiresData, LightLODTracesFewerPointsAndStaysClose) {
  REQUIRE_DATA();
  const Comparison plain = compare(1.0), lod = compare(1.0, multires::kCoarsestNonEmpty, LightLOD{0.7});
  std::printf("light LOD 0.7: %zu points traced (without: %zu), mean |dA| %.4f, max |dA| %.3f, PSNR %.2f dB "
              "(without: %.2f dB)\n",
              lod.traced, plain.traced, lod.mean, lod.max, lod.psnr, plain.psnr);
  EXPECT_LT(static_cast<double>(lod.traced), 0.9 * static_cast<double>(plain.traced));
  EXPECT_LE(lod.mean, 0.01);
  EXPECT_GE(lod.psnr, 40.0);
}
