#pragma once
// The viewer's worker thread: steps lao::Pipeline while the UI thread edits it (Pipeline.h's thread rules).
// It sleeps while the light is complete and wakes on wake() after any change. Each step's light is packed
// into the view's texture layout here, off the UI thread, and left in a one-slot mailbox (a newer light
// replaces one not yet taken, so at most one waits); lightReady() tells the UI thread to takeLight().
#include "LAOVolumeRendering.h"
#include "Pipeline.h"

#include <QObject>
#include <QString>

#include <condition_variable>
#include <mutex>
#include <thread>

namespace lao::viewer {

struct ReadyLight {
  LightSnapshot snapshot; // its generation and k of K (snapshot.light: the light itself)
  lao::vtk::LightTexture texture;
};

class LAOWorker : public QObject {
  Q_OBJECT
public:
  explicit LAOWorker(Pipeline& pipeline, double stepSeconds = 0.25);
  ~LAOWorker() override; // stops the thread (a running step is cancelled)
  // Starts the worker thread: after the signals are connected, so no connection is made while the thread
  // can emit (Qt's connection lists are not for concurrent use).
  void start();
  void wake();            // after a change to the pipeline: compute again
  bool idle() const;      // sleeping with the light of the current state complete
  ReadyLight takeLight(); // the newest packed light, once (empty snapshot.light when none is waiting)

signals:
  void progress(int done, int total);
  void lightReady();         // takeLight() has something
  void failed(QString line); // the pipeline threw: one line, the worker waits for the next change
  // After each step: why this engine, and what the LOD chose (read on the worker, where they live).
  void info(QString engine, QString lod);

private:
  void run();
  void publish(int total); // the pipeline's light after a step, packed, into the mailbox
  Pipeline& pipeline_;
  double stepSeconds_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool wake_ = false, stop_ = false, idle_ = true;
  std::mutex mailboxMutex_;
  ReadyLight mailbox_;
  std::thread thread_;
};

} // namespace lao::viewer
