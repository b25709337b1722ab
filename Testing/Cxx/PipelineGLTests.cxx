// lao::Pipeline on the GL engine (headless EGL: llvmpipe here, a GPU elsewhere): the same light as the CPU
// engine, auto's choice with its reason, and region updates equal to full GL passes.
#include "LAOCore/Error.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/MultiresConstants.h"
#include "LAOCore/Phantom.h"
#include "LAOPipeline/Pipeline.h"
#include "RelightTesting.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

using namespace lao;

namespace {
using test::boneTF;

// Why the GL engine cannot run here ("" when it can): then every test here skips, saying why.
std::string glMissing() {
  static const std::string why = [] {
    Pipeline p;
    p.setEngine(Engine::GL);
    p.setVolume(std::make_shared<const Volume>(makeHeadPhantom(32)));
    try {
      p.prepare();
      return std::string();
    } catch (const EnvironmentError& e) {
      return std::string(e.what());
    }
  }();
  return why;
}
#define REQUIRE_GL()                                                                                         \
  if (const std::string why = glMissing(); !why.empty()) GTEST_SKIP() << "no OpenGL here: " << why

LightSnapshot lightOf(Engine engine, LODMode mode, std::string* renderer = nullptr) {
  Pipeline p;
  LODOptions lod;
  lod.mode = mode;
  lod.settings.budgetBytes = 1 << 20;
  p.setEngine(engine);
  p.setLOD(lod);
  p.setVolume(std::make_shared<const Volume>(makeHeadPhantom(32)));
  p.setVolumeProperty(boneTF());
  LAOParameters l;
  l.radius = 12.0;
  l.rayFamily = RayFamily::OctahedronVertices;
  l.subdivision = 0;
  p.setParameters(l);
  EXPECT_TRUE(p.computeAll().complete());
  if (renderer) *renderer = p.renderer();
  return p.light();
}

// Over the voxels the renderer can read: the CPU engine skips the others (they keep 1), GL lights all.
double maxVisibleDifference(const LightVolume& a, const LightVolume& b,
                            const std::vector<std::uint8_t>& seen) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.voxels.size(); ++i)
    for (int c = 0; c < 3 && seen[i]; ++c)
      m = std::max(m, static_cast<double>(std::abs(a.voxels[i][c] - b.voxels[i][c])));
  return m;
}
} // namespace

TEST(PipelineGL, GLEngineMatchesCPUEngine) {
  REQUIRE_GL();
  for (LODMode mode : {LODMode::Full, LODMode::Auto}) {
    std::string renderer;
    const LightSnapshot gl = lightOf(Engine::GL, mode, &renderer), cpu = lightOf(Engine::CPU, mode);
    ASSERT_TRUE(gl.light && cpu.light);
    EXPECT_NE(renderer, "CPU");
    // Full: the same discretisation (1e-3 as GLTests). Packed: GL follows the exact method on the atlas
    // in RGBA16F, the CPU the fast method on the reconstructed field; lights the texels the CPU skips.
    const auto seen = visibleVoxels(makeHeadPhantom(32), boneTF());
    EXPECT_LE(maxVisibleDifference(*gl.light, *cpu.light, seen), mode == LODMode::Full ? 1e-3 : 2e-2)
        << (mode == LODMode::Full ? "full" : "auto") << " LOD on " << renderer;
  }
}

TEST(PipelineGL, AutoPrefersCPUOnSoftwareGLAndSaysWhy) {
  REQUIRE_GL();
  Pipeline p;
  p.setVolume(std::make_shared<const Volume>(makeHeadPhantom(16)));
  p.prepare();
  const std::string reason = p.engineReason();
  std::string renderer;
  lightOf(Engine::GL, LODMode::Full, &renderer);
  if (renderer.find("llvmpipe") != std::string::npos) {
    EXPECT_EQ(p.engine(), Engine::CPU);
    EXPECT_NE(reason.find("software rendering (llvmpipe"), std::string::npos) << reason;
  } else {
    EXPECT_EQ(p.engine(), Engine::GL) << reason;
  }
}

// Region updates on GL (full resolution and packed): each edit of RelightTesting.h equals a full GL pass of
// the new state within GL's own rounding (the same dispatches on the same points: in practice bit for bit).
TEST(RegionUpdateGL, EqualsAFullPassOfTheNewState) {
  REQUIRE_GL();
  test::expectRegionUpdatesEqualFullPasses(Engine::GL, 1e-6);
}

