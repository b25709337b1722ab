#pragma once
// lao::Pipeline: the one object every front end drives (the `lao` CLI, the viewer, the Slicer logic). It owns
// the CT, the main TF, the LAO parameters, the multiresolution settings and the engine, and knows what each
// change invalidates (docs/ARCHITECTURE.md, "The pipeline"):
//   camera                      -> render only (no LAO work; the pipeline is not even told)
//   main TF with auto LOD       -> LOD reselect + LAO restart
//   other LAO parameter         -> LAO restart
//   clip planes / clip mode     -> region update: only the points within reach of the change are re-lit
//   emission and absorption TF  -> region update (LOD reselect when they change what is significant)
//   main TF with full LOD       -> region update
//   LOD settings, engine        -> LOD reselect + LAO restart
//   data (a new volume)         -> everything
// Re-lighting a region (docs/METHOD.md): a pass that can (the CPU full-resolution one) takes the new state,
// and its points within reach of the change restart from zero directions and replay the pass's own direction
// steps, first in each step(); the light elsewhere stays. It equals a full pass of the new state bit for bit.
// A change while one is queued merges the regions. Other passes restart (counted, with the reason).
// Progressive LAO (Eq. 9): step(seconds) runs as many ray directions as fit and reports k of K; whatever
// step() has published is a usable partial result.
//
// Thread rules. Two roles:
//  - any thread (the UI): the set*() calls, cancel(), generation(), counters(), the state getters. A set*()
//    records the change, bumps generation() and cancels a running step; it never computes.
//  - the worker thread (one at a time; the CLI's main thread, the viewer's worker): step(), light(),
//    render() and the engine getters. Changes take effect at the next step(). GL engines make their own
//    headless context current on this thread.
// A change made between or during steps never lets light computed for the old state be shown: light()
// returns nothing when the state changed after the light was computed, and every LightSnapshot carries
// the generation it belongs to, so a consumer on another thread compares it with generation().
#include "LAOCore/Camera.h"
#include "LAOCore/Classification.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LODSelection.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/Settings.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"
#include "LAOCore/VolumeSource.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace lao {

// What the pipeline did, counted since construction; each counter moves only at its invalidation level.
struct PipelineCounters {
  long volumes = 0;        // data changes applied (pyramid and everything below rebuilt)
  long lodSelections = 0;  // LODs selected and packed
  long laoRestarts = 0;    // LAO passes started from zero directions
  long directions = 0;     // LAO ray directions computed (Eq. 9 steps)
  long renders = 0;        // frames rendered by render()
  long regionUpdates = 0;  // TF or clip changes re-lit as a region (not counted in laoRestarts)
  long regionPoints = 0;   // points those region updates queued for re-tracing
  long regionRestarts = 0; // TF or clip changes the pass could not re-light as a region: full restarts
                           // (also in laoRestarts; regionRestartReason() says why)
};

struct PipelineProgress {
  int done = 0;           // k: directions in the current light
  int total = 0;          // K: directions of the ray set
  bool cancelled = false; // the step stopped early: a change or cancel()
  int relightLeft = 0;    // direction steps a region update still replays on its points (0: none)
  double relighting = 0;  // the fraction of the pass's points that region update re-lights
  bool complete() const { return total > 0 && done >= total && relightLeft == 0; }
};

// The incident light (RGB, on the CT grid) of the state `generation` after `done` of `total` directions.
struct LightSnapshot {
  std::shared_ptr<const LightVolume> light; // null: no light for the current state yet
  int done = 0, total = 0;
  std::uint64_t generation = 0;
};

class Pipeline {
public:
  Pipeline();
  ~Pipeline(); // on the worker thread (GL objects are released there)
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // ---- any thread ----
  void setVolume(std::shared_ptr<const Volume> ct);
  // A volume read slab by slab, never held whole (volumes beyond memory; LAOIO's openVolumeSource): the
  // block pyramid is built from it in one pass and the packed volume reads its full-resolution blocks
  // from it. Needs auto LOD (a step with full LOD throws lao::Error saying so); volume() stays null.
  void setVolumeSource(std::shared_ptr<const VolumeSource> source);
  void setVolumeProperty(const VolumeProperty& vp); // validated (throws lao::Error)
  void setParameters(const LAOParameters& p);       // validated (throws lao::Error)
  void setLOD(const LODOptions& lod);               // validated; light LOD needs auto LOD
  void setEngine(Engine e);
  // All of them at once, each changed row at the invalidation level the field table gives it (rendering
  // rows: none; they are render()'s). The three above are this with one part changed. Validated (throws).
  // The memory row is the front end's: it refuses volumes by it and passes it to setMemoryLimit().
  void setSettings(const Settings& s);
  Settings settings() const;         // the LAO, LOD and engine rows as set (the others at their defaults)
  void setThreads(unsigned threads); // 0 = all cores
  // Full LOD, CPU engine: also trace the voxels no visible cell reads (by default they keep light 1, as
  // nothing drawn samples them). LAO restart. The GL full pass and the packed passes ignore it.
  void setTraceAllVoxels(bool all);
  // Batch runs (as ITK's and VTK's ReleaseDataFlag): with auto LOD, once the LOD is selected and packed, the
  // pipeline drops its reference to the CT and the block pyramid's data, so a caller that holds no other
  // reference frees 2.8 B a voxel before the LAO pass. Nothing can be reselected after that: a change that
  // needs it (main TF, LOD, engine) makes the next step throw lao::Error until setVolume() is called again.
  void setReleaseDataFlag(bool release);
  // The most the pipeline's buffers may take with the packed renderer's caches (bytes; default: no limit):
  // a cache without room is not made, and its field is blended per sample instead (PackedRenderer).
  void setMemoryLimit(std::size_t bytes);
  // Called on the worker thread with the fraction of the current step's work done (a progress bar).
  void setProgressCallback(std::function<void(double)> f);
  void cancel(); // stops a running step within one work chunk; the light stays at its last full step
  std::uint64_t generation() const;
  PipelineCounters counters() const;
  std::shared_ptr<const Volume> volume() const;
  HURange range() const; // the volume's HU range (a streamed one's once its pyramid is built)
  VolumeProperty volumeProperty() const;
  LAOParameters parameters() const;
  LODOptions lod() const;

