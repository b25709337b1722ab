// lao::Pipeline: invalidation levels (counted), progressive stepping, the stale-light guard and its
// thread rules. CPU engine throughout (no GL needed); the GL engine has its own tests in GLTests.cxx.
#include "LAOCore/Error.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/ParameterTable.h"
#include "LAOCore/Phantom.h"
#include "LAOCore/VolumeStats.h"
#include "LAOPipeline/Pipeline.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <cmath>
#include <thread>

using namespace lao;

namespace {
using test::boneTF;

LAOParameters smallLAO() {
  LAOParameters p;
  p.radius = 12.0;
  p.rayFamily = RayFamily::OctahedronVertices;
  p.subdivision = 0; // 6 rays: quick, and enough for several progressive steps
  return p;
}

std::shared_ptr<const Volume> phantom(int n = 32) {
  return std::make_shared<const Volume>(makeHeadPhantom(n));
}

void configure(Pipeline& p, LODMode mode = LODMode::Full) {
  LODOptions lod;
  lod.mode = mode;
  lod.settings.budgetBytes = 1 << 20;
  p.setEngine(Engine::CPU);
  p.setLOD(lod);
  p.setVolume(phantom());
  p.setVolumeProperty(boneTF());
  p.setParameters(smallLAO());
}

double maxDifference(const LightVolume& a, const LightVolume& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.voxels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      m = std::max(m, static_cast<double>(std::abs(a.voxels[i][c] - b.voxels[i][c])));
  return m;
}
} // namespace

TEST(Pipeline, StepWithoutVolumeSaysSo) {
  Pipeline p;
  try {
    p.step(1.0);
    FAIL() << "expected lao::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no volume"), std::string::npos) << e.what();
  }
}

TEST(Pipeline, CameraChangeCostsNoLAOWork) {
  Pipeline p;
  configure(p);
  ASSERT_TRUE(p.computeAll().complete());
  const PipelineCounters before = p.counters();
  EXPECT_EQ(before.directions, 6);
  RenderSettings rs;
  rs.width = rs.height = 24;
  const Geometry& g = p.volume()->geometry;
  const RGBImage a = p.render(Camera::fromView(ViewPreset::Anterior, g, Projection::Orthographic), rs);
  const RGBImage b = p.render(Camera::fromView(ViewPreset::Left, g, Projection::Perspective), rs);
  const PipelineCounters after = p.counters();
  EXPECT_EQ(after.directions, before.directions);
  EXPECT_EQ(after.laoRestarts, before.laoRestarts);
  EXPECT_EQ(after.renders, before.renders + 2);
  EXPECT_NE(a.rgb, b.rgb); // the two cameras really saw different things
}

TEST(Pipeline, MainTFChangeReselectsLODAndRestartsLAO) {
  Pipeline p;
  configure(p, LODMode::Auto);
  ASSERT_TRUE(p.computeAll().complete());
  const PipelineCounters before = p.counters();
  VolumeProperty vp = boneTF();
  vp.scalarOpacity.points[2].y = 0.3;
  p.setVolumeProperty(vp);
  const PipelineProgress first = p.step(0.0);
  const PipelineCounters after = p.counters();
  EXPECT_EQ(after.lodSelections, before.lodSelections + 1);
  EXPECT_EQ(after.laoRestarts, before.laoRestarts + 1);
  EXPECT_EQ(after.volumes, before.volumes);
  EXPECT_EQ(first.done, 1); // restarted from zero: one direction in a zero-second step
}

TEST(Pipeline, RadiusChangeRestartsLAOWithoutLODReselect) {
  Pipeline p;
  configure(p, LODMode::Auto);
  ASSERT_TRUE(p.computeAll().complete());
  const PipelineCounters before = p.counters();
  LAOParameters l = smallLAO();
  l.radius = 20.0;
  p.setParameters(l);
  ASSERT_TRUE(p.computeAll().complete());
  const PipelineCounters after = p.counters();
  EXPECT_EQ(after.lodSelections, before.lodSelections);
  EXPECT_EQ(after.laoRestarts, before.laoRestarts + 1);
  EXPECT_EQ(after.directions, before.directions + 6);
}

