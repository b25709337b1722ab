#include "ViewerWindow.h"

#include "LAOCore/VolumeStats.h"

#include "LAOCore/Classification.h"
#include "LAOCore/Error.h"
#include "LAOCore/LargeBuffer.h"
#include "LAOCore/ParameterTable.h"
#include "LAOIO/DicomSeriesReader.h"
#include "LAOIO/VolumeIO.h"
#include "LAOVTK/VTKAdapters.h"
#include "LAOWidgets/LAOPanel.h"
#include "LAOWidgets/ParametersModel.h"

#include <QAction>
#include <QComboBox>
#include <QCoreApplication>
#include <QDockWidget>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QScrollArea>
#include <QShortcut>
#include <QStatusBar>
#include <QTableWidget>
#include <QTimer>
#include <QToolBar>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImplicitPlaneRepresentation.h>
#include <vtkImplicitPlaneWidget2.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>

#include <chrono>
#include <future>
#include <utility>

namespace lao::viewer {

ViewerWindow::ViewerWindow(QWidget* parent) : QMainWindow(parent) {
  preset_ = findPreset("ct-bone");
  buildUi();
  buildMenus();
  // LAO on a worker thread (lao::PipelineWorker); its callbacks come back to this thread queued, and the
  // light arrives packed for the view (DisplayVolume.h), so this thread only swaps buffers.
  worker_ = std::make_unique<PipelineWorker>(pipeline_, 0.5);
  worker_->setDisplay(DisplayOptions{});
  PipelineWorker::Callbacks events;
  events.published = [this] {
    QMetaObject::invokeMethod(
        this, [this] { onLight(); }, Qt::QueuedConnection);
  };
  events.progress = [this](int done, int total) {
    QMetaObject::invokeMethod(
        this, [this, done, total] { onProgress(done, total); }, Qt::QueuedConnection);
  };
  events.failed = [this](const std::string& line) {
    const QString text = QString::fromStdString(line);
    QMetaObject::invokeMethod(
        this, [this, text] { onFailed(text); }, Qt::QueuedConnection);
  };
  events.stepped = [this, w = worker_.get()] { // not worker_: reset() nulls it before the thread joins
    const PipelineWorkerStatus s = w->status();
    const QString engine = QString::fromStdString(s.engine), lod = QString::fromStdString(s.lod);
    const double relighting = s.relighting;
    const std::uint64_t generation = s.generation;
    QMetaObject::invokeMethod(
        this,
        [this, engine, lod, relighting, generation] {
          panel_->setEngineInfo(engine);
          panel_->setLODInfo(lod);
          if (generation == pipeline_.generation()) onStepped(relighting); // not a step of an older state
        },
        Qt::QueuedConnection);
  };
  worker_->setCallbacks(std::move(events));
  LODOptions lod; // auto LOD: a TF change reaches the first LAO frame fastest (BENCHMARKS.md)
  lod.mode = LODMode::Auto;
  lod.settings.budgetBytes = 256u << 20;
  pipeline_.setLOD(lod);
  model_->setLOD(lod);
  showInPanel();
  connectPanel();
  worker_->start();
}

void ViewerWindow::showInPanel() {
  model_->setVolumeProperty(preset_.volumeProperty);
  model_->setParameters(preset_.lao);
  panel_->refresh();
}

// Each committed edit in the panel reaches the pipeline at its invalidation level (Pipeline.h).
void ViewerWindow::connectPanel() {
  connect(model_, &widgets::ParametersModel::volumePropertyChanged, this, [this] {
    preset_.volumeProperty = model_->volumeProperty();
    if (ct_) pushToPipeline();
  });
  connect(model_, &widgets::ParametersModel::parametersChanged, this, [this] {
    LAOParameters p = model_->parameters();
    p.clipPlanes = preset_.lao.clipPlanes; // the planes belong to the 3D view's widgets
    preset_.lao = p;
    if (ct_) pushToPipeline();
  });
  connect(model_, &widgets::ParametersModel::lodChanged, this, [this] {
    pipeline_.setLOD(model_->lod());
    pushToPipeline();
  });
  connect(model_, &widgets::ParametersModel::engineChanged, this, [this] {
    pipeline_.setEngine(model_->engine());
    pushToPipeline();
  });
  // Rendering rows: the next frame only; slice subdivision: the volume is read again.
  connect(model_, &widgets::ParametersModel::settingsChanged, this, [this] {
    if (model_->settings().sliceSubdivision != subdivisionRead_ && !path_.isEmpty()) {
      openPath(path_);
      return;
    }
    laoVolume_.setShading(model_->settings().render());
    render();
  });
  connect(model_, &widgets::ParametersModel::editRejected, this,
          [this](const QString& m) { status_->setText(m); });
}

ViewerWindow::~ViewerWindow() {
  worker_.reset(); // the worker stops before the pipeline and the view go
}

void ViewerWindow::buildUi() {
  setWindowTitle("LAO viewer");
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  window_->AddRenderer(renderer_);
  view_ = new QVTKOpenGLNativeWidget(this);
  view_->setRenderWindow(window_);
  vtkNew<vtkInteractorStyleTrackballCamera> style; // left: rotate, middle/shift: pan, right/wheel: zoom
  view_->interactor()->SetInteractorStyle(style);
  observeInteraction(style);
  // Interaction: the mapper lowers its sample and image resolution to keep the frame rate (VTK's own).
  laoVolume_.mapper()->AutoAdjustSampleDistancesOn();
  setCentralWidget(view_);

  auto* bar = addToolBar("View");
  presets_ = new QComboBox(bar);
  for (const std::string& n : listPresetNames()) presets_->addItem(QString::fromStdString(n));
  presets_->setCurrentText("ct-bone");
  bar->addWidget(new QLabel(" Preset ", bar));
  bar->addWidget(presets_);
  connect(presets_, &QComboBox::textActivated, this, [this](const QString& n) { setPresetName(n); });
  bar->addSeparator();
  const std::pair<const char*, ViewPreset> views[] = {
      {"A", ViewPreset::Anterior}, {"P", ViewPreset::Posterior}, {"L", ViewPreset::Left},
      {"R", ViewPreset::Right},    {"S", ViewPreset::Superior},  {"I", ViewPreset::Inferior}};
  for (const auto& [key, v] : views) {
    QAction* a = bar->addAction(key);
    a->setToolTip(QString("%1 view (key %2)").arg(toString(v)).arg(key));
    connect(a, &QAction::triggered, this, [this, v = v] { setView(v); });
    auto* sc = new QShortcut(QKeySequence(key), this);
    connect(sc, &QShortcut::activated, this, [this, v = v] { setView(v); });
  }
  bar->addAction("Reset", this, &ViewerWindow::resetCamera);

  model_ = new widgets::ParametersModel(this);
  panel_ = new widgets::LAOPanel(model_);
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  scroll->setMinimumWidth(panel_->minimumSizeHint().width() + 24);
  auto* dock = new QDockWidget("Transfer functions and LAO", this);
  dock->setObjectName("panel");
  dock->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  progress_ = new QProgressBar(this);
  progress_->setFormat("%v of %m directions");
  progress_->setRange(0, 1);
  progress_->setMinimumWidth(200); // "18 of 18 directions" on one line
  status_ = new QLabel(this);
  statusBar()->addWidget(status_, 1);
  statusBar()->addPermanentWidget(progress_);

  for (int i = 0; i < kClipPlanes; ++i) {
    clip_[i] = vtkSmartPointer<vtkImplicitPlaneWidget2>::New();
    vtkNew<vtkImplicitPlaneRepresentation> rep;
    rep->SetOutlineTranslation(false);
    rep->SetScaleEnabled(false);
    rep->GetPlaneProperty()->SetOpacity(0.15);
    clip_[i]->SetRepresentation(rep);
    clip_[i]->SetInteractor(view_->interactor());
    vtkNew<vtkCallbackCommand> moved, committed; // visual while dragging; LAO restarts once per release
    moved->SetClientData(this);
    moved->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      static_cast<ViewerWindow*>(self)->updateClipPlanesFromWidgets(false);
    });
    committed->SetClientData(this);
    committed->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      static_cast<ViewerWindow*>(self)->updateClipPlanesFromWidgets(true);
    });
    clip_[i]->AddObserver(vtkCommand::InteractionEvent, moved);
    clip_[i]->AddObserver(vtkCommand::EndInteractionEvent, committed);
    observeInteraction(clip_[i]);
  }
}

