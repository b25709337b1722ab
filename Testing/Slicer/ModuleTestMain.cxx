// Main of the module tests: 3D Slicer's application object (qSlicerApplication: the MRML scene, the
// application logic, the settings), made once as Slicer's own module tests do, then the GoogleTest suites.
// Its settings go to a fresh folder, not the user's.
#include "ModuleTesting.h"

#include <qSlicerApplication.h>

#include <QDir>
#include <QTemporaryDir>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {
std::atomic<int> warnings{0};
std::vector<std::function<void()>> exits;
QtMessageHandler previous = nullptr;
void countWarnings(QtMsgType type, const QMessageLogContext& context, const QString& text) {
  if (type == QtWarningMsg || type == QtCriticalMsg || type == QtFatalMsg) ++warnings;
  if (previous)
    previous(type, context, text);
  else
    std::fprintf(stderr, "%s\n", text.toLocal8Bit().constData());
}
} // namespace

int lao::test::qtWarnings() {
  return warnings.load();
}
void lao::test::atApplicationExit(std::function<void()> f) {
  exits.push_back(std::move(f));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  QTemporaryDir home;
  setenv("XDG_CONFIG_HOME", home.path().toUtf8().constData(), 1);
  vtkTestingOutputWindow::GetInstance();
  qSlicerApplication app(argc, argv); // prints once that it has no launcher settings (no launcher here)
  previous = qInstallMessageHandler(countWarnings);
  const int result = RUN_ALL_TESTS();
  for (auto it = exits.rbegin(); it != exits.rend(); ++it) (*it)();
  return result;
}
