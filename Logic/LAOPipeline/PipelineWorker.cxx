#include "LAOPipeline/PipelineWorker.h"

#include "LAOCore/Error.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace lao {

PipelineWorker::PipelineWorker(Pipeline& pipeline, double stepSeconds)
    : pipeline_(pipeline), stepSeconds_(stepSeconds) {}

PipelineWorker::~PipelineWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  pipeline_.cancel();
  wakeCv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PipelineWorker::setDisplay(const DisplayOptions& options) {
  pipeline_.setLightStep(options.step); // the light arrives on the display grid
  std::lock_guard<std::mutex> lock(mutex_);
  display_ = options;
}
void PipelineWorker::setCallbacks(Callbacks callbacks) {
  callbacks_ = std::move(callbacks);
}

// After the callbacks are set: none is changed while the thread can call it.
void PipelineWorker::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void PipelineWorker::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_ = true;
    status_.idle = false;
  }
  wakeCv_.notify_all();
}

void PipelineWorker::enqueue(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
    status_.idle = false;
  }
  wakeCv_.notify_all();
}

bool PipelineWorker::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_.idle && !wake_ && jobs_.empty();
}

PublishedLight PipelineWorker::take() {
  PublishedLight p;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    p = std::exchange(mailbox_, PublishedLight{});
  }
  // Published before a change the caller has made since: never handed out (Pipeline.h's guard).
  if (p.snapshot.light && p.snapshot.generation != pipeline_.generation()) return {};
  return p;
}

PipelineWorkerStatus PipelineWorker::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

bool PipelineWorker::wait(double seconds) {
  std::unique_lock<std::mutex> lock(mutex_);
  return doneCv_.wait_for(lock, std::chrono::duration<double>(seconds), [&] {
    return mailbox_.snapshot.light || (status_.idle && !wake_ && jobs_.empty()) || stop_;
  });
}

void PipelineWorker::publish() {
  // The inputs before light(): a change after them empties light() (Pipeline.h's guard), so a published
  // light always matches the CT and clip planes it is packed with.
  const std::shared_ptr<const Volume> ct = pipeline_.volume();
  const LAOParameters clipping = pipeline_.parameters();
  PublishedLight p{pipeline_.light(), {}};
  if (!p.snapshot.light) return;
  // Woken without a change (a scene event that changed nothing): the same light is not packed again.
  if (p.snapshot.generation == published_.first && p.snapshot.done == published_.second) return;
  published_ = {p.snapshot.generation, p.snapshot.done};
  std::optional<DisplayOptions> display;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    display = display_;
  }
  if (display) { // light of another grid (a step or volume changing meanwhile) is not shown
    if (!ct || !p.snapshot.light->geometry.sameGrid(displayGrid(ct->geometry, display->step), 1e-4)) return;
    p.display = packDisplayVolume(*ct, p.snapshot.light.get(), 1.0f, *display, clipping);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    mailbox_ = std::move(p); // an untaken older light is dropped here
  }
  doneCv_.notify_all();
  if (callbacks_.published) callbacks_.published();
}

void PipelineWorker::stepOnce(bool* complete) {
  const std::uint64_t generation = pipeline_.generation();
  std::string error;
  PipelineProgress p;
  try {
    p = pipeline_.step(std::max(stepSeconds_, 3.0 * publishSeconds_));
    *complete = p.complete() && !p.cancelled;
    const auto t0 = std::chrono::steady_clock::now();
    publish();
    publishSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } catch (const std::exception& e) { // lao::Error, EnvironmentError, or a bad_alloc of a large volume
    *complete = true;                 // nothing to do until the next change
    error = e.what();
  }
  PipelineWorkerStatus s;
  s.generation = generation;
  s.error = error;
  if (error.empty()) {
    s.done = p.done, s.total = p.total;
    s.relighting = p.relightLeft > 0 ? std::max(p.relighting, 1e-9) : 0.0;
    s.engine = pipeline_.engineReason();
    const LODSelection* sel = pipeline_.lodSelection();
    s.lod = sel ? cat("auto LOD: ",
                      static_cast<int>(std::lround(100.0 * sel->histogram[0] /
                                                   std::max<std::size_t>(1, sel->level.size()))),
                      "% of the blocks at full resolution, data ", std::lround(sel->reduction * 10) / 10.0,
                      "x smaller (", sel->bytes >> 20, " MiB)")
                : std::string("full resolution");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.idle = false;
    s.jobsDone = status_.jobsDone;
    status_ = s;
  }
  if (!error.empty()) {
    if (callbacks_.failed) callbacks_.failed(error);
    return;
  }
  if (callbacks_.progress) callbacks_.progress(p.done, p.total);
  if (callbacks_.stepped) callbacks_.stepped();
}

bool PipelineWorker::runJobs(std::vector<std::function<void()>>& jobs) {
  for (std::function<void()>& job : jobs) {
    std::string error;
    try {
      job();
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++status_.jobsDone;
    if (!error.empty()) {
      status_.error = error;
      status_.generation = pipeline_.generation();
    }
    if (!error.empty()) return false;
  }
  return true;
}

void PipelineWorker::run() {
  bool complete = true;
  for (;;) {
    std::vector<std::function<void()>> jobs;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (complete && !wake_ && jobs_.empty()) {
        status_.idle = true;
        doneCv_.notify_all();
      }
      wakeCv_.wait(lock, [&] { return stop_ || wake_ || !complete || !jobs_.empty(); });
      if (stop_) return;
      jobs.swap(jobs_);
      wake_ = false;
      status_.idle = false;
    }
    if (!runJobs(jobs)) {
      complete = true; // nothing to do until the next change
      if (callbacks_.failed) callbacks_.failed(status().error);
      continue;
    }
    stepOnce(&complete);
  }
}

} // namespace lao