TEST(Pipeline, AbsorptionReselectsLODOnlyWhenSignificanceChanges) {
  Pipeline p;
  configure(p, LODMode::Auto);
  p.prepare();
  const long selections = p.counters().lodSelections;
  // Occludes only where the main TF is opaque already: same significance, no reselect.
  LAOParameters l = smallLAO();
  l.absorption.enabled = true;
  l.absorption.opacity.points = {{-1000, 0.0}, {100, 0.0}, {300, 0.2}, {1500, 0.5}};
  p.setParameters(l);
  p.prepare();
  EXPECT_EQ(p.counters().lodSelections, selections);
  // Soft tissue (about 40 HU in the phantom) now occludes: it becomes significant.
  l.absorption.opacity.points = {{-1000, 0.0}, {-200, 0.0}, {0, 0.3}, {1500, 0.5}};
  p.setParameters(l);
  p.prepare();
  EXPECT_EQ(p.counters().lodSelections, selections + 1);
}

TEST(Pipeline, ProgressiveStepsEqualComputeAll) {
  for (LODMode mode : {LODMode::Full, LODMode::Auto}) {
    Pipeline all, steps;
    configure(all, mode);
    configure(steps, mode);
    ASSERT_TRUE(all.computeAll().complete());
    int calls = 0;
    while (!steps.step(0.0).complete()) ++calls; // one direction per zero-second step
    EXPECT_EQ(calls, 5);
    const LightSnapshot a = all.light(), b = steps.light();
    ASSERT_TRUE(a.light && b.light);
    EXPECT_EQ(b.done, 6);
    EXPECT_LE(maxDifference(*a.light, *b.light), 1e-5) << "LOD mode " << static_cast<int>(mode);
  }
}

TEST(Pipeline, PartialLightIsEquationNineAfterKDirections) {
  Pipeline p;
  configure(p);
  ASSERT_EQ(p.computeAll(2).done, 2); // stops at k = 2 of K = 6
  LAOReference ref(*p.volume(), boneTF(), smallLAO());
  ref.addDirections(2);
  const LightSnapshot s = p.light();
  ASSERT_TRUE(s.light);
  EXPECT_EQ(s.done, 2);
  EXPECT_EQ(s.total, 6);
  EXPECT_LE(maxDifference(*s.light, ref.result()), 1e-5);
}

// A change during a step: the step stops, and the light of the old state is never handed out. Removing
// the guard in Pipeline::light() makes the first expectation fail (the old pass had 2 directions).
TEST(Pipeline, ChangeMidStepNeverShowsOldLight) {
  Pipeline p;
  configure(p);
  ASSERT_EQ(p.computeAll(2).done, 2);
  const std::uint64_t before = p.generation();
  LAOParameters changed = smallLAO();
  changed.radius = 5.0;
  bool changedOnce = false;
  p.setProgressCallback([&](double) {
    if (!changedOnce) p.setParameters(changed); // from inside the running step, as the UI would
    changedOnce = true;
  });
  const PipelineProgress mid = p.step(1e9);
  p.setProgressCallback({});
  EXPECT_TRUE(mid.cancelled);
  EXPECT_GT(p.generation(), before);
  EXPECT_FALSE(p.light().light) << "light of the old radius was handed out after the change";
  ASSERT_TRUE(p.computeAll().complete());
  const LightSnapshot s = p.light();
  ASSERT_TRUE(s.light);
  EXPECT_EQ(s.generation, p.generation());
  LAOReference ref(*p.volume(), boneTF(), changed);
  ref.computeAll();
  EXPECT_LE(maxDifference(*s.light, ref.result()), 1e-5);
}

TEST(Pipeline, CancelStopsARunningStep) {
  Pipeline p;
  configure(p);
  p.setProgressCallback([&](double) { p.cancel(); });
  const PipelineProgress r = p.step(1e9);
  p.setProgressCallback({});
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(r.done, r.total);
  // cancel() changes no state: the light of what was done stays valid.
  const LightSnapshot s = p.light();
  ASSERT_TRUE(s.light);
  EXPECT_EQ(s.done, r.done);
}