namespace {
// The GL pass's tiles (LAO_LAO_GROUP_X x _Y x _Z voxels) that hold a voxel of the region.
std::vector<std::uint8_t> regionTiles(const Volume& ct, const RegionMask& region,
                                      std::vector<std::size_t>* of) {
  const glm::ivec3 d = ct.dims(), size(LAO_LAO_GROUP_X, LAO_LAO_GROUP_Y, LAO_LAO_GROUP_Z),
                   n = (d + size - 1) / size;
  std::vector<std::uint8_t> tiles(static_cast<std::size_t>(n.x) * n.y * n.z, 0);
  of->assign(region.size(), 0);
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        const std::size_t v = (static_cast<std::size_t>(z) * d.y + y) * d.x + x;
        (*of)[v] = (static_cast<std::size_t>(z / size.z) * n.y + y / size.y) * n.x + x / size.x;
        tiles[(*of)[v]] |= region[v];
      }
  return tiles;
}
} // namespace

// Half-way through a GL region update the region shows the new state at the directions replayed and the
// tiles the region does not meet keep the old light, bit for bit; a second change merges, and the result
// equals a full pass of the last state.
TEST(RegionUpdateGL, ShowsOnlyNewLightInsideAndMerges) {
  REQUIRE_GL();
  LAOParameters moved = test::baseLAO(), second = test::baseLAO();
  moved.clipPlanes[0].origin.z += 5;
  second.clipPlanes[0].origin.z -= 20;
  Pipeline a, half, full;
  for (Pipeline* p : {&a, &half, &full}) {
    p->setEngine(Engine::GL);
    p->setVolume(test::head());
    p->setVolumeProperty(boneTF());
  }
  a.setParameters(test::baseLAO());
  half.setParameters(moved);
  full.setParameters(second);
  a.step(1e9, 3);
  half.step(1e9, 1);
  ASSERT_TRUE(full.computeAll().complete());
  const LightVolume old = *a.light().light;
  a.setParameters(moved);
  a.step(0.0); // begins the region update and returns: the region reset to light 1
  a.step(0.0); // replays one direction
  ASSERT_GT(a.counters().regionUpdates, 0);
  const LightVolume& now = *a.light().light;
  const LightVolume& want = *half.light().light;
  const Volume& ct = *test::head();
  RegionMask region(ct.geometry.voxelCount(), 0);
  const LAOSetup s0(ct.geometry, scalarRange(ct), boneTF(), test::baseLAO()),
      s1(ct.geometry, scalarRange(ct), boneTF(), moved);
  addClipRegion(s0, s1, region);
  std::vector<std::size_t> tileOf;
  const std::vector<std::uint8_t> tiles = regionTiles(ct, region, &tileOf);
  std::size_t inside = 0;
  for (std::size_t v = 0; v < region.size(); ++v) {
    const glm::vec3& expected = tiles[tileOf[v]] ? want.voxels[v] : old.voxels[v];
    ASSERT_LE(glm::length(now.voxels[v] - expected), 1e-6f)
        << "voxel " << v << (region[v] ? " (region)" : "");
    inside += region[v];
  }
  EXPECT_GT(inside, 0u);
  a.setParameters(second); // merged with the first region, which is half replayed
  ASSERT_TRUE(a.computeAll().complete());
  EXPECT_LE(test::maxDifference(*a.light().light, *full.light().light), 1e-6);
  EXPECT_EQ(a.counters().laoRestarts, 1) << a.regionRestartReason();
}

// The packed GL pass lights removed texels within one block of the kept region at their projection onto
// the cut, which moves with the plane: with a short radius on a finer grid, those texels lie beyond the
// voxel region of a 1 mm move and must still be re-lit.
TEST(RegionUpdateGL, RemovedTexelsBesideTheCutFollowThePlane) {
  REQUIRE_GL();
  const auto ct = std::make_shared<const Volume>(makeHeadPhantom(96));
  LAOParameters from = test::baseLAO(), to = test::baseLAO();
  from.radius = to.radius = 4.0;
  from.clipPlanes[0].origin.z =
      24.0; // 8.5 voxels above a block boundary: the voxel region stays in one block
  to.clipPlanes[0].origin.z = 25.0;
  auto lit = [&](Pipeline& p, const LAOParameters& l) {
    LODOptions lod;
    lod.mode = LODMode::Auto;
    lod.settings.budgetBytes = 1 << 20;
    p.setEngine(Engine::GL);
    p.setLOD(lod);
    p.setVolume(ct);
    p.setVolumeProperty(boneTF());
    p.setParameters(l);
    ASSERT_TRUE(p.computeAll().complete());
  };
  Pipeline a, b;
  lit(a, from);
  a.setParameters(to);
  ASSERT_TRUE(a.computeAll().complete());
  EXPECT_EQ(a.counters().regionUpdates, 1) << a.regionRestartReason();
  lit(b, to);
  EXPECT_LE(test::maxDifference(*a.light().light, *b.light().light), 1e-6)
      << test::differing(*a.light().light, *b.light().light) << " voxels differ from a full pass";
  EXPECT_LT(a.counters().regionPoints, static_cast<long>(a.pointsTraced()));
}
