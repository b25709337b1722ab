#pragma once
// lao-viewer's main window: the LAO 3D view (VTK's GPU ray caster through Logic/LAOVTK, in a
// QVTKOpenGLNativeWidget), presets, clip planes and progressive LAO on a worker thread (lao::Pipeline).
// Public slots are the application's actions, so tests drive it as a user would.
#include "LAOCore/Camera.h"
#include "LAOIO/Presets.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOPipeline/PipelineWorker.h"
#include "LAOVTK/LAOVolumeRendering.h"

#include <QElapsedTimer>
#include <QMainWindow>

#include <vtkSmartPointer.h>

#include <array>
#include <functional>
#include <memory>

class QComboBox;
class QLabel;
class QProgressBar;
class QVTKOpenGLNativeWidget;
namespace lao::widgets {
class LAOPanel;
class ParametersModel;
} // namespace lao::widgets
class vtkGenericOpenGLRenderWindow;
class vtkImplicitPlaneWidget2;
class vtkObject;
class vtkRenderer;

namespace lao::viewer {

class ViewerWindow : public QMainWindow {
  Q_OBJECT
public:
  explicit ViewerWindow(QWidget* parent = nullptr);
  ~ViewerWindow() override;

  static constexpr int kClipPlanes = 3; // interactive planes (VTK's mapper takes up to 6)

  // Errors go to a modal dialog (the same one line the CLI prints); a test or --quit run sets a handler.
  void setErrorHandler(std::function<void(const QString&)> handler) { errorHandler_ = std::move(handler); }
  bool lightComplete() const; // the light of the current state is complete and shown
  std::shared_ptr<const Volume> volume() const { return ct_; }
  const Preset& preset() const { return preset_; }
  Pipeline& pipeline() { return pipeline_; }
  QImage grabView();                                 // the 3D view as rendered now
  int lightUpdates() const { return lightUpdates_; } // light snapshots shown so far
  static constexpr double kDragRelightSeconds =
      2.0; // a drag step re-lit within this: re-light while dragging
  const LightSnapshot& heldLight() const { return held_.snapshot; } // arrived during a drag, not yet shown
  widgets::ParametersModel* model() const { return model_; }        // what the panel edits
  bool loading() const { return loading_; }  // openPath() is reading (on a worker; this thread draws)
  int viewStep() const { return viewStep_; } // the view shows every viewStep-th voxel (the memory limit)
  const LightSnapshot& shownLight() const { return shown_; }

public slots:
  bool openPath(const QString& path); // DICOM folder (series chooser when several) or volume file
  bool setPresetName(const QString& nameOrPath);
  void setParameters(const lao::LAOParameters& p); // e.g. emission or clip planes from a script or panel
  // Every row of the field table at once (the command line's settings): the LAO parameters (the view's clip
  // planes stay), multiresolution, engine, slice subdivision (the volume is read again) and rendering.
  bool setSettings(const lao::Settings& s);
  const lao::Settings& settings() const;
  void setView(lao::ViewPreset view);
  void resetCamera();
  bool saveScreenshot(const QString& path);
  bool
  exportLight(const QString& path); // NRRD, as `lao compute` (on the view's grid when the limit thins it)
  bool saveParameters(const QString& path); // JSON, as --params
  bool loadParameters(const QString& path);
  void setClipPlaneEnabled(int index, bool on);
  void setClipMode(lao::ClipMode mode);
  // Moves plane `index` (LPS origin and normal) as a drag of its widget does: commit = the mouse release.
  void moveClipPlane(int index, const glm::dvec3& origin, const glm::dvec3& normal, bool commit);
  // A camera drag or plane drag in progress (the interactor's Start/EndInteractionEvent): light that
  // arrives during a camera drag is shown at the release; a plane drag shows its re-lit light as it comes.
  void setInteracting(bool on);

private slots:
  void onLight(); // the worker's mailbox has light
  void onProgress(int done, int total);
  void onStepped(double relighting); // a region update's share of the points (0: none running)
  bool regionChangeOnly() const;     // preset_ differs from the pipeline's state in region rows only
  void onFailed(const QString& line);

private:
  void buildUi();
  void buildMenus();
  void reportError(const QString& line);
  bool guarded(const std::function<void()>& action); // runs it; a lao::Error becomes reportError, false
  void pushToPipeline();                             // the preset's TFs, LAO parameters and clip planes
  void showInPanel(); // the preset, LOD and engine in the panel (the model's owner setters: no signals)
  void connectPanel();
  void updateClipPlanesFromWidgets(bool commit);
  void render();
  void showLight(PublishedLight r);
  void observeInteraction(vtkObject* o); // Start/EndInteractionEvent -> setInteracting

  Pipeline pipeline_;
  std::unique_ptr<PipelineWorker> worker_;
  std::shared_ptr<const Volume> ct_;
  QString path_;            // what ct_ was read from
  int subdivisionRead_ = 0; // the slice subdivision it was read with
  Preset preset_;
  lao::vtk::LAOVolume laoVolume_;
  QVTKOpenGLNativeWidget* view_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  std::array<vtkSmartPointer<vtkImplicitPlaneWidget2>, kClipPlanes> clip_;
  std::array<bool, kClipPlanes> clipOn_{};
  widgets::ParametersModel* model_ = nullptr;
  widgets::LAOPanel* panel_ = nullptr;
  QComboBox* presets_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  std::function<void(const QString&)> errorHandler_;
  LightSnapshot shown_;
  PublishedLight held_; // arrived during a drag
  bool interacting_ = false;
  bool loading_ = false;
  int viewStep_ = 1;
  int lightUpdates_ = 0;
  // Re-lighting during a clip plane drag (Pipeline.h, "Re-lighting a region"): on while a drag step's
  // region update completes within kDragRelightSeconds; a move while one runs waits for it.
  bool planeDrag_ = false, dragMovePending_ = false, relighting_ = false;
  double lastRelightSeconds_ = 0.0;
  QElapsedTimer relightClock_;
};

} // namespace lao::viewer
