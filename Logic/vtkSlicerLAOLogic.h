#ifndef __vtkSlicerLAOLogic_h
#define __vtkSlicerLAOLogic_h
// Slicer-mode facade of the engine (docs/ARCHITECTURE.md, "Slicer layer"): for the active parameters node
// it drives one lao::Pipeline from the scene and writes the incident light into a vector volume node.
//
// What the scene tells the pipeline, each at its own invalidation level: the volume node's image and
// IJKToRAS (data), the volume property node's TF (main TF), the parameters node (LAO parameters, clip
// planes from the referenced plane nodes, multiresolution, engine). Node events only record the change.
// LAO runs on a worker thread (lao::PipelineWorker), never on the thread that owns the scene: Step()
// forwards the recorded changes to the pipeline, wakes the worker and swaps in the light it published
// (progressive, Eq. 9) — a module calls Step(0) from a timer, a script calls Compute(). MRML nodes are only
// touched by the thread that calls Step() (Slicer's main thread).

#include "vtkSlicerLAOModuleLogicExport.h"

// Slicer includes
#include <vtkSlicerModuleLogic.h>

// VTK includes
#include <vtkWeakPointer.h>

// STD includes
#include <array>
#include <cstdint>
#include <memory>
#include <string>

class vtkMRMLLAOParametersNode;
class vtkMRMLScalarVolumeNode;
class vtkMRMLShaderPropertyNode;
class vtkMRMLVectorVolumeNode;
class vtkMRMLVolumePropertyNode;
class vtkMRMLVolumeRenderingDisplayNode;
namespace lao {
class Pipeline;
class PipelineWorker;
struct RenderSettings;
namespace vtk {
class LAOPresentation;
}
} // namespace lao

#include "LAOCore/DisplayVolume.h" // lao::LightVolume, lao::DisplayVolume

class VTK_SLICER_LAO_MODULE_LOGIC_EXPORT vtkSlicerLAOLogic : public vtkSlicerModuleLogic {
public:
  static vtkSlicerLAOLogic* New();
  vtkTypeMacro(vtkSlicerLAOLogic, vtkSlicerModuleLogic);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Adds a parameter node with default parameters to the scene, referencing \a volume (may be null).
  /// Returns null (and reports why) when there is no scene.
  vtkMRMLLAOParametersNode* CreateParametersNode(vtkMRMLScalarVolumeNode* volume);

  /// What a Slicer user expects after picking \a volume for \a node: the node references it and, when it
  /// has no volume property node (the main TF) yet, takes the volume's volume rendering property — the
  /// Volume Rendering module's logic (the application logic's "VolumeRendering" module logic) creates the
  /// default volume rendering nodes, hidden, if the volume has none, and their property gets the TF of
  /// \a preset (a built-in or 3D Slicer preset name; its LAO parameters go to the node) — or, without that
  /// logic, a new volume property node with the preset's TF. Returns the node's volume property node;
  /// null when it cannot be made (GetLastError() says why).
  vtkMRMLVolumePropertyNode* SetInputVolume(vtkMRMLLAOParametersNode* node, vtkMRMLScalarVolumeNode* volume,
                                            const char* preset);
  /// The preset's main TF into the node's volume property node (when it has one and the preset a TF) and
  /// its LAO parameters into the node (clip planes and clip mode stay). False (GetLastError) when the preset
  /// is unknown.
  bool ApplyPreset(vtkMRMLLAOParametersNode* node, const char* preset);

  /// The parameters node LAO is computed for (observed with its volume and volume property nodes).
  void SetActiveParametersNode(vtkMRMLLAOParametersNode* node);
  vtkMRMLLAOParametersNode* GetActiveParametersNode();

  /// Forwards the scene's changes to the worker, waits up to \a seconds for it to publish light (0: not at
  /// all) and writes what it published into the light volume node (and the 3D views' nodes). Returns 1
  /// when the light of the current state is complete and shown, 0 while directions remain, -1 on an error
  /// (GetLastError() says it in one line; nothing is written). Never computes on the calling thread.
  int Step(double seconds);
  /// Step() until complete (blocking). Returns false on an error.
  bool Compute();
  /// k of K directions of the light shown; K is the ray set's size before the first light.
  int GetNumberOfDirectionsDone();
  int GetNumberOfDirections();
  /// LAO passes started from zero directions so far (each parameter change that needs one adds one).
  long GetNumberOfLAORestarts();
  /// Clip plane and emission/absorption TF changes re-lit only where they reach, so far (not restarts).
  long GetNumberOfRegionUpdates();
  const char* GetLastError();
  /// Why the engine was chosen, in words (after the first Step()).
  const char* GetEngineReason();
  /// What auto LOD chose (levels, the data reduction), "full resolution" without it, and the view's
  /// step when the memory limit thins it (after the first Step()).
  const char* GetLODSummary();

  /// The incident light (3 float components, RGB) on the input's grid (slices subdivided), created at the
  /// first Step() and named "<volume> LAO light"; null before. When the 3D views of the whole grid would
  /// be over the node's memory limit (maxMemoryMB), on every GetViewStep()-th voxel of it (the render
  /// volume too; its HU low-pass filtered first, lao::displayHU).
  vtkMRMLVectorVolumeNode* GetLightVolumeNode();
  int GetViewStep();

