// Adaptive sampling and LAO / rendering on the packed layout (docs/METHOD.md, "Adaptive sampling",
// "Packed LAO").
#include "LAOCore/AdaptiveSampling.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/PackedLAO.h"
#include "LAOCore/Sampling.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace lao;
using namespace lao::multires;

namespace {
Volume blobs() {
  return test::makeVolume(test::cube(40), [](const glm::dvec3& p) {
    const double a = glm::length(p - glm::dvec3(14, 18, 20)), b = glm::length(p - glm::dvec3(27, 22, 17));
    return 1000.0 * std::clamp(std::max(7.0 - a, 5.0 - b), -1.0, 1.0);
  });
}
LAOParameters params(double R = 6.0) {
  LAOParameters p;
  p.radius = R;
  p.offset = 0.5;
  p.opacityUnitDistance = 1.0;
  return p;
}
int blockOf(const PackedVolume& pv, const glm::vec3& p) {
  const glm::ivec3 b =
      glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / 16.0f)), glm::ivec3(0), pv.pyramid().blockCounts() - 1);
  return pv.pyramid().blockIndex(b);
}
} // namespace

// Random rays through blocks of random levels: samples on the base grid, extents summing to R - a (so the
// l_i sum to 1), strides no longer than the level allows, and every block entered at its first grid point.
TEST(AdaptiveSampling, ExtentsSumToRayLengthAndBlocksAreEnteredOnTheGrid) {
  const Volume v = blobs();
  const BlockPyramid py(v);
  std::mt19937 rng(5);
  std::vector<std::uint8_t> levels(py.blockCount());
  for (auto& l : levels) l = static_cast<std::uint8_t>(rng() % 3);
  const PackedVolume pv(py, levels);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<AdaptiveSample> s;
  const float a = 0.5f, R = 20.0f, delta = 0.5f;
  const int steps = 39; // (R - a) / delta
  for (int n = 0; n < 300; ++n) {
    const glm::vec3 o(20 + 10 * u(rng), 20 + 10 * u(rng), 20 + 10 * u(rng));
    const glm::vec3 dir = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    adaptiveSamples(pv, o, dir, a, delta, steps, &s);
    double extent = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      extent += s[i].before + s[i].after;
      const double m = (s[i].t - a) / delta;
      ASSERT_NEAR(m, std::round(m), 1e-3) << "sample off the base grid";
      if (i == 0) continue;
      const glm::vec3 p = o + s[i].t * dir, q = o + s[i - 1].t * dir;
      const int L = pv.levelAt(q);
      EXPECT_LE(s[i].t - s[i - 1].t, (1 << L) * delta + 1e-4); // stride follows the level
      if (blockOf(pv, p) != blockOf(pv, q)) { // the grid point before this one lies outside its block
        EXPECT_NE(blockOf(pv, o + (s[i].t - delta) * dir), blockOf(pv, p));
      }
    }
    EXPECT_NEAR(extent, R - a, 1e-3);
    EXPECT_FLOAT_EQ(s.back().t, R);
  }
}

// Fig. 3's failure case: a one-voxel opaque slab at the first plane of a fine block, after a coarse block.
// Steps of the coarse block (4 base steps) would jump over it; entering the block on the grid samples it.
// Without the slab the ray towards it sees nothing (A_k = 1); with it, A_k is the light gathered before the
// slab, at most (16 - 8 - a) / (R - a) = 0.65 (less, as the coarse neighbour's ramp starts it earlier).
TEST(AdaptiveSampling, ThinSlabAfterCoarseBlockIsNotSkipped) {
  Geometry g;
  g.dims = {48, 16, 16};
  const Volume v =
      test::makeVolume(g, [](const glm::dvec3& p) { return std::abs(p.x - 16.0) < 0.6 ? 1000.0 : 0.0; });
  const BlockPyramid py(v);
  const PackedVolume pv(py, {2, 0, 2}); // coarse, fine (holds the slab), coarse
  LAOParameters p = params(12.0);
  p.rayFamily = RayFamily::OctahedronVertices;
  p.subdivision = 0; // direction 0 is +x
  const PackedLAO lao(pv, test::stepOpacity(100.0, 100.0), p);
  const double A = lao.directionalLight({8, 8, 8}, 0).x;
  EXPECT_LT(A, (16.0 - 8.0 - p.offset) / (p.radius - p.offset));
  EXPECT_GT(A, 0.3);
  std::vector<AdaptiveSample> s;
  adaptiveSamples(pv, {8, 8, 8}, {1, 0, 0}, 0.5f, 0.5f, 23, &s); // t from a = 0.5 to R = 12
  bool hit = false;
  for (const AdaptiveSample& x : s) hit = hit || (8 + x.t >= 15.5f && 8 + x.t <= 16.5f);
  EXPECT_TRUE(hit) << "no sample inside the slab";
}

