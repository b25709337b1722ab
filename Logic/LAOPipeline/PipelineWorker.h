#pragma once
// lao::PipelineWorker: the thread that steps a lao::Pipeline while a UI thread edits it (Pipeline.h's
// thread rules), shared by the viewer and the 3D Slicer logic. No Qt: front ends hear of it through
// callbacks (run on the worker thread; the viewer turns them into queued signals) or poll take().
//
// The UI thread calls the pipeline's set*() and then wake(); the worker applies the change at its next
// step, runs directions for about stepSeconds, and publishes the light: the pipeline's snapshot and, when
// display options are set, the same light packed for VTK's ray caster (DisplayVolume.h), made here so the
// UI thread only swaps buffers. The mailbox has one slot: a newer light replaces one not yet taken. The
// worker sleeps while the light of the current state is complete or the pipeline failed, until wake().
// Publishing costs time on large volumes (the light on the grid, its packing): a step lasts at least 3x the
// last publish, so publishing takes at most a quarter of the worker's time.
#include "LAOCore/DisplayVolume.h"
#include "LAOPipeline/Pipeline.h"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace lao {

struct PublishedLight {
  LightSnapshot snapshot; // its generation and k of K (snapshot.light: null when nothing was waiting)
  DisplayVolume display;  // empty without display options
};

struct PipelineWorkerStatus {
  int done = 0, total = 0;      // k of K of the last step (total 0 before the first)
  double relighting = 0.0;      // a region update in progress: the fraction of the points it re-lights
  bool idle = true;             // asleep: the light of the current state complete, or the pipeline failed
  std::string error;            // the pipeline's line when the last step threw, else empty
  std::string engine;           // why this engine (Pipeline::engineReason), after a step
  std::string lod;              // what auto LOD chose, in words ("full resolution" without it)
  std::uint64_t generation = 0; // the pipeline state these refer to
  std::uint64_t jobsDone = 0;   // enqueue()d jobs run so far
};

class PipelineWorker {
public:
  struct Callbacks {                                   // on the worker thread
    std::function<void()> published;                   // take() has a light
    std::function<void(int done, int total)> progress; // after each step
    std::function<void(const std::string&)> failed;    // the step threw: one line
    std::function<void()> stepped;                     // status() has the new engine and LOD lines
  };

  explicit PipelineWorker(Pipeline& pipeline, double stepSeconds = 0.25);
  ~PipelineWorker(); // cancels a running step and joins
  PipelineWorker(const PipelineWorker&) = delete;
  PipelineWorker& operator=(const PipelineWorker&) = delete;

  // Before start(): what the light is packed into, and who hears of it.
  void setDisplay(const DisplayOptions& options);
  void setCallbacks(Callbacks callbacks);
  void start();

  // ---- any thread ----
  void wake(); // after a change to the pipeline: compute again
  // Runs `job` on the worker thread before its next step (then steps): work a change needs that is too long
  // for a UI thread, e.g. preparing a volume and handing it to the pipeline. A job that throws is reported
  // in the status as a failed step is. Jobs run in the order they were enqueued.
  void enqueue(std::function<void()> job);
  bool idle() const; // asleep, with nothing pending
  // The newest published light, once; empty when none is waiting or it belongs to an older state.
  PublishedLight take();
  PipelineWorkerStatus status() const;
  // Blocks until a light was published since the last take(), the worker is idle, or `seconds` passed;
  // true unless it timed out.
  bool wait(double seconds);

private:
  void run();
  bool runJobs(std::vector<std::function<void()>>& jobs); // false when one threw (the status says it)
  void stepOnce(bool* complete);
  void publish();
  Pipeline& pipeline_;
  double stepSeconds_;
  std::optional<DisplayOptions> display_;
  Callbacks callbacks_;
  mutable std::mutex mutex_;
  std::condition_variable wakeCv_, doneCv_;
  bool wake_ = false, stop_ = false;
  PublishedLight mailbox_;
  PipelineWorkerStatus status_;
  std::pair<std::uint64_t, int> published_{0, -1}; // generation and k of the last light published (worker)
  std::vector<std::function<void()>> jobs_;
  double publishSeconds_ = 0.0; // what the last publish took (worker): steps are at least 3x as long
  std::thread thread_;
};

} // namespace lao
