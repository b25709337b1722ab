// Re-lighting a region (LightRegion.h, LAOReference::beginRelight, Pipeline's region updates): after a clip
// plane move or a TF edit, the light equals a full pass of the new state bit for bit (CPU), the region is
// conservative, a change during a region update merges, and the passes that cannot re-light restart.
#include "LAOCore/LAOReference.h"
#include "LAOCore/LightRegion.h"
#include "LAOPipeline/Pipeline.h"
#include "RelightTesting.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace lao;

using namespace lao::test;

// Full LOD: the light on the CT grid; auto LOD: the packed light (atlas texels and blocks), both compared
// bit for bit with a new pipeline's full pass of the new state.
TEST(RegionUpdate, EqualsAFullPassOfTheNewStateBitForBit) {
  expectRegionUpdatesEqualFullPasses(Engine::CPU, 0.0);
}

// The pass's own direction steps are replayed, so a light made in several progressive steps is re-lit to
// what the same steps give on the new state; half-way, the region shows the new state at the steps replayed
// and the rest the old light, never the old light inside the region.
TEST(RegionUpdate, ReplaysTheProgressiveStepsAndShowsOnlyNewLightInside) {
  const Volume& ct = *head();
  LAOParameters moved = baseLAO();
  moved.clipPlanes[0].origin.z += 5;
  LAOReference a(ct, boneTF(), baseLAO()), b(ct, boneTF(), moved);
  for (LAOReference* r : {&a, &b}) {
    ASSERT_TRUE(r->addDirections(2));
    ASSERT_TRUE(r->addDirections(1));
  }
  const LightVolume old = a.result();
  ASSERT_GT(a.beginRelight(boneTF(), moved), 0u);
  EXPECT_EQ(a.relightPending(), 2);
  LAOReference half(ct, boneTF(), moved);
  ASSERT_TRUE(half.addDirections(2));
  ASSERT_TRUE(a.relightStep(1));
  RegionMask region(ct.geometry.voxelCount(), 0);
  LAOSetup s0(ct.geometry, scalarRange(ct), boneTF(), baseLAO()),
      s1(ct.geometry, scalarRange(ct), boneTF(), moved);
  addClipRegion(s0, s1, region);
  std::size_t inside = 0;
  for (std::size_t v = 0; v < region.size(); ++v) {
    const glm::vec3& got = a.result().voxels[v];
    const glm::vec3& want = region[v] ? half.result().voxels[v] : old.voxels[v];
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << "voxel " << v << (region[v] ? " (region)" : "");
    inside += region[v];
  }
  EXPECT_GT(inside, 0u);
  ASSERT_TRUE(a.relightStep(5));
  EXPECT_EQ(a.relightPending(), 0);
  EXPECT_TRUE(sameBits(a.result(), b.result())) << differing(a.result(), b.result()) << " voxels differ";
  ASSERT_TRUE(a.addDirections(3)); // the pass goes on over the new state
  ASSERT_TRUE(b.addDirections(3));
  EXPECT_TRUE(sameBits(a.result(), b.result()));
}

// A second change while a region update is half done: the regions merge and the light is the full pass of
// the last state. Without the merge, the first region's voxels outside the second keep half-replayed light.
TEST(RegionUpdate, AChangeDuringARegionUpdateMerges) {
  const Volume& ct = *head();
  LAOParameters first = baseLAO();
  first.clipPlanes[0].origin.z -= 20; // uncovers the slab [-20, 0] mm
  LAOParameters second = first;       // then a sagittal cut far from that slab's reach
  second.clipPlanes.push_back({{60, 0, 0}, {-1, 0, 0}});
  LAOReference a(ct, boneTF(), baseLAO()), b(ct, boneTF(), second);
  for (LAOReference* r : {&a, &b})
    for (int n : {2, 2, 2}) ASSERT_TRUE(r->addDirections(n));
  a.beginRelight(boneTF(), first);
  ASSERT_TRUE(a.relightStep(1));
  ASSERT_EQ(a.relightPending(), 2);
  a.beginRelight(boneTF(), second);
  EXPECT_EQ(a.relightPending(), 3) << "the merged region replays from the first step";
  ASSERT_TRUE(a.relightStep(3));
  EXPECT_TRUE(sameBits(a.result(), b.result())) << differing(a.result(), b.result()) << " voxels differ";
}