// The packed passes read the same set-up as the reference (LAOSetup): on the pyramid's grid and HU range
// (which equals the volume's), the same M, Delta, tables and clip planes; and adaptive sampling over M
// base steps ends exactly at R.
TEST(PackedLAO, SetupIsTheReferences) {
  const Volume v = blobs();
  const BlockPyramid py(v);
  const PackedVolume pv(py, std::vector<std::uint8_t>(py.blockCount(), 1));
  LAOParameters p = params(7.0);
  p.clipPlanes = {{{20, 0, 0}, {1, 0.2, 0}}};
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const PackedLAO packed(pv, vp, p);
  const LAOReference ref(v, vp, p);
  const LAOSetup &a = packed.setup(), &b = ref.setup();
  EXPECT_EQ(a.range.lo, b.range.lo);
  EXPECT_EQ(a.range.hi, b.range.hi);
  EXPECT_EQ(scalarRange(py).lo, scalarRange(v).lo);
  EXPECT_EQ(scalarRange(py).hi, scalarRange(v).hi);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.unit, b.unit);
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.halfT, b.halfT);
  EXPECT_EQ(a.dirs, b.dirs);
  EXPECT_EQ(a.clipIndex, b.clipIndex);
  std::vector<AdaptiveSample> s;
  adaptiveSamples(pv, {20, 20, 20}, {0.6f, 0.0f, 0.8f}, static_cast<float>(a.offset),
                  static_cast<float>(a.step), a.steps, &s);
  EXPECT_FLOAT_EQ(s.back().t, static_cast<float>(p.radius));
}

// With every block at level 0 the packed path is the reference: same field, same uniform steps.
TEST(PackedLAO, FullLODMatchesReference) {
  const Volume v = blobs();
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const LAOParameters p = params();
  LAOReference ref(v, vp, p); // skips the voxels no visible cell touches, as the packed pass does
  ASSERT_TRUE(ref.computeAll());
  const BlockPyramid py(v);
  const PackedVolume pv(py, std::vector<std::uint8_t>(py.blockCount(), 0));
  PackedLAO packed(pv, vp, p);
  ASSERT_TRUE(packed.computeAll());
  const LightVolume light = packed.toLightVolume();
  double worst = 0.0;
  for (std::size_t i = 0; i < light.voxels.size(); ++i)
    worst = std::max(worst, static_cast<double>(glm::length(light.voxels[i] - ref.result().voxels[i])));
  EXPECT_LT(worst, 2e-3); // float accumulation plus exp(-lerp(tau)) vs lerp(transmittance) between HU
  // The exact method (interblock blend and adaptive steps at every sample) agrees as well.
  PackedLAO exact(pv, vp, p, PackedLAOMethod::Exact);
  ASSERT_TRUE(exact.computeAll());
  double worstExact = 0.0;
  for (std::size_t i = 0; i < exact.atlasLight().size(); ++i)
    if (packed.atlasLight()[i] != glm::vec3(1.0f)) // texels the fast method computed
      worstExact = std::max(worstExact,
                            static_cast<double>(glm::length(exact.atlasLight()[i] - packed.atlasLight()[i])));
  EXPECT_LT(worstExact, 2e-3);
}

