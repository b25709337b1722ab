#pragma once
// The viewer's worker thread: steps lao::Pipeline while the UI thread edits it (Pipeline.h's thread rules).
// It sleeps while the light is complete and wakes on wake() after any change; each step's light is handed
// to the UI thread as a LightSnapshot through a queued signal.
#include "Pipeline.h"

#include <QObject>
#include <QString>

#include <condition_variable>
#include <mutex>
#include <thread>

Q_DECLARE_METATYPE(lao::LightSnapshot)

namespace lao::viewer {

class LAOWorker : public QObject {
  Q_OBJECT
public:
  explicit LAOWorker(Pipeline& pipeline, double stepSeconds = 0.25);
  ~LAOWorker() override; // stops the thread (a running step is cancelled)
  void wake();           // after a change to the pipeline: compute again
  bool idle() const;     // sleeping with the light of the current state complete

signals:
  void progress(int done, int total);
  void lightReady(lao::LightSnapshot snapshot);
  void failed(QString line); // the pipeline threw: one line, the worker waits for the next change
  // After each step: why this engine, and what the LOD chose (read on the worker, where they live).
  void info(QString engine, QString lod);

private:
  void run();
  Pipeline& pipeline_;
  double stepSeconds_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool wake_ = false, stop_ = false, idle_ = true;
  std::thread thread_;
};

} // namespace lao::viewer