// The region is conservative: random plane moves and random TF edits on the head phantom, each checked
// against two full passes: no voxel outside the region has a different light.
TEST(RegionUpdate, NoVoxelOutsideTheRegionChangesUnderRandomEdits) {
  const Volume& ct = *head(48);
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const BlockBounds bounds(ct);
  for (int trial = 0; trial < 16; ++trial) {
    LAOParameters p0 = baseLAO(), p1 = baseLAO();
    VolumeProperty v0 = boneTF(), v1 = boneTF();
    p0.clipPlanes[0] = {{u(rng) * 40, u(rng) * 40, u(rng) * 40}, {u(rng), u(rng), 1.0 + u(rng) * 0.5}};
    p1.clipPlanes = p0.clipPlanes;
    if (trial % 2 == 0) { // a plane move and turn
      p1.clipPlanes[0].origin += glm::dvec3(u(rng), u(rng), u(rng)) * 15.0;
      p1.clipPlanes[0].normal += glm::dvec3(u(rng), u(rng), u(rng)) * 0.3;
    } else { // a TF edit: one opacity point and one emission point moved
      v1.scalarOpacity.points[2].x += u(rng) * 150;
      v1.scalarOpacity.points[2].y = 0.3 + 0.3 * (u(rng) + 1);
      p1.emission.strength.points[1].x += u(rng) * 200;
    }
    LAOReference a(ct, v0, p0), b(ct, v1, p1);
    ASSERT_TRUE(a.computeAll());
    ASSERT_TRUE(b.computeAll());
    const LAOSetup s0(ct.geometry, scalarRange(ct), v0, p0), s1(ct.geometry, scalarRange(ct), v1, p1);
    RegionMask region(ct.geometry.voxelCount(), 0);
    addClipRegion(s0, s1, region);
    addTableRegion(ct, bounds, s0, s1, region);
    addChangedVisibility(visibleVoxels(ct, v0), visibleVoxels(ct, v1), region);
    std::size_t outside = 0, changed = 0;
    for (std::size_t v = 0; v < region.size(); ++v) {
      const bool differs = std::memcmp(&a.result().voxels[v], &b.result().voxels[v], sizeof(glm::vec3)) != 0;
      changed += differs;
      outside += differs && !region[v];
    }
    EXPECT_EQ(outside, 0u) << "trial " << trial << ": " << changed << " voxels changed";
    EXPECT_LT(regionCount(region), region.size()) << "trial " << trial << ": the region is the whole volume";
  }
}

// Passes that cannot re-light a region (light LOD's grids) restart, counted apart with the reason.
TEST(RegionUpdate, APassThatCannotReLightRestartsAndSaysWhy) {
  Pipeline p;
  LODOptions lod;
  lod.mode = LODMode::Auto;
  lod.settings.budgetBytes = 1 << 20;
  lod.light.contrast = 0.7; // light LOD on
  p.setEngine(Engine::CPU);
  p.setLOD(lod);
  p.setVolume(head());
  p.setVolumeProperty(boneTF());
  p.setParameters(baseLAO());
  ASSERT_TRUE(p.computeAll().complete());
  const PipelineCounters c0 = p.counters();
  LAOParameters moved = baseLAO();
  moved.clipPlanes[0].origin.z += 5;
  p.setParameters(moved);
  ASSERT_TRUE(p.computeAll().complete());
  EXPECT_EQ(p.counters().laoRestarts, c0.laoRestarts + 1);
  EXPECT_EQ(p.counters().regionRestarts, c0.regionRestarts + 1);
  EXPECT_EQ(p.counters().regionUpdates, c0.regionUpdates);
  EXPECT_NE(p.regionRestartReason().find("light LOD"), std::string::npos) << p.regionRestartReason();
}

// With auto LOD the main TF decides the LOD selection: its edit re-packs and restarts, counted as a region
// restart with the reason, where full LOD re-lights the region.
TEST(RegionUpdate, AMainTFEditWithAutoLODRestartsAndSaysWhy) {
  VolumeProperty narrowed = boneTF();
  narrowed.scalarOpacity.points = {{-1000, 0.0}, {150, 0.0}, {250, 0.6}, {1500, 0.9}};
  for (LODMode mode : {LODMode::Auto, LODMode::Full}) {
    Pipeline p;
    lit(p, boneTF(), baseLAO(), mode, Engine::CPU);
    const PipelineCounters c0 = p.counters();
    p.setVolumeProperty(narrowed);
    ASSERT_TRUE(p.computeAll().complete());
    const PipelineCounters c1 = p.counters();
    if (mode == LODMode::Auto) {
      EXPECT_EQ(c1.regionRestarts, c0.regionRestarts + 1);
      EXPECT_EQ(c1.laoRestarts, c0.laoRestarts + 1);
      EXPECT_NE(p.regionRestartReason().find("LOD selection"), std::string::npos) << p.regionRestartReason();
    } else {
      EXPECT_EQ(c1.regionRestarts, c0.regionRestarts) << p.regionRestartReason();
      EXPECT_EQ(c1.regionUpdates, c0.regionUpdates + 1);
    }
  }
}
