// lao-viewer's own pipeline on a CT (issue benchmark, not a test): the time from opening the folder to the
// first LAO-shaded frame and to complete light, the UI event latency while LAO computes during a 10 s
// camera drag (a 10 ms timer's lateness: max and 99th percentile), frames per second while rotating, and a
// clip plane drag re-lit as it moves (light updates per second apart from VTK's frames).
//   xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" build/Testing/Performance/lao-bench-viewer [--input DIR]
//     [--size N] [--seconds S] [--drag-screenshot FILE]
#include "ViewerWindow.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCamera.h>
#include <vtkInteractorStyle.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace {
// Rotating with complete light: frames per second of the still view.
void rotate(vtkRenderWindow* window) {
  vtkRenderer* renderer = window->GetRenderers()->GetFirstRenderer();
  QElapsedTimer clock;
  clock.start();
  int frames = 0;
  while (clock.elapsed() < 3000) {
    renderer->GetActiveCamera()->Azimuth(3.0);
    window->Render();
    ++frames;
  }
  std::printf("rotating, light complete: %.2f frames/s\n", frames / (clock.elapsed() / 1e3));
}

// A drag while LAO computes: the camera turns on every event-loop pass; a 10 ms timer measures how late the
// UI thread serves it.
void dragWhileComputing(lao::viewer::ViewerWindow& w, QVTKOpenGLNativeWidget* widget, double seconds) {
  vtkRenderWindow* window = widget->renderWindow();
  vtkRenderer* renderer = window->GetRenderers()->GetFirstRenderer();
  std::vector<double> late;
  QElapsedTimer tick;
  tick.start();
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&] {
    late.push_back(std::max(0.0, tick.nsecsElapsed() / 1e6 - 10.0));
    tick.restart();
  });
  timer.start(10);
  QElapsedTimer clock;
  clock.start();
  int frames = 0;
  // A left-button drag as the trackball style runs it: StartRotate sets the interactive update rate (the
  // mapper lowers its sample and image resolution) and fires StartInteractionEvent, EndRotate the reverse.
  auto* style = vtkInteractorStyle::SafeDownCast(widget->interactor()->GetInteractorStyle());
  style->StartRotate();
  while (clock.elapsed() < seconds * 1000) {
    renderer->GetActiveCamera()->Azimuth(1.0);
    window->Render();
    ++frames;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
  }
  timer.stop();
  style->EndRotate();
  std::sort(late.begin(), late.end());
  const double p99 = late.empty() ? 0.0 : late[static_cast<std::size_t>(0.99 * (late.size() - 1))];
  std::printf("drag while LAO computes (%.0f s): %.2f frames/s, UI lateness max %.0f ms, p99 %.0f ms, "
              "%d light updates shown in all\n",
              seconds, frames / (clock.elapsed() / 1e3), late.empty() ? 0.0 : late.back(), p99,
              w.lightUpdates());
}
// A clip plane dragged through the CT, 2 mm per move, a move every 100 ms (20 mm/s), the view redrawn on
// every event-loop pass: VTK frames, light updates shown, and how often the complete light of the plane's
// current position arrives (each change of lightComplete() to true).
void planeDrag(lao::viewer::ViewerWindow& w, QVTKOpenGLNativeWidget* widget, double seconds,
               const std::string& screenshot) {
  w.setClipPlaneEnabled(0, true);
  while (!w.lightComplete()) QApplication::processEvents(QEventLoop::AllEvents, 10);
  const lao::Geometry& g = w.volume()->geometry;
  const glm::dvec3 c = g.indexToPhysical(glm::dvec3(g.dims - 1) * 0.5);
  vtkRenderWindow* window = widget->renderWindow();
  const int shown = w.lightUpdates();
  QElapsedTimer clock, step;
  clock.start();
  step.start();
  int frames = 0, moves = 0, completes = 0;
  bool wasComplete = true;
  w.setInteracting(true); // the widget's StartInteractionEvent: VTK's interactive rate
  w.moveClipPlane(0, c, {0, 0, 1}, false);
  while (clock.elapsed() < seconds * 1000) {
    if (step.elapsed() >= 100) {
      w.moveClipPlane(0, c + glm::dvec3(0, 0, 2.0 * ++moves), {0, 0, 1}, false);
      step.restart();
    }
    window->Render();
    ++frames;
    QApplication::processEvents(QEventLoop::AllEvents, 5);
    const bool complete = w.lightComplete();
    completes += complete && !wasComplete;
    wasComplete = complete;
  }
  const double s = clock.elapsed() / 1e3;
  w.moveClipPlane(0, c + glm::dvec3(0, 0, 2.0 * moves), {0, 0, 1}, true);
  w.setInteracting(false);
  std::printf("clip plane drag (%.0f s, %d moves of 2 mm): %.2f frames/s, %.2f light updates/s, complete "
              "light of the current position %.2f times/s; restarts %ld, region updates %ld\n",
              s, moves, frames / s, (w.lightUpdates() - shown) / s, completes / s,
              w.pipeline().counters().laoRestarts, w.pipeline().counters().regionUpdates);
  if (!screenshot.empty()) { // the view once the release's light is complete
    while (!w.lightComplete()) QApplication::processEvents(QEventLoop::AllEvents, 10);
    w.saveScreenshot(QString::fromStdString(screenshot));
  }
  w.setClipPlaneEnabled(0, false);
}
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001", dragShot;
  int size = 512;
  double seconds = 10.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--size")
      size = std::stoi(v);
    else if (a == "--seconds")
      seconds = std::stod(v);
    else if (a == "--drag-screenshot")
      dragShot = v;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  lao::viewer::ViewerWindow w;
  w.setErrorHandler(
      [](const QString& line) { std::fprintf(stderr, "error: %s\n", line.toLocal8Bit().data()); });
  w.centralWidget()->setFixedSize(size, size);
  w.show();
  QApplication::processEvents();

  QElapsedTimer clock;
  clock.start();
  if (!w.openPath(QString::fromStdString(input))) return 1;
  const double opened = clock.elapsed() / 1e3;
  double first = -1.0;
  while (!w.lightComplete()) {
    QApplication::processEvents(QEventLoop::AllEvents, 10);
    if (first < 0.0 && w.lightUpdates() > 0) first = clock.elapsed() / 1e3;
  }
  const double complete = clock.elapsed() / 1e3;
  std::printf("input %s, view %dx%d, auto LOD, CPU engine\n", input.c_str(), size, size);
  std::printf(
      "open (read + upload + first flat frame): %.2f s; first LAO-shaded frame %.2f s; complete %.2f s\n",
      opened, first, complete);

  auto* widget = w.findChild<QVTKOpenGLNativeWidget*>();
  rotate(widget->renderWindow());
  planeDrag(w, widget, seconds, dragShot);
  w.setPresetName("ct-soft-tissue"); // a TF change restarts LAO
  dragWhileComputing(w, widget, seconds);
  return 0;
}