void ViewerWindow::observeInteraction(vtkObject* o) {
  vtkNew<vtkCallbackCommand> start, end;
  start->SetClientData(this);
  start->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<ViewerWindow*>(self)->setInteracting(true);
  });
  end->SetClientData(this);
  end->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<ViewerWindow*>(self)->setInteracting(false);
  });
  o->AddObserver(vtkCommand::StartInteractionEvent, start);
  o->AddObserver(vtkCommand::EndInteractionEvent, end);
}

void ViewerWindow::setInteracting(bool on) {
  interacting_ = on;
  laoVolume_.setInteractive(on);
  if (!on && held_.snapshot.light) showLight(std::exchange(held_, PublishedLight{}));
}

void ViewerWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("Open DICOM folder...", this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "DICOM folder");
    if (!d.isEmpty()) openPath(d);
  });
  file->addAction("Open volume file...", this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Volume", {},
                                                   "Volumes (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz)");
    if (!f.isEmpty()) openPath(f);
  });
  file->addSeparator();
  file->addAction("Load parameters...", this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Parameters", {}, "LAO parameters (*.json *.vp)");
    if (!f.isEmpty()) loadParameters(f);
  });
  file->addAction("Save parameters...", this, [this] {
    const QString f =
        QFileDialog::getSaveFileName(this, "Parameters", "lao-parameters.json", "JSON (*.json)");
    if (!f.isEmpty()) saveParameters(f);
  });
  file->addAction("Screenshot...", this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, "Screenshot", "lao.png", "PNG (*.png)");
    if (!f.isEmpty()) saveScreenshot(f);
  });
  file->addAction("Export LAO volume...", this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, "LAO volume", "lao.nrrd", "NRRD (*.nrrd)");
    if (!f.isEmpty()) exportLight(f);
  });
  file->addSeparator();
  file->addAction("Quit", this, &QWidget::close, QKeySequence::Quit);

  QMenu* clip = menuBar()->addMenu("&Clip");
  for (int i = 0; i < kClipPlanes; ++i) {
    QAction* a = clip->addAction(QString("Plane %1").arg(i + 1));
    a->setCheckable(true);
    connect(a, &QAction::toggled, this, [this, i](bool on) { setClipPlaneEnabled(i, on); });
  }
  clip->addSeparator();
  QAction* context = clip->addAction("Context mode (removed tissue still occludes)");
  context->setCheckable(true);
  connect(context, &QAction::toggled, this,
          [this](bool on) { setClipMode(on ? ClipMode::Context : ClipMode::Cropped); });
}

