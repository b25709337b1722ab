// lao::Pipeline on the GL engine (headless EGL: llvmpipe here, a GPU elsewhere): the same light as the CPU
// engine, and auto's choice with its reason.
#include "LAOCore/Error.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/Phantom.h"
#include "LAOPipeline/Pipeline.h"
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
