// lao-viewer: the clinician's interactive LAO viewer.
//   lao-viewer [input] [--preset P] [--view V] [--size WxH] [--screenshot FILE [--quit]] [settings]
// The settings are the field table's rows the viewer offers (ParameterTable.h: --radius, --lod, --budget,
// --backend, --shading, --exposure...), declared and checked by the same code as `lao`'s options. With
// --screenshot it waits until LAO has finished, saves the 3D view as PNG and, with --quit, exits: 0 when
// saved, 1 with the error line when loading or saving fails (the tests and the README's pictures).
#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"
#include "LAOCore/Phantom.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "Options.h"
#include "ViewerWindow.h"

#include <CLI/CLI.hpp>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <cstdio>
#include <string>
#include <unistd.h>

namespace {
using namespace lao::cli;

struct ViewerArgs {
  std::vector<std::string> input;
  std::string preset, view = "anterior", size = "800x800", screenshot, windowShot;
  bool quit = false;
  double timeout = 600;
  FieldTexts settings; // the table's rows, applied over the preset
};

// The 3D view's size: at least 16 pixels a side.
glm::ivec2 viewSize(const std::string& s) {
  const glm::ivec2 v = parseSize(s);
  if (v.x < 16 || v.y < 16) throw lao::Error(lao::cat("'", s, "': expected WxH, each at least 16"));
  return v;
}

void declare(CLI::App& app, ViewerArgs& a) {
  app.formatter(std::make_shared<HelpFormatter>(
      "[input]",
      "The LAO viewer: a DICOM folder or volume file (default: a synthetic head phantom; scripts/viewer "
      "opens "
      "the demo head CT) in an interactive 3D view with local ambient occlusion. Mouse: left drag rotates, "
      "middle drag (or shift+left) pans, right drag or wheel zooms. Keys: A P L R S I view from anterior, "
      "posterior, left, right, superior, inferior."));
  app.allow_extras(); // rejectExtras() words them
  app.add_option("input", a.input, "a DICOM folder (or one of its files) or a volume file")
      ->group("arguments");
  addPresetOption(app, a.preset, "view");
  app.add_option("--view", a.view, "anterior (default), posterior, left, right, superior or inferior")
      ->type_name("V")
      ->check(oneOf({"anterior", "posterior", "left", "right", "superior", "inferior"}))
      ->group("view");
  app.add_option("--size", a.size, "size of the 3D view in pixels (default 800x800)")
      ->type_name("WxH")
      ->check(validatorOf([](const std::string& s) { viewSize(s); }))
      ->group("view");
  app.add_option("--screenshot", a.screenshot, "when LAO has finished, save the 3D view as PNG")
      ->type_name("FILE")
      ->group("output");
  app.add_option("--window-screenshot", a.windowShot,
                 "also save the whole window (panel, toolbar, status bar) as PNG")
      ->type_name("FILE")
      ->group("output");
  app.add_flag("--quit", a.quit,
               "exit after the screenshot (status 1 with the error line if loading or saving fails)")
      ->group("output");
  ranged(app.add_option("--timeout", a.timeout, "give up waiting for LAO after this many seconds"), {1, 1e6},
         false, "600")
      ->type_name("S")
      ->group("output");
  // The settings the viewer offers, from the field table (--rays and --clip are `lao`'s composites).
  for (const lao::ParameterField& f : lao::parameterFields())
    if (f.cli && f.offeredBy(lao::kViewer) && f.isLAO() && f.widget.kind != lao::WidgetKind::Composite &&
        std::string(f.cli) != "--rays")
      addFieldOption(app, f, a.settings);
  for (lao::FieldGroup g :
       {lao::FieldGroup::LOD, lao::FieldGroup::Engine, lao::FieldGroup::Input, lao::FieldGroup::Render})
    addFieldOptions(app, g, a.settings, lao::kViewer);
  app.set_help_flag("-h,--help", "show this help")->group("other");
}

int fail(const std::string& line) {
  std::fprintf(stderr, "lao-viewer: error: %s\n", line.c_str());
  return 1;
}

void ensureRuntimeDir() {
  if (qEnvironmentVariableIsSet("XDG_RUNTIME_DIR")) return; // Qt warns without one (e.g. under xvfb-run)
  const QString run = QDir::temp().filePath(QString("lao-viewer-runtime-%1").arg(getuid()));
  QDir().mkpath(run);
  QFile::setPermissions(run, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
  qputenv("XDG_RUNTIME_DIR", run.toLocal8Bit());
}
// Waits for LAO to finish (polling the window's state), then saves the screenshot(s) and, with --quit,
// exits with 0 when saved.
int saveWhenComplete(QApplication& qapp, lao::viewer::ViewerWindow& w, const ViewerArgs& a,
                     const int& status) {
  QElapsedTimer clock;
  clock.start();
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (status != 0) return qapp.exit(status);
    if (w.lightComplete()) {
      bool saved = w.saveScreenshot(QString::fromStdString(a.screenshot));
      if (saved && !a.windowShot.empty()) saved = w.grab().save(QString::fromStdString(a.windowShot), "PNG");
      qapp.exit(saved ? 0 : 1);
    } else if (clock.elapsed() > a.timeout * 1000) {
      std::fprintf(stderr, "lao-viewer: error: LAO did not finish within %g s\n", a.timeout);
      qapp.exit(1);
    }
  });
  poll.start(100);
  const int rc = qapp.exec();
  if (rc == 0) std::fprintf(stderr, "wrote %s\n", a.screenshot.c_str());
  return a.quit ? rc : (rc ? rc : qapp.exec());
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app("", "lao-viewer");
  ViewerArgs a;
  declare(app, a);
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::fputs(app.help().c_str(), stdout);
      return 0;
    }
  try {
    app.parse(argc, argv);
    rejectExtras(app);
    if (a.input.size() > 1) throw lao::Error(lao::cat("expected at most one input, got ", a.input.size()));
    // The settings checked against the preset's before any window (the offset's range is the radius's).
    lao::Settings probe;
    probe.lao = lao::findPreset(a.preset.empty() ? "ct-bone" : a.preset).lao;
    applyFieldOptions(a.settings, probe);
    probe.validate();
  } catch (const CLI::ParseError& e) {
    return fail(parseErrorLine(e));
  } catch (const lao::Error& e) {
    return fail(e.what());
  }
  const glm::ivec2 size = viewSize(a.size);
  ensureRuntimeDir();
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication qapp(argc, argv);
  lao::viewer::ViewerWindow w;
  int status = 0;
  const bool batch = !a.screenshot.empty() || a.quit;
  if (batch)
    w.setErrorHandler([&](const QString& line) {
      std::fprintf(stderr, "lao-viewer: error: %s\n", line.toLocal8Bit().constData());
      status = 1;
    });
  w.resize(size.x + 40, size.y + 120);
  w.centralWidget()->setFixedSize(size.x, size.y);
  w.show();
  bool ok = true;
  if (!a.preset.empty()) ok = w.setPresetName(QString::fromStdString(a.preset));
  if (ok && !a.settings.empty()) { // over the preset, checked under the option's name
    lao::Settings s = w.settings();
    try {
      applyFieldOptions(a.settings, s);
      s.validate();
    } catch (const lao::Error& e) {
      return fail(e.what());
    }
    ok = w.setSettings(s);
  }
  const std::string input = a.input.empty() ? std::string() : a.input[0];
  if (ok && !input.empty()) ok = w.openPath(QString::fromStdString(input));
  if (ok && input.empty()) {
    const auto dir = QDir::temp().filePath("lao-viewer-phantom.nrrd"); // no input: a synthetic head
    try {
      lao::writeVolume(lao::makeHeadPhantom(128), dir.toStdString());
    } catch (const lao::Error&) {
    }
    ok = w.openPath(dir);
  }
  if (ok) w.setView(lao::parseViewPreset(a.view));
  if (batch && !ok) return 1;
  if (a.screenshot.empty()) return a.quit ? status : qapp.exec();
  return saveWhenComplete(qapp, w, a, status);
}