bool ViewerWindow::guarded(const std::function<void()>& action) {
  try {
    action();
    return true;
  } catch (const Error& e) {
    reportError(QString::fromStdString(e.what()));
    return false;
  }
}

void ViewerWindow::reportError(const QString& line) {
  status_->setText(line);
  if (errorHandler_)
    errorHandler_(line);
  else
    QMessageBox::critical(this, "LAO viewer", line);
}

namespace {
// Runs work() on a thread of its own while this one keeps drawing (the view, the status bar, the light of
// the shown volume), so a long read never freezes the window. User input waits in Qt's queue until it
// returns: no second open or edit interleaves with it. Its exception is rethrown here.
template <class F> auto whileDrawing(F work) -> decltype(work()) {
  auto task = std::async(std::launch::async, std::move(work));
  while (task.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready)
    QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents);
  return task.get();
}

ReadOptions viewerReadOptions(const Settings& s) {
  ReadOptions o = viewReadOptions(s, "the viewer", "the memory limit, --max-memory");
  // Auto: thick slices get linear ones between them for the light, up to 2^26 voxels. The interactive
  // view packs and uploads the whole grid with every light update, so more slices delay the first LAO
  // frame several times over on a software OpenGL (BENCHMARKS.md, the viewer's rows).
  o.maxSubdividedVoxels = std::size_t(1) << 26;
  return o;
}
} // namespace