TEST(PackedLAO, ProgressiveEqualsFullAndCancelKeepsResult) {
  const Volume v = blobs();
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const BlockPyramid py(v);
  LODSettings st;
  st.budgetBytes = 200000;
  const PackedVolume pv(py, selectLOD(py, vp, params(), st).level);
  for (const double contrast : {-1.0, 1.0}) { // without and with the light LOD (interpolated per step)
    PackedLAO all(pv, vp, params(), PackedLAOMethod::Fast, LightLOD{contrast}),
        steps(pv, vp, params(), PackedLAOMethod::Fast, LightLOD{contrast});
    ASSERT_TRUE(all.computeAll());
    if (contrast > 0.0) {
      ASSERT_GT(all.lightLODBlocks(), 0);
    }
    for (int k = 0; k < steps.directionCount(); ++k) ASSERT_TRUE(steps.addDirections(1));
    for (std::size_t i = 0; i < all.atlasLight().size(); ++i)
      ASSERT_LT(glm::length(all.atlasLight()[i] - steps.atlasLight()[i]), 1e-5) << "contrast " << contrast;
  }
  std::atomic<bool> cancel{true};
  LAOComputeOptions o;
  o.cancel = &cancel;
  PackedLAO c(pv, vp, params());
  ASSERT_TRUE(c.addDirections(2));
  const auto before = c.atlasLight();
  EXPECT_FALSE(c.addDirections(3, o));
  EXPECT_EQ(c.directionsDone(), 2);
  EXPECT_EQ(c.atlasLight(), before);
}

TEST(PackedRender, FullLODMatchesFullResolutionRender) {
  const Volume v = blobs();
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const LAOParameters p = params();
  LAOReference ref(v, vp, p);
  ASSERT_TRUE(ref.computeAll());
  const BlockPyramid py(v);
  const PackedVolume pv(py, std::vector<std::uint8_t>(py.blockCount(), 0));
  PackedLAO packed(pv, vp, p);
  ASSERT_TRUE(packed.computeAll());
  RenderSettings rs;
  rs.width = rs.height = 64;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective);
  const RGBImage a = renderVolume(v, vp, p, &ref.result(), cam, rs);
  const RGBImage b = renderPacked(pv, vp, p, &packed, cam, rs);
  EXPECT_GE(psnr(a, b), 45.0);
}

// Under a budget the packed render stays close to full resolution and skips empty blocks.
TEST(PackedRender, ReducedLODStaysCloseAndTakesFewerSamples) {
  const Volume v = blobs();
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const LAOParameters p = params();
  const BlockPyramid py(v);
  const PackedVolume full(py, selectLOD(py, vp, p, {}).level);
  LODSettings st;
  st.budgetBytes = selectLOD(py, vp, p, {}).bytes / 3;
  const PackedVolume reduced(py, selectLOD(py, vp, p, st).level);
  RenderSettings rs;
  rs.width = rs.height = 64;
  rs.shading = Shading::None;
  const Camera cam = Camera::fromView(ViewPreset::Left, v.geometry, Projection::Orthographic);
  RenderStats sf, sr, sv;
  const RGBImage ref = renderVolume(v, vp, p, nullptr, cam, rs, &sv);
  const RGBImage a = renderPacked(full, vp, p, nullptr, cam, rs, &sf);
  const RGBImage b = renderPacked(reduced, vp, p, nullptr, cam, rs, &sr);
  EXPECT_GE(psnr(ref, a), 45.0);
  EXPECT_GE(psnr(ref, b), 25.0);
  // The cached field (reconstructed at voxels, trilinear between) stands for the per-sample blend.
  EXPECT_GE(psnr(renderPacked(reduced, vp, p, nullptr, cam, rs, nullptr, true), b), 40.0);
  EXPECT_LT(sr.samples, sf.samples);
  EXPECT_LE(sf.samples, sv.samples);
}

