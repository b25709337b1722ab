// lao::PipelineWorker: the worker thread the viewer and the 3D Slicer logic share. A change during a step
// restarts it and never publishes light of the old state; a published light is packed for the VTK view
// with the CT and clip planes of its own state; cancel and destruction while running return promptly;
// errors are one line in the status. CPU engine; these suites also run under ThreadSanitizer
// (-DLAO_SANITIZE=thread, README).
#include "LAOCore/Classification.h"
#include "LAOCore/DisplayVolume.h"
#include "LAOCore/Error.h"
#include "LAOCore/Phantom.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOPipeline/PipelineWorker.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

using namespace lao;

namespace {
LAOParameters smallLAO(int subdivision = 0) {
  LAOParameters p;
  p.radius = 12.0;
  p.rayFamily = RayFamily::OctahedronVertices;
  p.subdivision = subdivision; // 6 rays at 0: several quick steps
  return p;
}

void configure(Pipeline& p, int n = 32, int subdivision = 0) {
  p.setEngine(Engine::CPU);
  p.setThreads(1);
  p.setVolume(std::make_shared<const Volume>(makeHeadPhantom(n)));
  p.setVolumeProperty(test::boneTF());
  p.setParameters(smallLAO(subdivision));
}

// Waits (polling take(), as the Slicer logic's timer does) until the worker is idle with a complete light
// of the pipeline's current state; returns the last light taken.
PublishedLight untilComplete(PipelineWorker& w, Pipeline& p, PublishedLight last = {},
                             double timeout = 120.0) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout) {
    w.wait(0.5);
    PublishedLight l = w.take();
    if (l.snapshot.light) last = std::move(l);
    if (w.idle() && last.snapshot.light && last.snapshot.generation == p.generation() &&
        last.snapshot.done == last.snapshot.total)
      return last;
  }
  ADD_FAILURE() << "the worker did not finish within " << timeout << " s";
  return last;
}
} // namespace

TEST(PipelineWorker, PublishesTheCompleteLightPackedForTheView) {
  Pipeline p;
  configure(p);
  PipelineWorker w(p, 0.05);
  DisplayOptions d;
  w.setDisplay(d);
  std::atomic<int> published{0}, progress{0};
  PipelineWorker::Callbacks c;
  c.published = [&] { ++published; };
  c.progress = [&](int, int) { ++progress; };
  w.setCallbacks(c);
  w.start();
  w.wake();
  const PublishedLight l = untilComplete(w, p);
  ASSERT_TRUE(l.snapshot.light);
  EXPECT_EQ(l.snapshot.total, 6);
  EXPECT_GE(published.load(), 1);
  EXPECT_GE(progress.load(), 1);
  // The display volume is the same light, 4 components, on the CT grid.
  ASSERT_FALSE(l.display.empty());
  EXPECT_EQ(l.display.components, 4);
  const std::shared_ptr<const Volume> ct = p.volume();
  ASSERT_EQ(l.display.data->size(), 4 * ct->voxels.size());
  for (std::size_t i = 0; i < ct->voxels.size(); i += 97) {
    EXPECT_EQ((*l.display.data)[4 * i], ct->voxels[i]);
    EXPECT_NEAR((*l.display.data)[4 * i + 1] * l.display.unit / 32767.0, l.snapshot.light->voxels[i].x,
                l.display.unit / 32767.0);
  }
  const PipelineWorkerStatus s = w.status();
  EXPECT_TRUE(s.idle);
  EXPECT_EQ(s.done, 6);
  EXPECT_TRUE(s.error.empty());
  EXPECT_EQ(s.lod, "full resolution");
}