// The budget is checked from the header (or the DICOM series' first slice) before any voxel is read; a
// refused volume leaves the shown one as it was.
bool ViewerWindow::openPath(const QString& path) {
  try {
    ReadOptions options = viewerReadOptions(model_->settings());
    const std::string p = path.toStdString();
    struct Loading { // loading() is true while this runs; the status bar says what is read
      bool& on;
      explicit Loading(bool& b) : on(b) { on = true; }
      ~Loading() { on = false; }
    } loading(loading_);
    status_->setText(QString("Reading %1 ...").arg(path));
    if (QFileInfo(path).isDir()) {
      const std::vector<DicomSeriesInfo> series = whileDrawing([p] { return listDicomSeries(p); });
      if (series.size() > 1 && !errorHandler_) { // interactive: the series table, the preselected first
        QDialog dialog(this);
        dialog.setWindowTitle("DICOM series");
        auto* table = new QTableWidget(static_cast<int>(series.size()), 5, &dialog);
        table->setHorizontalHeaderLabels({"Series UID", "Description", "Modality", "Slices", "Size"});
        for (int r = 0; r < table->rowCount(); ++r) {
          const DicomSeriesInfo& s = series[r];
          const QStringList cells = {QString::fromStdString(s.uid), QString::fromStdString(s.description),
                                     QString::fromStdString(s.modality), QString::number(s.sliceCount),
                                     QString("%1 x %2").arg(s.columns).arg(s.rows)};
          for (int c = 0; c < 5; ++c) table->setItem(r, c, new QTableWidgetItem(cells[c]));
        }
        table->selectRow(0);
        table->horizontalHeader()->setStretchLastSection(true);
        connect(table, &QTableWidget::cellDoubleClicked, &dialog, &QDialog::accept);
        table->resize(720, 240);
        if (dialog.exec() != QDialog::Accepted) return false;
        options.seriesUid = series[std::max(0, table->currentRow())].uid;
      }
    }
    // The read and the volume's range and histogram (kept with it, VolumeStats.h) off this thread.
    // A view above the limit is drawn on every step-th voxel (its HU filtered here too), its light
    // published on that grid.
    const Settings settings = model_->settings();
    const auto [ct, step] = whileDrawing([p, options, settings] {
      auto v = std::make_shared<const Volume>(readVolume(p, options).volume);
      scalarRange(*v);
      volumeHistogram(*v);
      const int st = lao::viewStep(v->geometry, settings);
      if (st > 1) displayHU(*v, st);
      return std::make_pair(v, st);
    });
    const bool first = !ct_;
    ct_ = ct;
    path_ = path;
    subdivisionRead_ = model_->settings().sliceSubdivision;
    pipeline_.setMemoryLimit(options.maxBytes); // its caches within what the volume was admitted under
    viewStep_ = step;
    DisplayOptions display;
    display.step = step;
    worker_->setDisplay(display);
    pipeline_.setVolume(ct_);
    laoVolume_.setVolume(ct_, step);
    if (first) renderer_->AddVolume(laoVolume_.volume()); // not before: the mapper wants scalars
    for (auto& c : clip_) {
      double b[6];
      laoVolume_.volume()->GetBounds(b);
      c->GetImplicitPlaneRepresentation()->PlaceWidget(b);
    }
    const HURange r = scalarRange(*ct_); // kept with the volume: the pipeline reads the same (VolumeStats.h)
    panel_->setRange(r.lo, r.hi);
    panel_->setHistogram(*volumeHistogram(*ct_), r.lo, r.hi); // the HU histogram behind the TF editors
    pushToPipeline();
    setView(ViewPreset::Anterior);
    status_->setText(QString("%1: %2 x %3 x %4%5")
                         .arg(path)
                         .arg(ct_->dims().x)
                         .arg(ct_->dims().y)
                         .arg(ct_->dims().z)
                         .arg(step > 1 ? QString(", shown on every %1 voxel (the memory limit)")
                                             .arg(step == 2   ? "2nd"
                                                  : step == 3 ? "3rd"
                                                              : "4th")
                                       : QString()));
    return true;
  } catch (const Error& e) {
    reportError(QString::fromStdString(e.what())); // the previous volume stays
    return false;
  }
}

