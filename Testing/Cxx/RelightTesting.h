#pragma once
// The edits of the region-update tests (RelightTests.cxx on the CPU, PipelineGLTests.cxx on GL): plane moves
// in both clip modes, TF edits, on the head phantom, with the analytic bound on the points a move re-lights.
#include "LAOCore/LAOSetup.h"
#include "LAOCore/LightRegion.h"
#include "LAOCore/Phantom.h"
#include "LAOPipeline/Pipeline.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lao::test {

inline std::shared_ptr<const Volume> head(int n = 64) {
  static std::map<int, std::shared_ptr<const Volume>> made;
  auto& v = made[n];
  if (!v) v = std::make_shared<const Volume>(makeHeadPhantom(n));
  return v;
}

inline LAOParameters baseLAO() {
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

inline bool sameBits(const LightVolume& a, const LightVolume& b) {
  return a.voxels.size() == b.voxels.size() &&
         std::memcmp(a.voxels.data(), b.voxels.data(), a.voxels.size() * sizeof(glm::vec3)) == 0;
}

inline std::size_t differing(const LightVolume& a, const LightVolume& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.voxels.size(); ++i)
    n += std::memcmp(&a.voxels[i], &b.voxels[i], sizeof(glm::vec3)) != 0;
  return n;
}

struct Edit {
  const char* what;
  VolumeProperty vp;
  LAOParameters lao;
  double slabMM = -1;             // a plane move: its distance (the analytic bound on the points traced)
  LAOParameters from = baseLAO(); // the state before
};

inline std::vector<Edit> edits() {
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
inline std::size_t slabBound(const Volume& ct, const LAOParameters& p, double mm) {
  const LAOSetup s(ct.geometry, scalarRange(ct), boneTF(), p);
  const glm::ivec3 d = ct.dims();
  const double slices = std::ceil((mm + 2.0 * regionReach(s)) / ct.geometry.spacing.z) + 1.0;
  return static_cast<std::size_t>(std::min<double>(slices, d.z)) * d.x * d.y;
}

// A pipeline on `engine` (full or auto LOD), its light complete for (vp, p).
inline void lit(Pipeline& pl, const VolumeProperty& vp, const LAOParameters& p, LODMode mode, Engine engine) {
  LODOptions lod;
  lod.mode = mode;
  lod.settings.budgetBytes = 1 << 20;
  pl.setEngine(engine);
  pl.setLOD(lod);
  pl.setVolume(head());
  pl.setVolumeProperty(vp);
  pl.setParameters(p);
  ASSERT_TRUE(pl.computeAll().complete());
}

inline double maxDifference(const LightVolume& a, const LightVolume& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.voxels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      m = std::max(m, static_cast<double>(std::abs(a.voxels[i][c] - b.voxels[i][c])));
  return m;
}

// Every edit, full and auto LOD, on `engine`: a region update (no restart), within `bound` of a new
// pipeline's full pass of the new state (0: bit for bit), re-tracing fewer points than the pass lights and,
// for a plane move, no more than the slab within reach of the move.
inline void expectRegionUpdatesEqualFullPasses(Engine engine, double bound) {
  for (LODMode mode : {LODMode::Full, LODMode::Auto})
    for (const Edit& e : edits()) {
      if (mode == LODMode::Auto && !(e.vp == boneTF())) continue; // auto LOD: the main TF reselects the LOD
      const std::string what = std::string(e.what) + (mode == LODMode::Auto ? ", auto LOD" : ", full LOD");
      Pipeline a;
      lit(a, boneTF(), e.from, mode, engine);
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
      lit(b, e.vp, e.lao, mode, engine);
      const LightVolume& after = *a.light().light;
      if (bound == 0.0)
        EXPECT_TRUE(sameBits(after, *b.light().light))
            << what << ": " << differing(after, *b.light().light) << " voxels differ from a full pass";
      else
        EXPECT_LE(maxDifference(after, *b.light().light), bound)
            << what << ": " << differing(after, *b.light().light) << " voxels differ from a full pass";
      const std::size_t traced = static_cast<std::size_t>(c1.regionPoints - c0.regionPoints);
      // A TF edit with auto LOD seeds whole 16^3 blocks and their neighbours: on this 64^3 phantom that may
      // be every point.
      if (mode == LODMode::Full || e.slabMM > 0) {
        EXPECT_LT(traced, a.pointsTraced()) << what;
      } else {
        EXPECT_LE(traced, a.pointsTraced()) << what;
      }
      if (e.slabMM > 0 && e.lao.clipMode == ClipMode::Cropped && mode == LODMode::Full) {
        EXPECT_LE(traced, slabBound(*head(), e.lao, e.slabMM)) << what;
      }
      if (e.lao.clipMode == ClipMode::Context) {
        EXPECT_EQ(traced, 0u) << what << ": context mode: planes cast no light";
      }
      if (e.slabMM > 0 && e.lao.clipMode == ClipMode::Cropped) {
        EXPECT_GT(differing(before, after), 0u) << what << ": the edit changes the light";
      }
    }
}

} // namespace lao::test