TEST(Pipeline, LightLODIsRefusedOnForcedGL) {
  Pipeline p;
  LODOptions lod;
  lod.mode = LODMode::Auto;
  lod.light.contrast = 0.7;
  p.setLOD(lod);
  EXPECT_THROW(p.setEngine(Engine::GL), Error);
  lod.mode = LODMode::Full;
  EXPECT_THROW(p.setLOD(lod), Error); // light LOD needs auto LOD
  EXPECT_EQ(parseEngine("gl"), Engine::GL);
  EXPECT_THROW(parseEngine("vulkan"), Error);
}

// One worker steps while this thread changes the radius several times (the viewer's pattern): every
// snapshot the worker publishes carries its generation, and the final light is that of the last radius.
TEST(Pipeline, WorkerStepsWhileAnotherThreadChangesParameters) {
  Pipeline p;
  configure(p);
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> completeFor{0}; // generation of the last complete light the worker published
  std::atomic<int> stale{0};                 // snapshots of an older generation than the pipeline's
  std::thread worker([&] {
    while (!stop) {
      const PipelineProgress r = p.step(0.01);
      const LightSnapshot s = p.light();
      if (s.light && s.generation != p.generation()) ++stale; // a change raced in: the consumer drops it
      if (s.light && r.complete()) completeFor = s.generation;
    }
  });
  LAOParameters l = smallLAO();
  for (double r : {6.0, 9.0, 15.0, 8.0}) {
    l.radius = r;
    p.setParameters(l);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::uint64_t last = p.generation();
  // Liveness, not timing: wait (up to a minute, for sanitizer builds) for the last state's complete light.
  for (int i = 0; i < 6000 && completeFor != last; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  stop = true;
  worker.join();
  EXPECT_EQ(completeFor.load(), last);
  const LightSnapshot s = p.light();
  ASSERT_TRUE(s.light);
  EXPECT_EQ(s.generation, last);
  EXPECT_EQ(s.done, s.total);
  LAOReference ref(*p.volume(), boneTF(), l);
  ref.computeAll();
  EXPECT_LE(maxDifference(*s.light, ref.result()), 1e-5);
  std::printf("snapshots that a later change made stale: %d\n", stale.load());
}

// Air beside tissue, but in no cell with opacity (so no visible cell reads it): by default it keeps light 1
// (not traced); setTraceAllVoxels traces it too: the tissue within R occludes it. lao compute's lao_traced
// key says which.
TEST(Pipeline, TraceAllVoxelsLightsAirThatNoVisibleCellReads) {
  auto ct = std::make_shared<const Volume>(test::makeVolume(test::cube(24), [](const glm::dvec3& p) {
    return glm::all(glm::greaterThan(p, glm::dvec3(3.5))) && glm::all(glm::lessThan(p, glm::dvec3(19.5)))
               ? 1000.0
               : -1000.0;
  }));
  auto besideTheCube = [&](bool all) {
    Pipeline p;
    p.setEngine(Engine::CPU);
    p.setVolume(ct);
    p.setVolumeProperty(test::stepOpacity(0.0, 100.0));
    LAOParameters l;
    l.radius = 4.0;
    l.rayFamily = RayFamily::OctahedronVertices;
    l.subdivision = 0;
    p.setParameters(l);
    p.setTraceAllVoxels(all);
    EXPECT_TRUE(p.computeAll().complete());
    EXPECT_EQ(p.tracesAllVoxels(), all);
    return p.light().light->at(12, 12, 1).x; // 3 voxels below the cube's face at z = 4
  };
  EXPECT_EQ(besideTheCube(false), 1.0f);
  const float traced = besideTheCube(true);
  EXPECT_LT(traced, 0.95f); // the ray towards +z meets the cube within R
  EXPECT_GT(traced, 0.5f);
}

// The release-data flag: once packed, the pipeline holds no reference to the CT (the caller's is the last)
// and the pyramid's data is gone, yet the LAO and the frames are those of a run without it; LAO parameters
// may still change, a reselection throws one line until a volume is set again.
TEST(Pipeline, ReleaseDataFlagFreesTheCTAndKeepsResults) {
  const auto ct = phantom();
  RenderSettings rs;
  rs.width = rs.height = 24;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, ct->geometry, Projection::Orthographic);
  Pipeline kept, released;
  for (Pipeline* p : {&kept, &released}) {
    configure(*p, LODMode::Auto);
    p->setVolume(ct);
  }
  released.setReleaseDataFlag(true);
  const std::size_t heldBefore = (kept.prepare(), kept.bytesHeld());
  const long refs = ct.use_count(); // the caller's, the kept pipeline's, one waiting in `released`
  released.prepare();
  EXPECT_EQ(ct.use_count(), refs - 1) << "the released pipeline holds no reference";
  EXPECT_EQ(released.volume(), nullptr);
  EXPECT_LT(released.bytesHeld() + ct->voxels.size() * 2, heldBefore);
  ASSERT_TRUE(kept.computeAll().complete());
  ASSERT_TRUE(released.computeAll().complete());
  EXPECT_EQ(kept.render(cam, rs).rgb, released.render(cam, rs).rgb);
  LAOParameters q = smallLAO();
  q.radius = 8.0;
  released.setParameters(q); // an LAO restart needs no CT
  ASSERT_TRUE(released.computeAll().complete());
  VolumeProperty vp = boneTF();
  vp.scalarOpacity.points.back().y = 0.5;
  released.setVolumeProperty(vp);
  try {
    released.step(1.0);
    FAIL() << "expected lao::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("released the CT"), std::string::npos) << e.what();
  }
  released.setVolume(ct);
  EXPECT_TRUE(released.computeAll().complete());
}

// The packed renderer's caches: none for a pass's first frame (a one-frame run never pays for them), made
// at the second, and left out when the memory limit has no room for them; the frames stay the same field.
TEST(Pipeline, RendererCachesComeWithTheSecondFrameWithinTheMemoryLimit) {
  Pipeline roomy, tight;
  RenderSettings rs;
  rs.width = rs.height = 24;
  for (Pipeline* p : {&roomy, &tight}) {
    configure(*p, LODMode::Auto);
    ASSERT_TRUE(p->computeAll().complete());
  }
  tight.setMemoryLimit(tight.bytesHeld()); // no room beyond what it holds
  const Camera cam = Camera::fromView(ViewPreset::Left, roomy.volume()->geometry, Projection::Orthographic);
  const std::size_t held = roomy.bytesHeld();
  const RGBImage first = roomy.render(cam, rs);
  EXPECT_EQ(roomy.bytesHeld(), held) << "the first frame makes no cache";
  const RGBImage second = roomy.render(cam, rs), tightSecond = (tight.render(cam, rs), tight.render(cam, rs));
  EXPECT_GT(roomy.bytesHeld(), held);
  EXPECT_EQ(tight.bytesHeld(), held);
  EXPECT_EQ(first.rgb, tightSecond.rgb) << "both blended per sample";
  EXPECT_GE(psnr(first, second), 40.0);
}

// lightSlices() hands out exactly the slices of light(): with auto LOD reconstructed per block row (slabs
// that cut blocks, and the last partial one, included), with full LOD copied.
TEST(Pipeline, LightSlicesAreTheSlicesOfTheLight) {
  for (LODMode mode : {LODMode::Auto, LODMode::Full}) {
    Pipeline p;
    configure(p, mode);
    ASSERT_TRUE(p.computeAll().complete());
    const LightSnapshot whole = p.light();
    ASSERT_TRUE(whole.light);
    const glm::ivec3 d = whole.light->dims();
    const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
    for (const auto& [z0, z1] : {std::pair{0, 16}, std::pair{5, 23}, std::pair{d.z - 3, d.z}}) {
      std::vector<glm::vec3> slab(plane * (z1 - z0));
      ASSERT_TRUE(p.lightSlices(z0, z1, slab.data()));
      EXPECT_TRUE(std::equal(slab.begin(), slab.end(), whole.light->voxels.begin() + plane * z0))
          << (mode == LODMode::Auto ? "auto" : "full") << ", slices " << z0 << "-" << z1;
    }
    EXPECT_THROW(p.lightSlices(3, 2, nullptr), Error);
    p.setParameters([] {
      LAOParameters q = smallLAO();
      q.radius = 7.0;
      return q;
    }());
    std::vector<glm::vec3> slab(plane);
    EXPECT_FALSE(p.lightSlices(0, 1, slab.data())) << "no light for a changed state";
  }
}

namespace {
// s with row f alone at a value inside its range other than the current one (TFs: a point moved; enums:
// the next one).
Settings changedAlone(const ParameterField& f, const Settings& s, const Geometry& g) {
  Settings t = s;
  switch (f.kind()) {
  case FieldKind::Double:
  case FieldKind::Int: {
    const Range r = fieldRange(f, t);
    const double v = numericValue(f, t);
    const double lo = std::isfinite(r.lo) ? r.lo : v - 1, hi = std::isfinite(r.hi) ? r.hi : v + 1;
    setNumericValue(f, t,
                    f.kind() == FieldKind::Int ? (v + 1 <= hi ? v + 1 : v - 1)
                                               : (v == lo ? hi : lo) * 0.5 + v * 0.5);
    if (f.isSpecial(numericValue(f, t)) || !fieldRange(f, t).contains(numericValue(f, t)))
      setNumericValue(f, t, 0.5 * (lo + hi));
    break;
  }
  case FieldKind::Bool:
    setNumericValue(f, t, numericValue(f, t) == 0.0);
    break;
  case FieldKind::Enum:
    setNumericValue(f, t, (static_cast<int>(numericValue(f, t)) + 1) % std::get<EnumRef>(f.slot).count);
    if (std::string(f.key) == "engine" && t.engine == Engine::GL) t.engine = Engine::Auto; // no GL here
    break;
  case FieldKind::Vec3:
    t.lao.weightDirection = {0.6, 0, 0.8};
    t.lao.weightBias = 0.5;
    break;
  case FieldKind::ScalarTF:
    fieldValue<ScalarFunction>(f, t).points.back().y *= 0.5;
    break;
  case FieldKind::ColorTF:
    fieldValue<ColorFunction>(f, t).points.back().rgb = {0, 1, 0};
    break;
  case FieldKind::ClipPlanes:
    t.lao.clipPlanes.push_back({g.indexToPhysical(glm::dvec3(16)), {0, 0, 1}});
    break;
  }
  if (std::string(f.key) == "weightDirection") t = s, t.lao.weightDirection = {0.6, 0, 0.8};
  return t;
}

} // namespace

// The invalidation level of every row of the field table, changed alone through setSettings() on a
// pipeline whose light is complete (auto LOD on a 32^3 phantom, CPU engine): render rows cost nothing, LAO
// rows one LAO restart and no LOD selection, LOD rows a selection and a restart, the engine its set-up, a
// selection and a restart; data rows (slice subdivision) are the front end's, which sets a new volume.
TEST(Pipeline, EachRowRestartsExactlyItsInvalidationLevel) {
  for (const ParameterField& f : parameterFields()) {
    Pipeline p;
    Settings s;
    s.lao = smallLAO();
    s.lao.emission.color.points = {{300, {1, 0.5, 0}}};
    s.lao.emission.strength.points = {{200, 0}, {400, 1}};
    s.lao.absorption.opacity.points = {{-200, 0}, {300, 0.2}};
    s.lodMode = LODMode::Auto;
    s.lodBudgetMB = 1;
    s.engine = Engine::CPU;
    p.setSettings(s);
    p.setVolume(phantom());
    p.setVolumeProperty(boneTF());
    ASSERT_TRUE(p.computeAll().complete()) << f.key;
    const PipelineCounters before = p.counters();
    const Settings t = changedAlone(f, s, p.volume()->geometry);
    ASSERT_FALSE(fieldEquals(f, s, t)) << f.key;
    p.setSettings(t);
    ASSERT_TRUE(p.computeAll().complete()) << f.key;
    const PipelineCounters after = p.counters();
    const long restarts = after.laoRestarts - before.laoRestarts,
               lods = after.lodSelections - before.lodSelections;
    switch (f.invalidates) {
    case Invalidation::Render:
    case Invalidation::Data:
      EXPECT_EQ(restarts, 0) << f.key;
      EXPECT_EQ(lods, 0) << f.key;
      break;
    case Invalidation::Region: // a region update, unless the emission and absorption TFs change what is
                               // significant: then a reselect and a restart, counted as a region restart
      EXPECT_EQ(restarts, lods) << f.key;
      EXPECT_EQ(after.regionUpdates - before.regionUpdates, 1 - lods) << f.key;
      EXPECT_EQ(after.regionRestarts - before.regionRestarts, lods) << f.key;
      break;
    case Invalidation::LAO:
      EXPECT_EQ(restarts, 1) << f.key;
      if (f.kind() != FieldKind::ScalarTF && f.kind() != FieldKind::ColorTF &&
          std::string(f.key) != "emissionEnabled" && std::string(f.key) != "absorptionEnabled") {
        EXPECT_EQ(lods, 0) << f.key;
      }
      break;
    case Invalidation::LOD:
    case Invalidation::Engine:
      EXPECT_EQ(restarts, 1) << f.key;
      EXPECT_EQ(lods, t.lodMode == LODMode::Auto ? 1 : 0) << f.key;
      break;
    }
    EXPECT_EQ(after.volumes, before.volumes) << f.key;
  }
}

// The CT's HU range is scanned once per volume, kept with it (VolumeStats.h), not per frame or step: the
// pipeline's set-up, the LAO pass and three rendered frames read the kept one; a copy scans its own.
TEST(Pipeline, TheHURangeIsScannedOncePerVolume) {
  Pipeline p;
  configure(p);
  const long before = volumeStatsScans();
  ASSERT_TRUE(p.computeAll().complete());
  RenderSettings rs;
  rs.width = rs.height = 16;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, p.volume()->geometry, Projection::Orthographic);
  for (int i = 0; i < 3; ++i) p.render(cam, rs);
  EXPECT_EQ(volumeStatsScans() - before, 0) << "setVolume scanned it; nothing after";
  const Volume copy = *p.volume();
  EXPECT_EQ(scalarRange(copy).lo, scalarRange(*p.volume()).lo);
  EXPECT_EQ(volumeStatsScans() - before, 1) << "the copy scans its own";
  Volume changed = copy;
  const HURange r = scalarRange(changed);
  changed.voxels[0] = static_cast<std::int16_t>(r.hi + 7);
  changed.modified();
  EXPECT_EQ(scalarRange(changed).hi, r.hi + 7) << "modified() drops the kept range";
  const auto h = volumeHistogram(changed);
  EXPECT_EQ(h->size(), static_cast<std::size_t>(VolumeStats::kBins));
  double total = 0;
  for (double c : *h) total += c;
  EXPECT_EQ(total, static_cast<double>(changed.voxels.size()));
  EXPECT_EQ(volumeHistogram(changed).get(), h.get()) << "kept, not recomputed";
}