bool ViewerWindow::setPresetName(const QString& nameOrPath) {
  return guarded([&] {
    Preset p = findPreset(nameOrPath.toStdString());
    p.lao.clipPlanes = preset_.lao.clipPlanes; // the user's planes and mode stay
    p.lao.clipMode = preset_.lao.clipMode;
    preset_ = p;
    presets_->setCurrentText(nameOrPath);
    showInPanel();
    if (ct_) pushToPipeline();
  });
}

void ViewerWindow::setParameters(const LAOParameters& p) {
  guarded([&] {
    p.validate();
    preset_.lao = p;
    showInPanel();
    if (ct_) pushToPipeline();
  });
}

bool ViewerWindow::setSettings(const Settings& s) {
  return guarded([&] {
    Settings t = s;
    t.lao.clipPlanes = preset_.lao.clipPlanes; // the planes belong to the 3D view's widgets
    t.validate();
    model_->setSettings(t);
    preset_.lao = t.lao;
    pipeline_.setSettings(t);
    laoVolume_.setShading(t.render());
    panel_->refresh();
    if (ct_ && t.sliceSubdivision != subdivisionRead_)
      openPath(path_);
    else if (ct_)
      pushToPipeline();
  });
}

const Settings& ViewerWindow::settings() const {
  return model_->settings();
}

// A clip plane, emission or absorption edit (and the main TF with full LOD) on a pass that re-lights regions.
bool ViewerWindow::regionChangeOnly() const {
  if (!pipeline_.relightsRegions()) return false;
  if (!(pipeline_.volumeProperty() == preset_.volumeProperty) && pipeline_.lod().mode == LODMode::Auto)
    return false;
  Settings now, next;
  now.lao = pipeline_.parameters();
  next.lao = preset_.lao;
  for (const ParameterField& f : parameterFields())
    if (f.isLAO() && f.invalidates != Invalidation::Region && !fieldEquals(f, now, next)) return false;
  return true;
}

void ViewerWindow::pushToPipeline() {
  const bool region = shown_.light && regionChangeOnly();
  pipeline_.setVolumeProperty(preset_.volumeProperty);
  pipeline_.setParameters(preset_.lao);
  laoVolume_.setTransferFunctions(preset_.volumeProperty, preset_.lao);
  laoVolume_.setClipPlanes(preset_.lao.clipPlanes);
  laoVolume_.setShading(model_->settings().render());
  if (region) {         // the shown light stays until the first light of the new state: its region at zero
    relighting_ = true; // directions, the rest unchanged (Pipeline.h)
    relightClock_.start();
  } else {
    // Light of the previous state is never shown: until the new light arrives, flat light (an open
    // surface's A = 1/2, so with exposure 2 the TF colour itself).
    laoVolume_.setLight(nullptr, static_cast<float>(0.5));
    releaseInBackground(std::move(shown_.light)); // hundreds of MB on a large CT: freed off the UI thread
    releaseInBackground(std::move(held_.snapshot.light));
    shown_ = {};
    held_ = {};
    progress_->setValue(0);
  }
  worker_->wake();
  render();
}