  /// Shows LAO in the 3D views through 3D Slicer's own volume rendering (the Volume Rendering module's
  /// nodes; its logic registers them): a render volume "<volume> LAO render" (HU and the light RGB, four
  /// int16 components, on the light's grid; voxels the clip planes remove are masked), a GPU ray cast
  /// display node, a volume property node and a shader property node with the LAO shading, all made by
  /// lao::vtk::LAOPresentation. Rebuilt only when new light arrives. Off hides the display node. False
  /// (GetLastError) when the nodes cannot be made.
  bool SetShowInThreeDViews(bool show);
  bool GetShowInThreeDViews();
  vtkMRMLVectorVolumeNode* GetRenderVolumeNode();
  vtkMRMLVolumeRenderingDisplayNode* GetRenderDisplayNode();

  /// The look of the 3D views: "lao+phong" (the default: LAO with the normalised diffuse term, as
  /// `lao render`), "lao", "phong" or "none": the active parameters node's "shading" row. The node's
  /// "sliceSubdivision" row sets the linear slices put between every two of the input for the light (0 =
  /// auto; a change reloads the volume; the light and render volumes then have (slices - 1) n + 1 slices).
  void SetShading(const char* shading);
  const char* GetShading();

#ifndef __VTK_WRAP__
  lao::Pipeline& GetPipeline();
  /// Render settings of the 3D views' LAO shading: shading, exposure, light read, jitter and emission are
  /// written to the active parameters node (its rows), the rest kept here.
  void SetRenderSettings(const lao::RenderSettings& settings);
  const lao::RenderSettings& GetRenderSettings() const;
#endif

protected:
  vtkSlicerLAOLogic();
  ~vtkSlicerLAOLogic() override;

  /// Called by vtkMRMLAbstractLogic each time a scene is set.
  void RegisterNodes() override;
  void SetMRMLSceneInternal(vtkMRMLScene* newScene) override;
  void OnMRMLSceneEndClose() override;
  void OnMRMLSceneNodeRemoved(vtkMRMLNode* node) override;
  void ProcessMRMLNodesEvents(vtkObject* caller, unsigned long event, void* callData) override;

private:
  vtkSlicerLAOLogic(const vtkSlicerLAOLogic&) = delete;
  void operator=(const vtkSlicerLAOLogic&) = delete;

  void ObserveInputs(); // the active node's volume and volume property (references may change)
  bool SyncPipeline();  // scene -> pipeline; false (LastError set) when an input is unusable
  bool SyncVolume();
  void ShowPublished(); // the worker's light -> light volume node (and the 3D views' nodes)
  void WriteLight(std::shared_ptr<const lao::LightVolume> light);
  bool UpdateRendering(); // the presentation of the last light -> render volume and its nodes
  bool EnsureRenderNodes();
  void ApplyRenderSettings(const lao::RenderSettings& settings);
  void Fail(const std::string& line);

  std::unique_ptr<lao::Pipeline> Pipeline;
  std::unique_ptr<lao::PipelineWorker> Worker; // after the pipeline: joined before it goes
  std::unique_ptr<lao::vtk::LAOPresentation> Presentation;
  std::unique_ptr<lao::RenderSettings> Settings;
  std::shared_ptr<const lao::LightVolume> ShownLight; // what the light volume node's image reads in place
  std::uint64_t ShownGeneration = 0;
  std::uint64_t FailedGeneration = 0; // the state whose worker error was reported
  std::uint64_t JobsPosted = 0;       // volumes handed to the worker (SyncVolume); its status counts them
  lao::DisplayVolume ShownDisplay;
  // Held (registered) by the node observer manager while observed; released by SetActiveParametersNode(0).
  vtkMRMLLAOParametersNode* ParametersNode = nullptr;
  vtkMRMLScalarVolumeNode* ObservedVolume = nullptr;
  vtkMRMLVolumePropertyNode* ObservedVolumeProperty = nullptr;
  vtkWeakPointer<vtkMRMLVectorVolumeNode> LightVolumeNode;
  bool ShowInThreeDViews = false;
  vtkWeakPointer<vtkMRMLVectorVolumeNode> RenderVolumeNode;
  vtkWeakPointer<vtkMRMLVolumeRenderingDisplayNode> RenderDisplayNode;
  vtkWeakPointer<vtkMRMLVolumePropertyNode> RenderPropertyNode;
  vtkWeakPointer<vtkMRMLShaderPropertyNode> ShaderPropertyNode;
  vtkMTimeType VolumeMTime = 0;            // image data of the volume the pipeline holds
  std::array<double, 16> VolumeIJKToRAS{}; // and its geometry
  int SliceSubdivision = -1;               // the node's row the volume was converted with (0: auto)
  int SlicesSubdivided = 1;                // applied to the volume the pipeline holds
  int ViewStep = 1; // the light and render volumes hold every ViewStep-th voxel (the memory limit)
  bool InputsChanged = true;
  int Done = 0, Total = 0;
  std::string LastError, EngineReason, LODSummary;
};

#endif