// The fast method computes light only for the texels a visible cell can read (PackedLAOPlan.h): setting
// every other texel to black changes no pixel, for TF-driven and random block levels, with and without a
// cropping clip plane, from several views. Sparse isolated dots make every visible cell stand alone, so a
// texel window one voxel too short shows.
// Light LOD at full CT resolution: where the field is the CT, a gridded block's texel must be the mean of the
// reference light at its 1, 2, 4 or 8 grid voxels (2 voxels apart, from the block's corner) and any other
// texel the reference light at its voxel. Opacity rises linearly with HU; y < 20 holds a gentle HU ramp
// along x, y and z (block opacity range 0.14), y >= 20 a steep one (0.49): with contrast 0.2 only the blocks
// below y = 16 whose grid stays inside the volume are gridded. They share their x and z faces.
TEST(PackedLAO, LightLODInterpolatesTheGridAndOnlyInQuietBlocks) {
  const Volume v =
      test::makeVolume({{48, 40, 40}, glm::dvec3(1.0), glm::dvec3(0.0)}, [](const glm::dvec3& q) {
        return q.y < 20.0 ? 10.0 * q.x + 4.0 * q.y + 5.0 * q.z - 200.0 : 60.0 * q.x + 5.0 * q.z - 1000.0;
      });
  const VolumeProperty vp = test::stepOpacity(-1000.0, 2000.0);
  const LAOParameters p = params();
  LAOReference ref(v, vp, p);
  LAOComputeOptions all;
  all.skipEmpty = false; // light at every voxel, grid points included
  ASSERT_TRUE(ref.computeAll(all));
  const BlockPyramid py(v);
  const PackedVolume pv(py, std::vector<std::uint8_t>(py.blockCount(), 0));
  PackedLAO plain(pv, vp, p), lod(pv, vp, p, PackedLAOMethod::Fast, LightLOD{0.2});
  ASSERT_TRUE(plain.computeAll());
  ASSERT_TRUE(lod.computeAll());
  int expectGridded = 0;
  for (int b = 0; b < py.blockCount(); ++b) {
    const glm::ivec3 c = py.blockCoord(b);
    const double range = (py.maximum(b) - py.minimum(b)) / 2000.0;
    expectGridded += c.y == 0 && c.x <= 1 && c.z <= 1 && range <= 0.2;
  }
  ASSERT_EQ(expectGridded, 4); // x, z in {0, 1}, y = 0
  EXPECT_EQ(lod.lightLODBlocks(), expectGridded);
  EXPECT_LT(lod.texelCount(), plain.texelCount());
  const std::vector<std::uint8_t> computed = lod.computedMask();
  const glm::ivec3 as = pv.atlasSize(), d = v.geometry.dims;
  auto refAt = [&](const glm::ivec3& q) { return ref.result().voxels[ref.result().index(q.x, q.y, q.z)]; };
  double worstGrid = 0.0, worstOther = 0.0, worstPlain = 0.0;
  long gridTexels = 0;
  for (int b = 0; b < py.blockCount(); ++b) {
    const glm::ivec3 c = py.blockCoord(b), at = pv.atlasOffset(b);
    const bool gridded = c.y == 0 && c.x <= 1 && c.z <= 1;
    for (int z = 0; z < 16; ++z)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          const glm::ivec3 t(x, y, z), voxel = c * 16 + t;
          if (glm::any(glm::greaterThanEqual(voxel, d))) continue;
          const std::size_t slot = (static_cast<std::size_t>(at.z + z) * as.y + at.y + y) * as.x + at.x + x;
          ASSERT_TRUE(computed[slot]) << "every voxel is visible here";
          glm::vec3 expect(0.0f);
          float n = 0.0f;
          if (gridded) {
            for (int gz = z / 2; gz <= (z + 1) / 2; ++gz)
              for (int gy = y / 2; gy <= (y + 1) / 2; ++gy)
                for (int gx = x / 2; gx <= (x + 1) / 2; ++gx, n += 1.0f)
                  expect += refAt(c * 16 + 2 * glm::ivec3(gx, gy, gz));
            expect /= n;
            ++gridTexels;
          } else {
            expect = refAt(voxel);
          }
          const double e = glm::length(lod.atlasLight()[slot] - expect);
          (gridded ? worstGrid : worstOther) = std::max(gridded ? worstGrid : worstOther, e);
          worstPlain =
              std::max(worstPlain, static_cast<double>(glm::length(plain.atlasLight()[slot] - refAt(voxel))));
        }
  }
  EXPECT_EQ(gridTexels, 4 * 4096);
  EXPECT_LT(worstGrid, 1e-4);
  EXPECT_LT(worstOther, 1e-4);
  EXPECT_LT(worstPlain, 1e-4);
  // The light does vary inside the gridded blocks, so interpolating it is not trivially exact.
  double worstDiff = 0.0;
  for (std::size_t i = 0; i < computed.size() && i < plain.atlasLight().size(); ++i)
    worstDiff =
        std::max(worstDiff, static_cast<double>(glm::length(lod.atlasLight()[i] - plain.atlasLight()[i])));
  EXPECT_GT(worstDiff, 1e-3);
}

