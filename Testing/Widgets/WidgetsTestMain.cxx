// main() of LAOWidgetsTests: the QApplication is created here, after the default surface format VTK's Qt
// widget needs, and only when an X display answers; without one every test skips with the reason.
#include "WidgetsTesting.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QSurfaceFormat>

#include <X11/Xlib.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <memory>

namespace {
std::atomic<int> gVtkErrors{0};
std::atomic<int> gQtWarnings{0};
bool gDisplay = false;
std::string gNoDisplay;

class CountingOutputWindow : public vtkOutputWindow {
public:
  static CountingOutputWindow* New();
  vtkTypeMacro(CountingOutputWindow, vtkOutputWindow) void DisplayErrorText(const char* t) override {
    count("VTK error", t);
  }
  void DisplayWarningText(const char* t) override { count("VTK warning", t); }
  void DisplayGenericWarningText(const char* t) override { count("VTK warning", t); }
  void DisplayText(const char* t) override { std::cerr << t; }

private:
  void count(const char* what, const char* t) {
    ++gVtkErrors;
    std::cerr << what << ": " << t << "\n";
  }
};
vtkStandardNewMacro(CountingOutputWindow);

void messageHandler(QtMsgType type, const QMessageLogContext&, const QString& msg) {
  if (type == QtWarningMsg || type == QtCriticalMsg || type == QtFatalMsg) {
    ++gQtWarnings;
    std::cerr << "Qt warning: " << msg.toStdString() << "\n";
  }
  if (type == QtFatalMsg) std::abort();
}
} // namespace

namespace lao::widgets::testing {
bool haveDisplay() {
  return gDisplay;
}
const std::string& noDisplayReason() {
  return gNoDisplay;
}
int vtkErrors() {
  return gVtkErrors;
}
int qtWarnings() {
  return gQtWarnings;
}

void processEvents(int ms) {
  QElapsedTimer t;
  t.start();
  do {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QCoreApplication::sendPostedEvents();
  } while (t.elapsed() < ms);
}

void WidgetTest::SetUp() {
  if (!haveDisplay()) {
    skipped_ = true;
    GTEST_SKIP() << noDisplayReason();
  }
  vtk0_ = vtkErrors();
  qt0_ = qtWarnings();
}

void WidgetTest::forgiveMessages() {
  vtk0_ = vtkErrors();
  qt0_ = qtWarnings();
}

void WidgetTest::TearDown() {
  if (skipped_) return;
  processEvents();
  EXPECT_EQ(vtkErrors() - vtk0_, 0) << "VTK errors or warnings during the test (printed above)";
  EXPECT_EQ(qtWarnings() - qt0_, 0) << "Qt warnings during the test (printed above)";
}
} // namespace lao::widgets::testing

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  vtkOutputWindow::SetInstance(vtkSmartPointer<CountingOutputWindow>::New());
  qInstallMessageHandler(messageHandler);

  // One connection kept open: Xvfb resets when its last client leaves (xvfb-run passes -noreset too).
  const char* name = std::getenv("DISPLAY");
  Display* keepAlive = name && *name ? XOpenDisplay(nullptr) : nullptr;
  gDisplay = keepAlive != nullptr;
  if (!gDisplay)
    gNoDisplay =
        std::string("no X display (DISPLAY='") + (name ? name : "") +
        "'): the widget tests need one; run them under xvfb-run -a (ctest does when xvfb-run is found)";

  std::unique_ptr<QApplication> app;
  if (gDisplay) {
    // Qt warns when XDG_RUNTIME_DIR is unset (CI containers); give it a private one.
    if (!std::getenv("XDG_RUNTIME_DIR")) {
      const QString dir = QDir::tempPath() + "/lao-widgets-tests-runtime";
      QDir().mkpath(dir);
      QFile::setPermissions(dir, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
      qputenv("XDG_RUNTIME_DIR", dir.toLocal8Bit());
    }
    qputenv("QT_QPA_PLATFORM", "xcb");
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    app = std::make_unique<QApplication>(argc, argv);
  }
  const int rc = RUN_ALL_TESTS();
  app.reset();
  if (keepAlive) XCloseDisplay(keepAlive);
  return rc;
}