// A display step (a view within a memory limit): the light arrives on every 2nd voxel, equal to the full
// grid's light there (full and auto LOD: auto reads those slices from the packed pass), with the HU
// filtered by the tent.
TEST(PipelineWorker, ADisplayStepPublishesTheLightOfEverySecondVoxel) {
  for (LODMode mode : {LODMode::Full, LODMode::Auto}) {
    Pipeline p;
    configure(p, 33);
    LODOptions lod;
    lod.mode = mode;
    p.setLOD(lod);
    const LightSnapshot full = p.computeAll().complete() ? p.light() : LightSnapshot{};
    ASSERT_TRUE(full.light);
    PipelineWorker w(p, 0.05);
    DisplayOptions d;
    d.step = 2;
    w.setDisplay(d);
    w.start();
    w.wake();
    const PublishedLight l = untilComplete(w, p);
    ASSERT_TRUE(l.snapshot.light);
    const std::shared_ptr<const Volume> ct = p.volume();
    const Geometry g = displayGrid(ct->geometry, 2);
    ASSERT_EQ(g.dims, glm::ivec3(17)); // 33 voxels: 0, 2, ..., 32
    EXPECT_DOUBLE_EQ(g.spacing.x, 2.0 * ct->geometry.spacing.x);
    ASSERT_TRUE(l.snapshot.light->geometry.sameGrid(g, 1e-12));
    int differ = 0;
    for (int k = 0; k < 17; ++k)
      for (int j = 0; j < 17; ++j)
        for (int i = 0; i < 17; ++i)
          differ += l.snapshot.light->at(i, j, k) != full.light->at(2 * i, 2 * j, 2 * k);
    EXPECT_EQ(differ, 0) << (mode == LODMode::Auto ? "auto" : "full") << " LOD";
    ASSERT_EQ(l.display.data->size(), 4 * g.voxelCount());
    const std::shared_ptr<const std::vector<std::int16_t>> hu = displayHU(*ct, 2);
    for (std::size_t i = 0; i < g.voxelCount(); i += 13) EXPECT_EQ((*l.display.data)[4 * i], (*hu)[i]);
  }
}

// The display grid's HU: the tent keeps a linear ramp exactly and a 1-voxel plane between two samples
// (point sampling would lose it) at a quarter of its contrast on both sides.
TEST(DisplayVolume, TheDisplayGridsHUKeepRampsAndThinPlanes) {
  Geometry g;
  g.dims = {9, 9, 9};
  Volume ramp(g), plane(g, -1000);
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) {
        ramp.at(i, j, k) = static_cast<std::int16_t>(10 * i + 3 * j - 7 * k);
        if (i == 3) plane.at(i, j, k) = 1000;
      }
  const auto r = displayHU(ramp, 2), q = displayHU(plane, 2);
  const Geometry d = displayGrid(g, 2);
  ASSERT_EQ(d.dims, glm::ivec3(5));
  for (int k = 1; k < 4; ++k) // inside (the edges renormalise a cut tent)
    for (int j = 1; j < 4; ++j)
      for (int i = 1; i < 4; ++i)
        EXPECT_EQ((*r)[(k * 5 + j) * 5 + i], 20 * i + 6 * j - 14 * k) << i << j << k;
  EXPECT_EQ((*q)[(2 * 5 + 2) * 5 + 1], -500); // display x 1 = voxel 2: 3/4 of -1000 and 1/4 of 1000
  EXPECT_EQ((*q)[(2 * 5 + 2) * 5 + 2], -500); // display x 2 = voxel 4: the same, on the other side
  EXPECT_EQ((*q)[(2 * 5 + 2) * 5 + 3], -1000);
  EXPECT_EQ(displayHU(ramp, 2), r) << "kept with the volume";
}

