#include "LAOWorker.h"

#include "Error.h"

#include <algorithm>
#include <utility>

namespace lao::viewer {

LAOWorker::LAOWorker(Pipeline& pipeline, double stepSeconds)
    : pipeline_(pipeline), stepSeconds_(stepSeconds) {}

void LAOWorker::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

LAOWorker::~LAOWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  pipeline_.cancel();
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LAOWorker::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_ = true;
    idle_ = false;
  }
  cv_.notify_all();
}

bool LAOWorker::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return idle_ && !wake_;
}

ReadyLight LAOWorker::takeLight() {
  std::lock_guard<std::mutex> lock(mailboxMutex_);
  return std::exchange(mailbox_, ReadyLight{});
}

void LAOWorker::publish(int total) {
  const std::shared_ptr<const Volume> ct = pipeline_.volume(); // before light(): see Pipeline.h's guard
  const LightSnapshot s = pipeline_.light();
  emit progress(s.light ? s.done : 0, total);
  if (!s.light || !ct || !s.light->geometry.sameGrid(ct->geometry, 1e-4)) return;
  ReadyLight ready{s, lao::vtk::packLight(*ct, *s.light)};
  {
    std::lock_guard<std::mutex> lock(mailboxMutex_);
    mailbox_ = std::move(ready); // an untaken older light is dropped here
  }
  emit lightReady();
}

void LAOWorker::run() {
  bool complete = true;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (complete && !wake_) idle_ = true;
      cv_.wait(lock, [&] { return stop_ || wake_ || !complete; });
      if (stop_) return;
      wake_ = false;
      idle_ = false;
    }
    try {
      const PipelineProgress p = pipeline_.step(stepSeconds_);
      complete = p.complete() && !p.cancelled;
      publish(p.total);
      const LODSelection* sel = pipeline_.lodSelection();
      emit info(
          QString::fromStdString(pipeline_.engineReason()),
          sel ? QString("auto LOD: %1% of the blocks at full resolution, data %2x smaller (%3 MiB)")
                    .arg(100.0 * sel->histogram[0] / std::max<std::size_t>(1, sel->level.size()), 0, 'f', 0)
                    .arg(sel->reduction, 0, 'f', 1)
                    .arg(sel->bytes / 1048576.0, 0, 'f', 0)
              : QString("full resolution"));
    } catch (const Error& e) {
      complete = true; // nothing to do until the next change
      emit failed(QString::fromStdString(e.what()));
    }
  }
}

} // namespace lao::viewer