TEST(PackedLAO, SkippedTexelsAreNeverSeen) {
  std::mt19937 dots(3);
  const Volume v = test::makeVolume(test::cube(40), [&](const glm::dvec3& q) {
    const double blob = 1000.0 * std::clamp(7.0 - glm::length(q - glm::dvec3(14, 18, 20)), -1.0, 1.0);
    return dots() % 100 == 0 ? 1000.0 : blob;
  });
  const VolumeProperty vp = test::stepOpacity(0.0, 800.0);
  const BlockPyramid py(v);
  for (int variant = 0; variant < 8; ++variant) { // bit 2: light LOD (every quiet 16^3 block gridded)
    LAOParameters p = params();
    if (variant & 1) p.clipPlanes.push_back({glm::dvec3(15.5, 0, 0), glm::dvec3(1, 0, 0)}); // keep x >= 15.5
    std::vector<std::uint8_t> levels;
    if ((variant & 3) < 2) {
      LODSettings st;
      st.budgetBytes = selectLOD(py, vp, p, {}).bytes / 3;
      levels = selectLOD(py, vp, p, st).level;
    } else {
      std::mt19937 rng(7u + variant);
      for (int b = 0; b < py.blockCount(); ++b) levels.push_back(static_cast<std::uint8_t>(rng() % 3));
    }
    const PackedVolume pv(py, levels);
    PackedLAO lao(pv, vp, p, PackedLAOMethod::Fast, LightLOD{variant & 4 ? 1.0 : -1.0});
    ASSERT_TRUE(lao.computeAll());
    if (variant & 4) {
      ASSERT_GT(lao.lightLODBlocks(), 0) << "variant " << variant;
    }
    const std::vector<std::uint8_t> computed = lao.computedMask();
    std::vector<glm::vec3> atlas = lao.atlasLight(), block = lao.blockLight();
    const std::size_t used = static_cast<std::size_t>(std::count(computed.begin(), computed.end(), 1));
    ASSERT_GT(used, 0u);
    std::size_t dark = 0;
    for (std::size_t i = 0; i < computed.size(); ++i)
      if (!computed[i]) {
        (i < atlas.size() ? atlas[i] : block[i - atlas.size()]) = glm::vec3(0.0f);
        ++dark;
      }
    ASSERT_GT(dark, 0u) << "variant " << variant << ": nothing skipped, the test would prove nothing";
    RenderSettings rs;
    rs.width = rs.height = 48;
    rs.shading = Shading::LAO;
    const PackedRenderer a(pv, vp, p, &lao);
    PackedRenderer b(pv, vp, p, nullptr);
    b.updateLight(atlas, block); // the skipped texels darkened
    for (ViewPreset view : {ViewPreset::Anterior, ViewPreset::Left, ViewPreset::Superior})
      for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
        const Camera cam = Camera::fromView(view, v.geometry, proj);
        const RGBImage ia = a.render(cam, rs), ib = b.render(cam, rs);
        EXPECT_EQ(ia.rgb, ib.rgb) << "variant " << variant << ", view " << toString(view);
        EXPECT_GT(std::count_if(ia.rgb.begin(), ia.rgb.end(), [](std::uint8_t c) { return c > 0; }), 30);
      }
  }
}

// The renderer's caches hold the field only where samples read it (non-empty blocks and their neighbours).
// A box of bone in air under a TF that makes 0 HU visible: a cache left unfilled (0 HU) anywhere a sample's
// cell reaches would show as a sheet at the box's block faces. Against the per-sample blend (no caches).
TEST(PackedRender, CachesCoverEverythingSamplesRead) {
  const Volume v = test::makeVolume(test::cube(40), [](const glm::dvec3& q) {
    const bool inBox = q.x >= 10 && q.x <= 20 && q.y >= 10 && q.y <= 30 && q.z >= 10 && q.z <= 30;
    return inBox ? 1000.0 : -1000.0;
  });
  const VolumeProperty vp = test::stepOpacity(-500.0, 100.0);
  const LAOParameters p = params();
  const BlockPyramid py(v);
  const PackedVolume pv(py, selectLOD(py, vp, p, {}).level);
  int empty = 0;
  for (int b = 0; b < py.blockCount(); ++b) empty += pv.empty(b);
  ASSERT_GT(empty, 0) << "the case needs empty blocks beside the box";
  PackedLAO lao(pv, vp, p);
  ASSERT_TRUE(lao.computeAll());
  PackedRenderer renderer(pv, vp, p, nullptr);
  renderer.updateLight(lao);
  RenderSettings rs;
  rs.width = rs.height = 64;
  for (ViewPreset view : {ViewPreset::Left, ViewPreset::Anterior, ViewPreset::Superior})
    for (Shading sh : {Shading::None, Shading::LAOPhong}) {
      rs.shading = sh;
      const Camera cam = Camera::fromView(view, v.geometry, Projection::Perspective);
      const double db = psnr(renderPacked(pv, vp, p, &lao, cam, rs, nullptr, true), renderer.render(cam, rs));
      EXPECT_GE(db, 40.0) << toString(view) << ", " << toString(sh);
    }
}