// The worker's step report: "re-lighting N% of the volume" while a region update runs; at its end, how long
// it took (a drag re-lights while that fits kDragRelightSeconds), and a move that waited goes out.
void ViewerWindow::onStepped(double relighting) {
  if (relighting > 0.0) {
    status_->setText(QString("re-lighting %1% of the volume").arg(std::max(1, qRound(100.0 * relighting))));
    return;
  }
  if (!relighting_) return;
  relighting_ = false;
  lastRelightSeconds_ = relightClock_.elapsed() / 1000.0;
  status_->setText(QString("re-lit in %1 s").arg(lastRelightSeconds_, 0, 'f', 2));
  if (std::exchange(dragMovePending_, false)) pushToPipeline();
}

void ViewerWindow::onLight() {
  PublishedLight r = worker_->take();
  if (!r.snapshot.light) return; // taken with an earlier signal
  // During a drag the light waits for the release: a refresh re-uploads the volume texture, a freeze the
  // drag would feel; the newest one is kept.
  if (interacting_ && !planeDrag_) // a plane drag shows its re-lit light as it comes
    held_ = std::move(r);
  else
    showLight(std::move(r));
}

void ViewerWindow::showLight(PublishedLight r) {
  const LightSnapshot& s = r.snapshot;
  // Light of an older state, or older than the one shown, is dropped.
  if (!s.light || s.generation != pipeline_.generation()) return;
  if (shown_.light && shown_.generation == s.generation && shown_.done >= s.done) return;
  laoVolume_.setLight(r.display);
  releaseInBackground(std::move(shown_.light));
  shown_ = s;
  ++lightUpdates_;
  render();
}

void ViewerWindow::onProgress(int done, int total) {
  progress_->setRange(0, std::max(1, total));
  progress_->setValue(done);
}

void ViewerWindow::onFailed(const QString& line) {
  reportError(line);
}

bool ViewerWindow::lightComplete() const {
  return shown_.light && shown_.total > 0 && shown_.done == shown_.total &&
         shown_.generation == const_cast<Pipeline&>(pipeline_).generation() && worker_->idle();
}

void ViewerWindow::setView(ViewPreset v) {
  if (!ct_) return;
  glm::ivec3 lo(0), hi = ct_->geometry.dims - 1;
  visibleIndexBox(*ct_, preset_.volumeProperty, &lo, &hi); // the tissue the TF shows; else the volume
  const Camera cam = Camera::fromView(v, ct_->geometry, Projection::Perspective, lo, hi);
  lao::vtk::applyCamera(cam, renderer_->GetActiveCamera());
  renderer_->ResetCameraClippingRange();
  render();
}

void ViewerWindow::resetCamera() {
  // Fits the visible tissue (the whole volume when the TF shows nothing), keeping the direction of view.
  if (!ct_) return;
  glm::ivec3 lo(0), hi = ct_->geometry.dims - 1;
  visibleIndexBox(*ct_, preset_.volumeProperty, &lo, &hi);
  double bounds[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 ijk((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    const glm::dvec3 lps = ct_->geometry.indexToPhysical(ijk);
    const glm::dvec3 ras = lao::vtk::lpsRAS(lps);
    for (int a = 0; a < 3; ++a) {
      bounds[2 * a] = std::min(bounds[2 * a], ras[a]);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], ras[a]);
    }
  }
  renderer_->ResetCamera(bounds);
  render();
}

void ViewerWindow::render() {
  window_->Render();
}

QImage ViewerWindow::grabView() {
  render();
  return view_->grabFramebuffer();
}