// A change while a step runs: the step is cancelled, the pipeline restarts once, and no light of the old
// state is ever taken after the change.
TEST(PipelineWorker, AChangeDuringAStepRestartsAndNeverPublishesOldLight) {
  Pipeline p;
  configure(p, 48, 1); // 18 rays: long enough to change it mid-pass
  PipelineWorker w(p, 0.02);
  w.start();
  w.wake();
  while (w.status().done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const PipelineCounters before = p.counters();
  VolumeProperty vp = test::boneTF();
  vp.scalarOpacity.points[2].y = 0.3; // a TF edit
  p.setVolumeProperty(vp);
  const std::uint64_t changed = p.generation();
  w.wake();
  PublishedLight last;
  for (int i = 0; i < 200; ++i) { // every light taken from now on belongs to the new state
    PublishedLight l = w.take();
    if (l.snapshot.light) {
      EXPECT_EQ(l.snapshot.generation, changed);
      last = std::move(l);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const PublishedLight done = untilComplete(w, p, std::move(last));
  EXPECT_EQ(done.snapshot.generation, changed);
  // Full LOD on the CPU: the TF edit re-lights the region it reaches, once, instead of a restart.
  EXPECT_EQ(p.counters().laoRestarts, before.laoRestarts);
  EXPECT_EQ(p.counters().regionUpdates, before.regionUpdates + 1);
}

TEST(PipelineWorker, DestructionWhileRunningReturnsPromptly) {
  Pipeline p;
  configure(p, 64, 2); // 66 rays on 64^3: many seconds of work
  const auto t0 = std::chrono::steady_clock::now();
  {
    PipelineWorker w(p, 5.0);
    w.start();
    w.wake();
    while (w.idle()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } // cancels the running step and joins
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 4.0) << "the step was not cancelled";
  EXPECT_LT(p.counters().directions, 66);
}

TEST(PipelineWorker, AFailedStepIsOneLineAndWaitsForTheNextChange) {
  Pipeline p; // no volume: the step throws
  PipelineWorker w(p, 0.05);
  std::atomic<int> failed{0};
  PipelineWorker::Callbacks c;
  c.failed = [&](const std::string&) { ++failed; };
  w.setCallbacks(c);
  w.start();
  w.wake();
  ASSERT_TRUE(w.wait(10.0));
  for (int i = 0; i < 1000 && !w.idle(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const PipelineWorkerStatus s = w.status();
  EXPECT_TRUE(s.idle);
  EXPECT_NE(s.error.find("no volume"), std::string::npos) << s.error;
  EXPECT_EQ(s.error.find('\n'), std::string::npos);
  EXPECT_EQ(failed.load(), 1);
  configure(p); // the next change: it computes again
  w.wake();
  EXPECT_TRUE(untilComplete(w, p).snapshot.light);
  EXPECT_TRUE(w.status().error.empty());
}

// With mask clipping (3D Slicer's view), the voxels the clip planes remove hold the lowest HU and no light.
TEST(PipelineWorker, MasksClippedVoxelsWithThePlanesOfItsOwnState) {
  Pipeline p;
  configure(p);
  LAOParameters lp = smallLAO();
  const Geometry& g = p.volume()->geometry;
  const glm::dvec3 centre = g.indexToPhysical(glm::dvec3(g.dims - 1) * 0.5);
  lp.clipPlanes = {{centre, {1, 0, 0}}}; // keeps x >= centre
  p.setParameters(lp);
  PipelineWorker w(p, 0.05);
  DisplayOptions d;
  d.maskClipped = true;
  w.setDisplay(d);
  w.start();
  w.wake();
  const PublishedLight l = untilComplete(w, p);
  ASSERT_FALSE(l.display.empty());
  const short air = static_cast<short>(scalarRange(*p.volume()).lo);
  const std::vector<short>& v = *l.display.data;
  long removed = 0, kept = 0;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const std::size_t at = 4 * p.volume()->index(i, j, k);
        if (g.indexToPhysical(glm::dvec3(i, j, k)).x < centre.x - 1e-6) {
          ++removed;
          EXPECT_EQ(v[at], air);
          EXPECT_EQ(v[at + 1] + v[at + 2] + v[at + 3], 0);
        } else if (v[at] == p.volume()->voxels[at / 4]) {
          ++kept;
        }
      }
  EXPECT_GT(removed, 0);
  EXPECT_EQ(kept + removed, static_cast<long>(p.volume()->voxels.size()));
}

// A job hands the volume to the pipeline on the worker (as the Slicer logic does): it runs before the next
// step, the status counts it, and one that throws is reported as a failed step is.
TEST(PipelineWorker, EnqueuedJobsRunOnTheWorkerBeforeItsStep) {
  Pipeline p;
  PipelineWorker w(p, 0.05);
  w.start();
  std::thread::id ran;
  w.enqueue([&] {
    ran = std::this_thread::get_id();
    configure(p);
  });
  const PublishedLight l = untilComplete(w, p);
  EXPECT_NE(ran, std::this_thread::get_id());
  EXPECT_TRUE(l.snapshot.light);
  EXPECT_EQ(w.status().jobsDone, 1u);
  w.enqueue([] { throw Error("the volume cannot be prepared"); });
  for (int i = 0; i < 5000 && w.status().jobsDone < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(w.wait(10.0));
  EXPECT_EQ(w.status().jobsDone, 2u);
  EXPECT_EQ(w.status().error, "the volume cannot be prepared");
}
