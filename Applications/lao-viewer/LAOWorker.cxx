#include "LAOWorker.h"

#include "Error.h"

namespace lao::viewer {

LAOWorker::LAOWorker(Pipeline& pipeline, double stepSeconds)
    : pipeline_(pipeline), stepSeconds_(stepSeconds) {
  qRegisterMetaType<lao::LightSnapshot>();
  thread_ = std::thread([this] { run(); });
}

LAOWorker::~LAOWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  pipeline_.cancel();
  cv_.notify_all();
  thread_.join();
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
      const LightSnapshot s = pipeline_.light();
      emit progress(s.light ? s.done : 0, p.total);
      if (s.light) emit lightReady(s);
    } catch (const Error& e) {
      complete = true; // nothing to do until the next change
      emit failed(QString::fromStdString(e.what()));
    }
  }
}

} // namespace lao::viewer
