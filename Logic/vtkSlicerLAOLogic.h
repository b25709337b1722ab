#ifndef __vtkSlicerLAOLogic_h
#define __vtkSlicerLAOLogic_h
// Slicer-mode facade of the engine (docs/ARCHITECTURE.md, "Slicer layer"): for the active parameters node
// it drives one lao::Pipeline from the scene and writes the incident light into a vector volume node.
//
// What the scene tells the pipeline, each at its own invalidation level: the volume node's image and
// IJKToRAS (data), the volume property node's TF (main TF), the parameters node (LAO parameters, clip
// planes from the referenced plane nodes, multiresolution, engine). Node events only record the change;
// Step() applies it and computes (progressive, Eq. 9): a module calls Step() from a timer, a script calls
// Compute(). The pipeline runs on the thread that calls Step() (Slicer's main thread).

#include "vtkSlicerLAOModuleLogicExport.h"

// Slicer includes
#include <vtkSlicerModuleLogic.h>

// VTK includes
#include <vtkWeakPointer.h>

// STD includes
#include <array>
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
}

class VTK_SLICER_LAO_MODULE_LOGIC_EXPORT vtkSlicerLAOLogic : public vtkSlicerModuleLogic {
public:
  static vtkSlicerLAOLogic* New();
  vtkTypeMacro(vtkSlicerLAOLogic, vtkSlicerModuleLogic);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Adds a parameter node with default parameters to the scene, referencing \a volume (may be null).
  /// Returns null (and reports why) when there is no scene.
  vtkMRMLLAOParametersNode* CreateParametersNode(vtkMRMLScalarVolumeNode* volume);

  /// The parameters node LAO is computed for (observed with its volume and volume property nodes).
  void SetActiveParametersNode(vtkMRMLLAOParametersNode* node);
  vtkMRMLLAOParametersNode* GetActiveParametersNode();

  /// Computes ray directions for about \a seconds (at least one while any remain) and writes the light so
  /// far into the light volume node. Returns 1 when the light of the current state is complete, 0 while
  /// directions remain, -1 on an error (GetLastError() says it in one line; nothing is written).
  int Step(double seconds);
  /// Step() until complete (blocking). Returns false on an error.
  bool Compute();
  /// k of K directions of the current light.
  int GetNumberOfDirectionsDone();
  int GetNumberOfDirections();
  /// LAO passes started from zero directions so far (each parameter change that needs one adds one).
  long GetNumberOfLAORestarts();
  const char* GetLastError();
  /// Why the engine was chosen, in words (after the first Step()).
  const char* GetEngineReason();

  /// Linear slices put between every two of the input for the LAO light (lao::sliceSubdivision: 0 = auto,
  /// the default: the slice spacing over the in-plane spacing, rounded, 1 below 1.5; 1 = off; up to 4).
  /// Thick slices otherwise show stripes at the slice period. The light and render volumes then have
  /// (slices - 1) n + 1 slices in the input's physical extent. A change reloads the volume.
  void SetSliceSubdivision(int n);
  int GetSliceSubdivision();

  /// The incident light (3 float components, RGB) on the input's grid (slices subdivided), created at the
  /// first Step() and named "<volume> LAO light"; null before.
  vtkMRMLVectorVolumeNode* GetLightVolumeNode();

  /// Shows LAO in the 3D views through 3D Slicer's own volume rendering (the Volume Rendering module's
  /// nodes; its logic registers them): a render volume "<volume> LAO render" (HU and the light, two
  /// independent components, on the input's grid), a GPU ray cast display node, a volume property node
  /// (component 0: the main TF; component 1: the emission) and a shader property node with the LAO shading.
  /// Updated at each Step(). Off hides the display node. False (GetLastError) when the nodes cannot be made.
  bool SetShowInThreeDViews(bool show);
  bool GetShowInThreeDViews();
  vtkMRMLVectorVolumeNode* GetRenderVolumeNode();
  vtkMRMLVolumeRenderingDisplayNode* GetRenderDisplayNode();

#ifndef __VTK_WRAP__
  lao::Pipeline& GetPipeline();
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
  void WriteLight();      // pipeline light -> light volume node
  bool UpdateRendering(); // pipeline light -> render volume and its volume rendering nodes
  void Fail(const std::string& line);

  std::unique_ptr<lao::Pipeline> Pipeline;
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
  int SliceSubdivision = 0;                // requested (0: auto)
  int SlicesSubdivided = 1;                // applied to the volume the pipeline holds
  bool InputsChanged = true;
  int Done = 0, Total = 0;
  std::string LastError, EngineReason;
};

#endif
