// lao-viewer: the clinician's interactive LAO viewer.
//   lao-viewer [input] [--preset P] [--view V] [--size WxH] [--screenshot FILE [--quit]]
// With --screenshot it waits until LAO has finished, saves the 3D view as PNG and, with --quit, exits:
// 0 when saved, 1 with the error line when loading or saving fails (the tests and the README's pictures).
#include "Error.h"
#include "Phantom.h"
#include "ViewerWindow.h"
#include "VolumeIO.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

namespace {
const char* kUsage = R"(usage: lao-viewer [input] [options]

The LAO viewer: a DICOM folder or volume file (default: a synthetic head phantom; scripts/viewer opens the
demo head CT) in an interactive 3D view with local ambient occlusion.

options:
  --preset NAME|FILE   built-in, 3D Slicer preset name (CT-AAA...), .json or .vp (default ct-bone)
  --view V             anterior (default), posterior, left, right, superior, inferior
  --size WxH           size of the 3D view in pixels (default 800x800)
  --screenshot FILE    when LAO has finished, save the 3D view as PNG
  --window-screenshot FILE  also save the whole window (panel, toolbar, status bar) as PNG
  --quit               exit after the screenshot (status 1 with the error line if loading or saving fails)
  --timeout S          give up waiting for LAO after S seconds (default 600)

mouse: left drag rotates, middle drag (or shift+left) pans, right drag or wheel zooms.
keys: A P L R S I view from anterior, posterior, left, right, superior, inferior.
)";
} // namespace

int main(int argc, char** argv) {
  std::string input, preset, view = "anterior", screenshot, windowShot;
  int width = 800, height = 800;
  bool quit = false;
  double timeout = 600;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "lao-viewer: error: %s needs a value\n", a.c_str());
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--preset")
      preset = value();
    else if (a == "--view")
      view = value();
    else if (a == "--screenshot")
      screenshot = value();
    else if (a == "--window-screenshot")
      windowShot = value();
    else if (a == "--quit")
      quit = true;
    else if (a == "--timeout")
      timeout = std::stod(value());
    else if (a == "--size") {
      const std::string s = value();
      if (std::sscanf(s.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16) {
        std::fprintf(stderr, "lao-viewer: error: --size '%s': expected WxH, each at least 16\n", s.c_str());
        return 1;
      }
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "lao-viewer: error: unknown option '%s' (see --help)\n", a.c_str());
      return 1;
    } else
      input = a;
  }
  if (!qEnvironmentVariableIsSet("XDG_RUNTIME_DIR")) { // Qt warns without one (e.g. under xvfb-run)
    const QString run = QDir::temp().filePath(QString("lao-viewer-runtime-%1").arg(getuid()));
    QDir().mkpath(run);
    QFile::setPermissions(run, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
    qputenv("XDG_RUNTIME_DIR", run.toLocal8Bit());
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  lao::viewer::ViewerWindow w;
  int status = 0;
  if (!screenshot.empty() || quit)
    w.setErrorHandler([&](const QString& line) {
      std::fprintf(stderr, "lao-viewer: error: %s\n", line.toLocal8Bit().constData());
      status = 1;
    });
  w.resize(width + 40, height + 120);
  w.centralWidget()->setFixedSize(width, height);
  w.show();
  bool ok = true;
  if (!preset.empty()) ok = w.setPresetName(QString::fromStdString(preset));
  if (ok && !input.empty()) ok = w.openPath(QString::fromStdString(input));
  if (ok && input.empty()) {
    const auto dir = QDir::temp().filePath("lao-viewer-phantom.nrrd"); // no input: a synthetic head
    try {
      lao::writeVolume(lao::makeHeadPhantom(128), dir.toStdString());
    } catch (const lao::Error&) {
    }
    ok = w.openPath(dir);
  }
  if (ok) {
    try {
      w.setView(lao::parseViewPreset(view));
    } catch (const lao::Error& e) {
      std::fprintf(stderr, "lao-viewer: error: %s\n", e.what());
      return 1;
    }
  }
  if ((!screenshot.empty() || quit) && !ok) return 1;
  if (screenshot.empty()) return quit ? status : app.exec();
  // Wait for LAO to finish (polling the window's state), then save and quit.
  QElapsedTimer clock;
  clock.start();
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (status != 0) return app.exit(status);
    if (w.lightComplete()) {
      bool saved = w.saveScreenshot(QString::fromStdString(screenshot));
      if (saved && !windowShot.empty()) saved = w.grab().save(QString::fromStdString(windowShot), "PNG");
      app.exit(saved ? 0 : 1);
    } else if (clock.elapsed() > timeout * 1000) {
      std::fprintf(stderr, "lao-viewer: error: LAO did not finish within %g s\n", timeout);
      app.exit(1);
    }
  });
  poll.start(100);
  const int rc = app.exec();
  if (rc == 0) std::fprintf(stderr, "wrote %s\n", screenshot.c_str());
  return quit ? rc : (rc ? rc : app.exec());
}