  // ---- the worker thread ----
  // Applies pending changes, then runs directions for about `seconds` (at least one while any remain),
  // stopping at maxDirections in all (0: the whole ray set). Throws lao::Error (no volume) or
  // lao::EnvironmentError (engine gl forced and the GL fails: no device, no context, a shader that does not
  // compile, out of GPU memory, a volume above the largest 3D texture; engine auto falls back to the CPU).
  PipelineProgress step(double seconds, int maxDirections = 0);
  // Applies pending changes (engine, LOD selection) and traces nothing; on GL it builds the LAO pass (its
  // shaders), so engine() and engineReason() are final after it, GL fallbacks included.
  void prepare();
  // A step that begins a region update returns at once (its points at zero directions), so a front end
  // shows the new state's light without waiting; computeAll() goes on to the end.
  PipelineProgress computeAll(int maxDirections = 0) {
    PipelineProgress p;
    do p = step(1e30, maxDirections);
    while (p.relightLeft > 0 && !p.cancelled);
    return p;
  }
  LightSnapshot light(); // empty when the state changed since the light was computed
  // The grid light() hands out: displayGrid(CT grid, step) (DisplayVolume.h), so a VTK view within a
  // memory limit never receives (or holds) the light of every voxel; 1 (default): the CT's own grid. With
  // auto LOD the coarser light is read slice by slice from the pass (lightSlices), never whole.
  void setLightStep(int step);
  // Slices [z0, z1) of that light into out (x fastest), false when light() would be empty. With auto LOD
  // only those slices are reconstructed, so a caller writing slab by slab never holds the whole grid.
  bool lightSlices(int z0, int z1, glm::vec3* out);
  // One frame of the project's own ray caster (CPU or GL, as the engine): LAO light as it stands.
  RGBImage render(const Camera& camera, const RenderSettings& settings, RenderStats* stats = nullptr);
  int directionCount();  // K of the current ray set (applies pending changes, builds the pass)
  Engine engine() const; // resolved: CPU or GL (after the first step)
  const std::string& engineReason() const;        // why that engine, in words
  std::string renderer() const;                   // "CPU" or the GL renderer string
  const LODSelection* lodSelection() const;       // null with full LOD
  double raySamples() const;                      // samples of the current LAO pass so far (statistics)
  bool tracesAllVoxels() const;                   // the light holds a traced value at every voxel
  std::size_t pointsTraced() const;               // voxels or atlas points the LAO pass lights
  const std::string& regionRestartReason() const; // why the last TF or clip change restarted the pass
  std::string passMethod() const; // how the pass traces when not its usual way ("exact method: ..."), or ""
  // Any thread: the current pass re-lights a TF or clip change as a region (so a front end may keep the
  // light it shows until the new state's arrives); false before the first pass, with light LOD and with the
  // exact method.
  bool relightsRegions() const { return relightsRegions_; }
  std::size_t bytesHeld() const; // the CT (while held), pyramid, atlas, packed light and renderer caches

private:
  struct State;
  struct Work;
  // kDirtyRegionLOD: a change of the region level that the LOD selection reads (auto LOD), so it restarts.
  enum Dirty : unsigned {
    kDirtyLAO = 1,
    kDirtyLOD = 2,
    kDirtyData = 4,
    kDirtyEngine = 8,
    kDirtyRegion = 16,
    kDirtyRegionLOD = 32
  };
  void markDirty(unsigned level); // with mutex_ held
  void sync();                    // the worker's apply step (pending changes stay pending if it throws)
  void apply(unsigned* taken);
  bool relight(const State& s); // a region update of the pass (true), or false: restart it
  void ensurePass();            // the LAO pass of the applied state, at 0 directions when new
  void releaseData(State& s);
  void streamedRange(const State& s);
  std::size_t wantedMemoryLimit() const;
  mutable std::mutex mutex_;
  std::unique_ptr<State> wanted_; // what the set*() calls asked for (mutex_)
  unsigned dirty_ = kDirtyData | kDirtyEngine;
  std::uint64_t generation_ = 1;
  PipelineCounters counters_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> relightsRegions_{false};
  std::atomic<int> lightStep_{1};
  std::unique_ptr<Work> work_; // the worker's state: data, LOD, LAO pass, engine
};

} // namespace lao