// Brick caches read exactly what a full grid holding the voxels of the stored blocks (zero elsewhere) reads,
// wherever the trilinear cell starts in a stored block, and zero where it does not; at random positions,
// block faces and the volume's far faces included.
TEST(BrickCache, TrilinearEqualsTheFullGridItReplaces) {
  Geometry g;
  g.dims = {37, 29, 35};
  const Volume v = test::makeVolume(g, [](const glm::dvec3& q) {
    return 900.0 * std::sin(q.x * 0.37) * std::cos(q.y * 0.29) + 40.0 * q.z;
  });
  const BlockPyramid py(v);
  std::vector<std::uint8_t> mask(py.blockCount(), 0);
  for (int b = 0; b < py.blockCount(); b += 2) mask[b] = 1;
  BrickCache<std::int16_t> cache(v.geometry, mask);
  Volume dense(v.geometry);
  for (int z = 0; z < v.dims().z; ++z)
    for (int y = 0; y < v.dims().y; ++y)
      for (int x = 0; x < v.dims().x; ++x)
        if (mask[py.blockIndex(glm::ivec3(x, y, z) / 16)]) {
          cache.put(x, y, z, v.at(x, y, z));
          dense.at(x, y, z) = v.at(x, y, z);
        }
  const auto storedBlocks = static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 1));
  EXPECT_EQ(cache.bytes(), BrickCache<std::int16_t>::bytesFor(storedBlocks) + py.blockCount() * 4u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  long stored = 0;
  for (int i = 0; i < 20000; ++i) {
    glm::vec3 p = glm::vec3(u(rng), u(rng), u(rng)) * glm::vec3(v.dims() - 1);
    if (i % 4 == 0) p.x = std::round(p.x / 16.0f) * 16.0f - (i % 8 == 0 ? 0.0f : 1e-3f); // at block faces
    p = glm::clamp(p, glm::vec3(0.0f), glm::vec3(v.dims() - 1));
    const glm::ivec3 base = glm::min(glm::ivec3(p), v.dims() - 2); // the trilinear cell's first corner
    const bool inStored = mask[py.blockIndex(base / 16)];
    const float want = inStored ? trilinear<std::int16_t, float>(dense, p) : 0.0f;
    ASSERT_EQ(cache.trilinear<float>(p), want) << p.x << ", " << p.y << ", " << p.z;
    stored += inStored;
  }
  EXPECT_GT(stored, 5000);
}

// Without room for caches the renderer blends every sample: the exact renderer's image, bit for bit; with
// room for the CT only, the light is still blended.
TEST(PackedRender, WithoutRoomForCachesBlendsPerSample) {
  const Volume v = blobs();
  const VolumeProperty vp = test::stepOpacity(-200.0, 400.0);
  const LAOParameters p = params();
  const BlockPyramid py(v);
  const PackedVolume pv(py, selectLOD(py, vp, p, {}).level);
  PackedLAO lao(pv, vp, p);
  ASSERT_TRUE(lao.computeAll());
  const PackedRenderer full(pv, vp, p, &lao);
  ASSERT_TRUE(full.cachesCT() && full.cachesLight());
  const PackedRenderer none(pv, vp, p, &lao, 0), ctOnly(pv, vp, p, &lao, full.cacheBytesWanted(false));
  EXPECT_FALSE(none.cachesCT() || none.cachesLight());
  EXPECT_EQ(none.cacheBytes(), 0u);
  EXPECT_TRUE(ctOnly.cachesCT());
  EXPECT_FALSE(ctOnly.cachesLight());
  EXPECT_EQ(full.cacheBytes(), full.cacheBytesWanted(true) + 2 * py.blockCount() * 4u);
  RenderSettings rs;
  rs.width = rs.height = 48;
  rs.shading = Shading::LAOPhong;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, v.geometry, Projection::Perspective);
  const RGBImage exact = renderPacked(pv, vp, p, &lao, cam, rs, nullptr, true);
  EXPECT_EQ(none.render(cam, rs).rgb, exact.rgb);
  EXPECT_GE(psnr(ctOnly.render(cam, rs), exact), 40.0);
  EXPECT_GE(psnr(full.render(cam, rs), exact), 40.0);
}