bool ViewerWindow::saveScreenshot(const QString& path) {
  const QImage img = grabView().convertToFormat(QImage::Format_RGB888);
  RGBImage out(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    std::copy(img.constScanLine(y), img.constScanLine(y) + 3 * img.width(), out.pixel(0, y));
  return guarded([&] {
    writePng(out, path.toStdString()); // atomic
  });
}

bool ViewerWindow::exportLight(const QString& path) {
  return guarded([&] {
    if (!shown_.light) throw Error("no LAO light yet: open a volume and wait for the first directions");
    writeLightVolume(*shown_.light, path.toStdString());
    status_->setText(QString("wrote %1 (%2 of %3 directions)").arg(path).arg(shown_.done).arg(shown_.total));
  });
}

bool ViewerWindow::saveParameters(const QString& path) {
  return guarded([&] {
    Preset p = preset_;
    p.hasVolumeProperty = p.hasLao = true;
    writePresetJson(p, path.toStdString());
  });
}

bool ViewerWindow::loadParameters(const QString& path) {
  return guarded([&] {
    const Preset p =
        path.endsWith(".vp") ? readSlicerVp(path.toStdString()) : readPresetJson(path.toStdString());
    if (p.hasVolumeProperty) preset_.volumeProperty = p.volumeProperty;
    if (p.hasLao) preset_.lao = p.lao;
    showInPanel();
    if (ct_) pushToPipeline();
  });
}

void ViewerWindow::setClipPlaneEnabled(int index, bool on) {
  if (index < 0 || index >= kClipPlanes || !ct_) return;
  clipOn_[index] = on;
  if (on) { // a new plane starts through the centre, facing the next axis
    auto* rep = clip_[index]->GetImplicitPlaneRepresentation();
    double b[6];
    laoVolume_.volume()->GetBounds(b);
    rep->SetOrigin(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
    rep->SetNormal(index == 0 ? 1 : 0, index == 1 ? 1 : 0, index == 2 ? 1 : 0);
  }
  clip_[index]->SetEnabled(on);
  updateClipPlanesFromWidgets(true);
}

void ViewerWindow::setClipMode(ClipMode mode) {
  preset_.lao.clipMode = mode;
  showInPanel();
  if (ct_) pushToPipeline();
}

void ViewerWindow::moveClipPlane(int index, const glm::dvec3& origin, const glm::dvec3& normal, bool commit) {
  if (index < 0 || index >= kClipPlanes) return;
  const glm::dvec3 o = lao::vtk::lpsRAS(origin), n = lao::vtk::lpsRAS(normal);
  auto* rep = clip_[index]->GetImplicitPlaneRepresentation();
  rep->SetOrigin(o.x, o.y, o.z);
  rep->SetNormal(n.x, n.y, n.z);
  // As the widget does while dragging, then on release.
  clip_[index]->InvokeEvent(commit ? vtkCommand::EndInteractionEvent : vtkCommand::InteractionEvent);
  render();
}

void ViewerWindow::updateClipPlanesFromWidgets(bool commit) {
  std::vector<ClipPlane> planes;
  for (int i = 0; i < kClipPlanes; ++i) {
    if (!clipOn_[i]) continue;
    double o[3], n[3];
    clip_[i]->GetImplicitPlaneRepresentation()->GetOrigin(o);
    clip_[i]->GetImplicitPlaneRepresentation()->GetNormal(n);
    planes.push_back(
        {lao::vtk::lpsRAS({o[0], o[1], o[2]}), lao::vtk::lpsRAS({n[0], n[1], n[2]})}); // RAS -> LPS
  }
  laoVolume_.setClipPlanes(planes); // the cut follows the drag at once
  planeDrag_ = !commit;
  if (!commit && lastRelightSeconds_ > kDragRelightSeconds) return; // too slow to follow: at the release
  preset_.lao.clipPlanes = planes;
  if (!commit && relighting_) { // the running region update first; the newest move then goes out
    dragMovePending_ = true;
    return;
  }
  dragMovePending_ = false;
  pushToPipeline(); // a region update (or a restart where the pass cannot) per move that goes out
}

} // namespace lao::viewer
