// lao-viewer driven through its public slots, under Xvfb (ctest runs it with xvfb-run; without an X display
// every test skips saying so). Fails on any VTK or Qt warning, as 3D Slicer's tests do.
#include "LAOCore/DisplayVolume.h"
#include "LAOCore/Error.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/Phantom.h"
#include "LAOIO/VolumeIO.h"
#include "LAOVTK/LAOVolumeRendering.h"
#include "TestVolumes.h"
#include "ViewerWindow.h"

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkInteractorStyle.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkRenderWindowInteractor.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

using namespace lao;
namespace fs = std::filesystem;

namespace {
int vtkMessages = 0, qtMessages = 0;

// Counts VTK's errors and warnings (the output window every vtkErrorMacro/vtkWarningMacro reaches).
class CountingOutputWindow : public vtkOutputWindow {
public:
  static CountingOutputWindow* New();
  vtkTypeMacro(CountingOutputWindow, vtkOutputWindow) void DisplayText(const char* text) override {
    ++vtkMessages;
    std::fprintf(stderr, "VTK: %s\n", text);
  }
};
vtkStandardNewMacro(CountingOutputWindow);

void countQt(QtMsgType type, const QMessageLogContext&, const QString& msg) {
  if (type != QtDebugMsg && type != QtInfoMsg) {
    ++qtMessages;
    std::fprintf(stderr, "Qt: %s\n", msg.toLocal8Bit().constData());
  }
}

bool haveDisplay = false;

#define REQUIRE_DISPLAY()                                                                                    \
  if (!haveDisplay)                                                                                          \
  GTEST_SKIP() << "no X display: run under xvfb-run (ctest does when xvfb-run is "                           \
                  "installed)"

// Processes events until the window's light is complete (a liveness bound, not a timing assertion).
bool waitForLight(viewer::ViewerWindow& w, int seconds = 300) {
  QElapsedTimer t;
  t.start();
  while (!w.lightComplete() && t.elapsed() < seconds * 1000)
    QApplication::processEvents(QEventLoop::AllEvents, 50);
  return w.lightComplete();
}

RGBImage toRGB(const QImage& q) {
  const QImage img = q.convertToFormat(QImage::Format_RGB888);
  RGBImage out(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    std::copy(img.constScanLine(y), img.constScanLine(y) + 3 * img.width(), out.pixel(0, y));
  return out;
}

std::string headCT() {
  return std::string(LAO_SHARED_DATA) + "/ct/slicer_ctheadaxial_64";
}

// A slab with a pit facing the anterior camera (as RendererTests), written as NRRD.
std::string pitFile(const QTemporaryDir& dir) {
  const Volume v = test::makeVolume(test::cube(48), [](const glm::dvec3& p) {
    const bool slab = p.y >= 16.0 && p.y <= 44.0 && p.x >= 2.0 && p.x <= 45.0 && p.z >= 2.0 && p.z <= 45.0;
    const bool hole = std::hypot(p.x - 23.5, p.z - 23.5) < 4.0 && p.y < 30.0;
    return slab && !hole ? 1000.0 : -1000.0;
  });
  const std::string path = dir.filePath("pit.nrrd").toStdString();
  writeVolume(v, path);
  return path;
}

struct Viewer : ::testing::Test {
  void SetUp() override {
    if (!haveDisplay) return;
    w = std::make_unique<viewer::ViewerWindow>();
    w->setErrorHandler([this](const QString& line) { errors << line; });
    w->resize(400, 460);
    w->centralWidget()->setFixedSize(256, 256);
    w->show();
  }
  void TearDown() override {
    w.reset();
    EXPECT_EQ(vtkMessages, 0) << "VTK printed errors or warnings";
    EXPECT_EQ(qtMessages, 0) << "Qt printed warnings";
    vtkMessages = qtMessages = 0;
  }
  std::unique_ptr<viewer::ViewerWindow> w;
  QStringList errors;
};
} // namespace

TEST_F(Viewer, OpensTheHeadCTAndShowsLAO) {
  REQUIRE_DISPLAY();
  if (!fs::exists(headCT())) GTEST_SKIP() << headCT() << " is absent (the shared CT data)";
  ASSERT_TRUE(w->openPath(QString::fromStdString(headCT())));
  ASSERT_TRUE(waitForLight(*w));
  const RGBImage img = toRGB(w->grabView());
  EXPECT_EQ(img.width, 256);
  EXPECT_GT(meanLuminance(img, 96, 96, 160, 160), 30.0); // the head, lit
  EXPECT_TRUE(errors.isEmpty()) << errors.join("; ").toStdString();
}

TEST_F(Viewer, LAODarkensTheCavity) {
  REQUIRE_DISPLAY();
  QTemporaryDir dir;
  ASSERT_TRUE(w->setPresetName("ct-bone"));
  // Full resolution: the slab's face lies on a block face next to empty blocks, where the packed field's
  // interblock blend darkens the face's light by up to 0.3 and hides part of the contrast.
  w->pipeline().setLOD({});
  ASSERT_TRUE(w->openPath(QString::fromStdString(pitFile(dir))));
  w->setView(ViewPreset::Anterior);
  // Before any light arrives the view shows flat light (no events processed yet), then LAO.
  const RGBImage flat = toRGB(w->grabView());
  ASSERT_TRUE(waitForLight(*w));
  const RGBImage lao = toRGB(w->grabView());
  // The pit's floor projects to the image centre; the flat face is sampled beside the pit.
  auto contrast = [](const RGBImage& im) {
    return 1.0 - meanLuminance(im, 126, 126, 130, 130) / meanLuminance(im, 150, 120, 160, 136);
  };
  std::printf("viewer pit contrast: flat light %.3f, LAO %.3f\n", contrast(flat), contrast(lao));
  EXPECT_LT(std::abs(contrast(flat)), 0.05);
  EXPECT_GT(contrast(lao), 0.2);
}

TEST_F(Viewer, EmissionBrightensItsTissue) {
  REQUIRE_DISPLAY();
  if (!fs::exists(headCT())) GTEST_SKIP() << headCT() << " is absent (the shared CT data)";
  ASSERT_TRUE(w->openPath(QString::fromStdString(headCT())));
  ASSERT_TRUE(waitForLight(*w));
  const RGBImage before = toRGB(w->grabView());
  LAOParameters p = w->preset().lao;
  p.emission.enabled = true; // bone glows red
  p.emission.color.points = {{300, {1, 0.1, 0}}, {3000, {1, 0.1, 0}}};
  p.emission.strength.points = {{200, 0}, {500, 0.8}, {3000, 0.8}};
  w->setParameters(p);
  ASSERT_TRUE(waitForLight(*w));
  const RGBImage after = toRGB(w->grabView());
  long redder = 0;
  for (std::size_t i = 0; i < after.rgb.size(); i += 3) redder += after.rgb[i] > before.rgb[i] + 20;
  EXPECT_GT(redder, 500);
}

// A clip plane drag re-lights the region each move reaches while the drag goes on (the moves that come
// while one runs wait for it), with no full restart, and the light follows the cut before the release.
TEST_F(Viewer, AClipPlaneDragReLightsItsRegionAsItMoves) {
  REQUIRE_DISPLAY();
  if (!fs::exists(headCT())) GTEST_SKIP() << headCT() << " is absent (the shared CT data)";
  ASSERT_TRUE(w->openPath(QString::fromStdString(headCT())));
  ASSERT_TRUE(waitForLight(*w));
  w->setClipPlaneEnabled(0, true);
  ASSERT_TRUE(waitForLight(*w));
  const RGBImage before = toRGB(w->grabView());
  const PipelineCounters c0 = w->pipeline().counters();
  const int shown = w->lightUpdates();
  const Geometry& g = w->volume()->geometry;
  const glm::dvec3 c = g.indexToPhysical(glm::dvec3(g.dims - 1) * 0.5);
  for (int i = 1; i <= 5; ++i) { // a drag: five moves, 300 ms apart
    w->moveClipPlane(0, c + glm::dvec3(0, 0, 4.0 * i), {0, 0, -1}, false);
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 300) QApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  EXPECT_GT(w->lightUpdates(), shown) << "light shown during the drag";
  w->moveClipPlane(0, c + glm::dvec3(0, 0, 20.0), {0, 0, -1}, true); // the release, where the drag ended
  ASSERT_TRUE(waitForLight(*w));
  const PipelineCounters c1 = w->pipeline().counters();
  EXPECT_EQ(c1.laoRestarts, c0.laoRestarts) << w->pipeline().regionRestartReason();
  EXPECT_GE(c1.regionUpdates - c0.regionUpdates, 1);
  EXPECT_LE(c1.regionUpdates - c0.regionUpdates, 5);
  EXPECT_LT(psnr(before, toRGB(w->grabView())), 30.0); // the cut moved: the image changed
}

// A drag is never interrupted by a light refresh (a texture upload and a full frame): light that arrives
// while the trackball style rotates waits, and the newest is shown at the release.
TEST_F(Viewer, LightArrivingDuringADragIsShownAtTheRelease) {
  REQUIRE_DISPLAY();
  if (!fs::exists(headCT())) GTEST_SKIP() << headCT() << " is absent (the shared CT data)";
  ASSERT_TRUE(w->openPath(QString::fromStdString(headCT())));
  auto* style = vtkInteractorStyle::SafeDownCast(
      w->findChild<QVTKOpenGLNativeWidget*>()->interactor()->GetInteractorStyle());
  ASSERT_NE(style, nullptr);
  const int shown = w->lightUpdates();
  style->StartRotate(); // StartInteractionEvent, as a left-button press does
  QElapsedTimer t;
  t.start();
  auto heldComplete = [&] { return w->heldLight().light && w->heldLight().done == w->heldLight().total; };
  while (!heldComplete() && t.elapsed() < 300000) QApplication::processEvents(QEventLoop::AllEvents, 50);
  ASSERT_TRUE(heldComplete());
  EXPECT_EQ(w->lightUpdates(), shown) << "no refresh during the drag";
  EXPECT_FALSE(w->lightComplete());
  style->EndRotate(); // the release
  EXPECT_EQ(w->lightUpdates(), shown + 1);
  EXPECT_TRUE(w->lightComplete());
  EXPECT_FALSE(w->heldLight().light);
}

TEST_F(Viewer, BadFolderIsReportedAndThePreviousVolumeStays) {
  REQUIRE_DISPLAY();
  QTemporaryDir dir;
  ASSERT_TRUE(w->openPath(QString::fromStdString(pitFile(dir))));
  const auto shown = w->volume();
  EXPECT_FALSE(w->openPath(dir.filePath("no-such-folder")));
  ASSERT_EQ(errors.size(), 1);
  EXPECT_TRUE(errors[0].contains("no-such-folder")) << errors[0].toStdString();
  EXPECT_EQ(errors[0].count('\n'), 0); // one line
  EXPECT_EQ(w->volume(), shown);
  errors.clear();
}

// The memory limit refuses from the header: this one promises 512 x 512 x 400 int16 voxels whose data file
// holds 1 KiB, so a refusal that read (or allocated) first would fail on the file, not on the budget.
TEST_F(Viewer, AVolumeOverTheMemoryLimitIsRefusedFromItsHeaderAndThePreviousStays) {
  REQUIRE_DISPLAY();
  QTemporaryDir dir;
  ASSERT_TRUE(w->openPath(QString::fromStdString(pitFile(dir))));
  const auto shown = w->volume();
  Settings s = w->settings();
  s.maxMemoryMB = 16;
  ASSERT_TRUE(w->setSettings(s));
  const QString header = dir.filePath("large.nhdr");
  {
    QFile f(header);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("NRRD0004\ntype: short\ndimension: 3\nsizes: 512 512 400\nspacings: 1 1 1\nencoding: raw\n"
            "endian: little\ndata file: large.raw\n");
    QFile data(dir.filePath("large.raw"));
    ASSERT_TRUE(data.open(QIODevice::WriteOnly));
    data.write(QByteArray(1024, '\0'));
  }
  EXPECT_FALSE(w->openPath(header));
  ASSERT_EQ(errors.size(), 1);
  const std::string line = errors[0].toStdString();
  std::smatch m;
  ASSERT_TRUE(
      std::regex_match(line, m,
                       std::regex("'.*large\\.nhdr': 512 x 512 x 400 voxels need about ([0-9]+) MiB for "
                                  "the viewer with (full|auto) LOD and its view on every 4th voxel \\(about "
                                  "([0-9.]+) bytes a voxel"
                                  "(?: \\+ ([0-9]+) MiB of atlases)?\\), over the limit of 16 MiB "
                                  "\\(the memory limit, --max-memory\\)")))
      << line;
  const double atlases = m[4].matched ? std::stod(m[4]) : 0.0;
  EXPECT_EQ(m[4].matched, m[2] == "auto") << line;
  EXPECT_NEAR(std::stod(m[1]), 512.0 * 512 * 400 * std::stod(m[3]) / 1048576.0 + atlases, 1.0) << line;
  EXPECT_EQ(w->volume(), shown) << "the shown volume stays";
  EXPECT_TRUE(w->lightComplete() || waitForLight(*w));
  errors.clear();
}

// A volume whose full-resolution view is over the memory limit but whose view on every 2nd voxel fits is
// shown so: the light arrives on that grid, completes, and the view draws it.
TEST_F(Viewer, AViewOverTheMemoryLimitIsDrawnOnEverySecondVoxel) {
  REQUIRE_DISPLAY();
  QTemporaryDir dir;
  const std::string pit = pitFile(dir);
  Settings s = w->settings();
  const Geometry g = readVolumeGeometry(pit);
  s.maxMemoryMB = (viewBytes(g, s, 1) + viewBytes(g, s, 2)) / 2 / 1048576.0; // between the two
  ASSERT_TRUE(w->setSettings(s));
  ASSERT_TRUE(w->openPath(QString::fromStdString(pit)));
  EXPECT_EQ(w->viewStep(), 2);
  ASSERT_TRUE(waitForLight(*w));
  const LightSnapshot& shown = w->shownLight();
  ASSERT_TRUE(shown.light);
  EXPECT_TRUE(shown.light->geometry.sameGrid(displayGrid(g, 2), 1e-9));
  EXPECT_EQ(shown.light->dims(), glm::ivec3(24, 24, 24)); // 48 voxels: 0, 2, ..., 46
  float darkest = 1.0f;
  for (const glm::vec3& l : shown.light->voxels) darkest = std::min(darkest, l.x);
  EXPECT_LT(darkest, 0.9f) << "the light is really occluded somewhere";
  EXPECT_GT(meanLuminance(toRGB(w->grabView()), 0, 0, 256, 256), 3.0) << "the view draws it";
  // The same volume under a limit its full view fits: every voxel again.
  s.maxMemoryMB = 0; // auto: half the physical memory
  ASSERT_TRUE(w->setSettings(s));
  ASSERT_TRUE(w->openPath(QString::fromStdString(pit)));
  EXPECT_EQ(w->viewStep(), 1);
  ASSERT_TRUE(waitForLight(*w));
  EXPECT_TRUE(w->shownLight().light->geometry.sameGrid(g, 1e-9));
}

// The read runs on a worker: this thread keeps processing events (a 0 ms timer fires once per loop) while
// loading() is true. Read on this thread, the timer could not fire before openPath() returned.
TEST_F(Viewer, OpeningAVolumeKeepsTheWindowDrawing) {
  REQUIRE_DISPLAY();
  int whileLoading = 0;
  QTimer tick;
  tick.setInterval(0);
  QObject::connect(&tick, &QTimer::timeout, [&] { whileLoading += w->loading(); });
  tick.start();
  ASSERT_TRUE(w->openPath(QString::fromStdString(headCT())));
  tick.stop();
  EXPECT_GT(whileLoading, 0) << "no event was processed while the volume was read";
  EXPECT_FALSE(w->loading());
  EXPECT_GE(w->volume()->dims().z, 64); // the head CT's 64 slices (subdivided or not)
}

TEST_F(Viewer, SavedParametersLoadBackIdentical) {
  REQUIRE_DISPLAY();
  QTemporaryDir dir;
  ASSERT_TRUE(w->setPresetName("ct-vessels"));
  LAOParameters p = w->preset().lao;
  p.radius = 13.5;
  p.clipPlanes = {{{1, 2, 3}, {0, 0.6, 0.8}}};
  p.clipMode = ClipMode::Context;
  w->setParameters(p);
  const QString file = dir.filePath("params.json");
  ASSERT_TRUE(w->saveParameters(file));
  ASSERT_TRUE(w->setPresetName("ct-bone"));
  ASSERT_FALSE(w->preset().lao == p);
  ASSERT_TRUE(w->loadParameters(file));
  EXPECT_TRUE(w->preset().lao == p);
  EXPECT_TRUE(w->preset().volumeProperty == findPreset("ct-vessels").volumeProperty);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  vtkOutputWindow::SetInstance(vtkSmartPointer<CountingOutputWindow>::New());
  qInstallMessageHandler(countQt);
  try {
    lao::vtk::requireDisplay();
    haveDisplay = true;
  } catch (const EnvironmentError& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
  if (!haveDisplay) return RUN_ALL_TESTS();            // every test skips, saying why
  if (!qEnvironmentVariableIsSet("XDG_RUNTIME_DIR")) { // Qt warns without one
    const QString run =
        QDir::temp().filePath(QString("lao-runtime-%1").arg(QCoreApplication::applicationPid()));
    QDir().mkpath(run);
    QFile::setPermissions(run, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
    qputenv("XDG_RUNTIME_DIR", run.toLocal8Bit());
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