// A volume read slab by slab (here from memory through the same interface as a file): the same LOD
// selection and light as the volume set whole, bit for bit; full LOD is refused in one line.
TEST(Pipeline, AStreamedVolumeLightsAsTheWholeVolume) {
  const auto ct = phantom();
  LODOptions lod;
  lod.mode = LODMode::Auto;
  lod.settings.budgetBytes = 1 << 20;
  Pipeline whole, streamed;
  for (Pipeline* p : {&whole, &streamed}) {
    p->setEngine(Engine::CPU);
    p->setLOD(lod);
    p->setVolumeProperty(boneTF());
    p->setParameters(smallLAO());
  }
  whole.setVolume(ct);
  streamed.setVolumeSource(std::make_shared<VolumeInMemory>(*ct));
  ASSERT_TRUE(whole.computeAll().complete());
  ASSERT_TRUE(streamed.computeAll().complete());
  EXPECT_EQ(streamed.volume(), nullptr);
  EXPECT_EQ(streamed.lodSelection()->level, whole.lodSelection()->level);
  EXPECT_EQ(streamed.light().light->voxels, whole.light().light->voxels);
  LODOptions full;
  streamed.setLOD(full);
  try {
    streamed.computeAll();
    ADD_FAILURE() << "full LOD on a streamed volume";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs auto LOD"), std::string::npos) << e.what();
  }
}

