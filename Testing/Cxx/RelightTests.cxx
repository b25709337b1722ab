// Re-lighting a region (LightRegion.h, LAOReference::beginRelight, Pipeline's region updates): after a clip
// plane move or a TF edit, the light equals a full pass of the new state bit for bit (CPU), the region is
// conservative, a change during a region update merges, and the passes that cannot re-light restart.
#include "LAOCore/LAOReference.h"
#include "LAOCore/LightRegion.h"
#include "LAOCore/Phantom.h"
#include "LAOPipeline/Pipeline.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace lao;

namespace {
using test::boneTF;

std::shared_ptr<const Volume> head(int n = 64) {
  static std::map<int, std::shared_ptr<const Volume>> made;
  auto& v = made[n];
  if (!v) v = std::make_shared<const Volume>(makeHeadPhantom(n));
  return v;
}

LAOParameters baseLAO() {
  LAOParameters p;
  p.radius = 12.0;
  p.rayFamily = RayFamily::OctahedronVertices;
  p.subdivision = 0; // 6 rays
  p.emission.color.points = {{200, {1, 0.4, 0.1}}, {1500, {1, 0.8, 0.3}}};
  p.emission.strength.points = {{200, 0}, {600, 0.8}};
  p.emission.enabled = true;
  p.clipPlanes = {{{0, 0, 0}, {0, 0, 1}}}; // keeps the superior half (LPS +z)
  return p;
}

bool sameBits(const LightVolume& a, const LightVolume& b) {
  return a.voxels.size() == b.voxels.size() &&
         std::memcmp(a.voxels.data(), b.voxels.data(), a.voxels.size() * sizeof(glm::vec3)) == 0;
}

std::size_t differing(const LightVolume& a, const LightVolume& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.voxels.size(); ++i)
    n += std::memcmp(&a.voxels[i], &b.voxels[i], sizeof(glm::vec3)) != 0;
  return n;
}

// A pipeline on the CPU (full or auto LOD), its light complete for (vp, p).
void lit(Pipeline& pl, const VolumeProperty& vp, const LAOParameters& p, LODMode mode = LODMode::Full) {
  LODOptions lod;
  lod.mode = mode;
  lod.settings.budgetBytes = 1 << 20;
  pl.setEngine(Engine::CPU);
  pl.setLOD(lod);
  pl.setVolume(head());
  pl.setVolumeProperty(vp);
  pl.setParameters(p);
  ASSERT_TRUE(pl.computeAll().complete());
}

struct Edit {
  const char* what;
  VolumeProperty vp;
  LAOParameters lao;
  double slabMM = -1;             // a plane move: its distance (the analytic bound on the points traced)
  LAOParameters from = baseLAO(); // the state before
};

std::vector<Edit> edits() {
  std::vector<Edit> out;
  for (ClipMode mode : {ClipMode::Cropped, ClipMode::Context})
    for (double mm : {1.0, 5.0, 20.0}) {
      Edit e{mode == ClipMode::Cropped ? "plane moved (cropped)" : "plane moved (context)", boneTF(),
             baseLAO()};
      e.lao.clipMode = e.from.clipMode = mode;
      e.lao.clipPlanes[0].origin.z += mm;
      e.slabMM = mm;
      out.push_back(e);
    }
  Edit ramp{"TF ramp narrowed", boneTF(), baseLAO()};
  ramp.vp.scalarOpacity.points = {{-1000, 0.0}, {150, 0.0}, {250, 0.6}, {1500, 0.9}};
  out.push_back(ramp);
  Edit interval{"opacity of one interval", boneTF(), baseLAO()};
  interval.lao.absorption.opacity.points = {{-1000, 0}, {100, 0},   {300, 0.6},
                                            {700, 0.6}, {800, 0.2}, {1500, 0.9}};
  interval.lao.absorption.enabled = true;
  out.push_back(interval);
  Edit emission{"emission of one interval", boneTF(), baseLAO()};
  emission.lao.emission.strength.points = {{200, 0}, {600, 0.8}, {900, 0.8}, {1000, 2.0}};
  out.push_back(emission);
  return out;
}

// Voxels within reach of a slab `mm` thick beside an axial plane: the most a plane move can re-light.
std::size_t slabBound(const Volume& ct, const LAOParameters& p, double mm) {
  const LAOSetup s(ct.geometry, scalarRange(ct), boneTF(), p);
  const glm::ivec3 d = ct.dims();
  const double slices = std::ceil((mm + 2.0 * regionReach(s)) / ct.geometry.spacing.z) + 1.0;
  return static_cast<std::size_t>(std::min<double>(slices, d.z)) * d.x * d.y;
}
} // namespace

// Full LOD: the light on the CT grid; auto LOD: the packed light (atlas texels and blocks), both compared
// bit for bit with a new pipeline's full pass of the new state.
TEST(RegionUpdate, EqualsAFullPassOfTheNewStateBitForBit) {
  for (LODMode mode : {LODMode::Full, LODMode::Auto})
    for (const Edit& e : edits()) {
      if (mode == LODMode::Auto && !(e.vp == boneTF())) continue; // auto LOD: the main TF reselects the LOD
      const std::string what = std::string(e.what) + (mode == LODMode::Auto ? ", auto LOD" : ", full LOD");
      Pipeline a;
      lit(a, boneTF(), e.from, mode);
      const LightVolume before = *a.light().light;
      const PipelineCounters c0 = a.counters();
      a.setVolumeProperty(e.vp);
      a.setParameters(e.lao);
      ASSERT_TRUE(a.computeAll().complete()) << what;
      const PipelineCounters c1 = a.counters();
      if (c1.lodSelections > c0.lodSelections) continue; // the emission edit changed what is significant
      EXPECT_EQ(c1.laoRestarts, c0.laoRestarts) << what << ": " << a.regionRestartReason();
      EXPECT_GE(c1.regionUpdates - c0.regionUpdates, 1) << what;
      Pipeline b;
      lit(b, e.vp, e.lao, mode);
      const LightVolume& after = *a.light().light;
      EXPECT_TRUE(sameBits(after, *b.light().light))
          << what << ": " << differing(after, *b.light().light) << " voxels differ from a full pass";
      const std::size_t traced = static_cast<std::size_t>(c1.regionPoints - c0.regionPoints);
      // A TF edit with auto LOD seeds whole 16^3 blocks and their neighbours: on this 64^3 phantom that may
      // be every point.
      if (mode == LODMode::Full || e.slabMM > 0)
        EXPECT_LT(traced, a.pointsTraced()) << what;
      else
        EXPECT_LE(traced, a.pointsTraced()) << what;
      if (e.slabMM > 0 && e.lao.clipMode == ClipMode::Cropped && mode == LODMode::Full)
        EXPECT_LE(traced, slabBound(*head(), e.lao, e.slabMM)) << what;
      if (e.lao.clipMode == ClipMode::Context) EXPECT_EQ(traced, 0u) << "context mode: planes cast no light";
      if (e.slabMM > 0 && e.lao.clipMode == ClipMode::Cropped)
        EXPECT_GT(differing(before, after), 0u) << what << ": the edit changes the light";
    }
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

// Passes that cannot re-light a region (light LOD's grids; GL) restart, counted apart with the reason.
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