// Without room for the fast method's field (2 B a voxel) beside the pyramid, atlas and light, the CPU
// packed pass traces by the exact method (no field) and says so: the light agrees with the fast method's
// on the visible voxels as closely as the two methods agree (PackedLAOTests), and a clip move restarts.
TEST(Pipeline, WithoutRoomForItsFieldThePackedPassTracesExactly) {
  const auto ct = phantom(48);
  LODOptions lod;
  lod.mode = LODMode::Auto;
  lod.settings.budgetBytes = 1 << 20;
  LAOParameters p = smallLAO();
  p.clipPlanes = {{{0, 0, 0}, {0, 0, 1}}};
  Pipeline fast, exact;
  for (Pipeline* pl : {&fast, &exact}) {
    pl->setEngine(Engine::CPU);
    pl->setLOD(lod);
    pl->setVolume(ct);
    pl->setVolumeProperty(boneTF());
    pl->setParameters(p);
  }
  exact.setMemoryLimit(1); // no room at all: the renderer makes no caches either
  ASSERT_TRUE(fast.computeAll().complete());
  ASSERT_TRUE(exact.computeAll().complete());
  EXPECT_EQ(fast.passMethod(), "");
  EXPECT_NE(exact.passMethod().find("exact method"), std::string::npos) << exact.passMethod();
  const std::vector<std::uint8_t> seen = visibleVoxels(*ct, boneTF());
  const LightVolume &a = *fast.light().light, &b = *exact.light().light;
  double worst = 0.0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const bool kept = ct->geometry.indexToPhysical(glm::dvec3(i % 48, i / 48 % 48, i / 2304)).z >= 0.0;
    if (!seen[i] || !kept) continue;
    ++compared;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, static_cast<double>(std::abs(a.voxels[i][c] - b.voxels[i][c])));
  }
  EXPECT_GT(compared, 1000u);
  EXPECT_LT(worst, 2e-2);
  p.clipPlanes[0].origin.z += 5;
  const PipelineCounters c0 = exact.counters();
  exact.setParameters(p);
  ASSERT_TRUE(exact.computeAll().complete());
  EXPECT_EQ(exact.counters().regionRestarts, c0.regionRestarts + 1);
  EXPECT_NE(exact.regionRestartReason().find("fast method"), std::string::npos)
      << exact.regionRestartReason();
}

namespace {
// The head phantom made slice by slab on demand: a volume that is never held whole.
class PhantomSource final : public VolumeSource {
public:
  explicit PhantomSource(int n) : g_(headPhantomGeometry(glm::ivec3(n))) {}
  const Geometry& geometry() const override { return g_; }
  void readSlices(int z0, int z1, std::int16_t* out) const override { headPhantomSlices(g_, z0, z1, out); }
  std::string describe() const override { return "the phantom made slab by slab"; }

private:
  Geometry g_;
};

long peakRSSKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss; // KiB on Linux
}
} // namespace

// A 320^3 volume (62.5 MiB as int16) read slab by slab with a 96 MiB limit: this test process's peak RSS
// stays under it (the whole volume, its pyramid and the fast method's field would need about 150 MiB).
TEST(Pipeline, AStreamedRunStaysWithinItsMemoryLimit) {
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a sanitizer build: its shadow memory is part of the peak RSS this test measures";
#endif
  const std::size_t limit = std::size_t(96) << 20;
  LODOptions lod;
  lod.mode = LODMode::Auto;
  lod.settings.budgetBytes = 8 << 20;
  Pipeline p;
  p.setEngine(Engine::CPU);
  p.setLOD(lod);
  p.setMemoryLimit(limit);
  p.setReleaseDataFlag(true);
  p.setVolumeSource(std::make_shared<PhantomSource>(320));
  p.setVolumeProperty(boneTF());
  p.setParameters(smallLAO());
  ASSERT_TRUE(p.computeAll().complete());
  std::vector<glm::vec3> slab(static_cast<std::size_t>(320) * 320 * 16);
  for (int z = 0; z < 320; z += 16) ASSERT_TRUE(p.lightSlices(z, z + 16, slab.data())); // as lao compute
  EXPECT_NE(p.passMethod().find("exact method"), std::string::npos) << p.passMethod();
  const long peak = peakRSSKiB();
  std::printf("peak RSS %.1f MiB of a %.0f MiB limit\n", peak / 1024.0, limit / 1048576.0);
  EXPECT_LT(static_cast<std::size_t>(peak) * 1024, limit);
}
