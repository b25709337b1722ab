#ifndef __vtkMRMLLAOParametersNode_h
#define __vtkMRMLLAOParametersNode_h
// MRML node holding one lao::Settings: the LAO parameters and every other setting of the field table
// (multiresolution, engine, slice subdivision, rendering). Read, write, copy and print go through
// Settings::toAttributes() / fromAttributes(), so they stay symmetric and a row added to the table
// (ParameterTable.h) is saved with the scene with no change here (docs/ARCHITECTURE.md, "Slicer layer").
//
// Scripting (Python in 3D Slicer): SetParameter(name, text) / GetParameter(name) for every row by its
// attribute name (GetParameterNames() lists them, as vtkMRMLScriptedModuleNode's parameters), validated by
// the table; typed Set/Get for the common ones; the emission colour, emission strength and absorption
// opacity are VTK function objects the node owns and observes: editing one fires the node's Modified once
// (StartModify/EndModify batches several edits). Coordinates seen from Slicer are RAS; the parameters
// inside are LPS (RAS = (-L, -P, S)).
//
// Clip planes: Markups plane nodes referenced with the role "clipPlane" (several). While any is referenced
// the node's clip planes are those planes (each keeps the half-space its normal points into) and follow
// them when they move; without references the saved planes stay.

#include "vtkSlicerLAOModuleMRMLExport.h"

// MRML includes
#include <vtkMRMLNode.h>

// VTK includes
#include <vtkSmartPointer.h>

// LAO includes
#include "LAOCore/Settings.h"

// STD includes
#include <string>
#include <vector>

class vtkColorTransferFunction;
class vtkMRMLMarkupsPlaneNode;
class vtkMRMLScalarVolumeNode;
class vtkPiecewiseFunction;

class VTK_SLICER_LAO_MODULE_MRML_EXPORT vtkMRMLLAOParametersNode : public vtkMRMLNode {
public:
  static vtkMRMLLAOParametersNode* New();
  vtkTypeMacro(vtkMRMLLAOParametersNode, vtkMRMLNode);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkMRMLNode* CreateNodeInstance() override;
  const char* GetNodeTagName() override { return "LAOParameters"; }

  /// Attributes absent from the file keep their values; an invalid one is reported with vtkErrorMacro and
  /// leaves the node unchanged.
  void ReadXMLAttributes(const char** atts) override;
  void WriteXML(ostream& of, int indent) override;
  vtkMRMLCopyContentMacro(vtkMRMLLAOParametersNode);
  void ProcessMRMLEvents(vtkObject* caller, unsigned long event, void* callData) override;

  /// LAO radius R in mm (Eq. 3).
  void SetRadius(double mm);
  double GetRadius();
  /// Ray offset a in mm (Eq. 3): below the radius.
  void SetOffset(double mm);
  double GetOffset();
  /// Base step as a fraction of the smallest voxel spacing.
  void SetStepFactor(double factor);
  double GetStepFactor();
  /// Ray set: family ("octahedron-vertices", "icosahedron-faces", ...: lao::RayFamily) and subdivision level.
  void SetRayFamily(const char* family);
  const char* GetRayFamily();
  void SetRaySubdivision(int level);
  int GetRaySubdivision();
  /// Directions of the current ray set.
  int GetNumberOfRays();
  /// Directional weighting (Eq. 7): bias in [0, 1) and the direction light comes from (RAS).
  void SetWeightBias(double bias);
  double GetWeightBias();
  void SetWeightDirectionRAS(double r, double a, double s);
  void GetWeightDirectionRAS(double direction[3]);
  /// "cropped" or "context".
  void SetClipMode(const char* mode);
  const char* GetClipMode();
  /// Number of clip planes in effect (from the referenced plane nodes, or saved).
  int GetNumberOfClipPlanes();

  /// Emission (Eq. 8): on/off, gain, and the TF objects (over HU).
  void SetEmissionEnabled(bool enabled);
  bool GetEmissionEnabled();
  void SetEmissionGain(double gain);
  double GetEmissionGain();
  vtkColorTransferFunction* GetEmissionColor();
  vtkPiecewiseFunction* GetEmissionStrength();
  /// Absorption TF (Eq. 6): opacities used by the LAO pass only.
  void SetAbsorptionEnabled(bool enabled);
  bool GetAbsorptionEnabled();
  vtkPiecewiseFunction* GetAbsorptionOpacity();

  /// Any setting by its attribute name ("radius", "multiresolutionBudgetMB", "shading"...), as text in the
  /// scene file's form. SetParameter validates (one error naming the setting and its range; the node keeps
  /// its value) and returns whether the value was taken. GetParameter of an unknown name is "".
  bool SetParameter(const std::string& name, const std::string& value);
  std::string GetParameter(const std::string& name);
  std::vector<std::string> GetParameterNames();

  /// Multiresolution: "full" or "auto" (the LOD chosen under the budget, MB).
  void SetMultiresolution(const char* mode);
  const char* GetMultiresolution();
  void SetMultiresolutionBudgetMB(double megabytes);
  double GetMultiresolutionBudgetMB();
  /// Engine: "auto", "cpu" or "gl".
  void SetEngine(const char* engine);
  const char* GetEngine();

  /// Input volume (role "volume").
  void SetAndObserveVolumeNodeID(const char* volumeNodeID);
  const char* GetVolumeNodeID();
  vtkMRMLScalarVolumeNode* GetVolumeNode();

  /// Main transfer function (role "volumeProperty"), a vtkMRMLVolumePropertyNode of the VolumeRendering
  /// module. Returned as vtkMRMLNode so that this library does not link VolumeRendering's MRML library.
  void SetAndObserveVolumePropertyNodeID(const char* volumePropertyNodeID);
  const char* GetVolumePropertyNodeID();
  vtkMRMLNode* GetVolumePropertyNode();

  /// Clip planes (role "clipPlane"): Markups plane nodes.
  void AddAndObserveClipPlaneNodeID(const char* planeNodeID);
  void RemoveClipPlaneNodeID(const char* planeNodeID);
  void RemoveAllClipPlaneNodeIDs();
  int GetNumberOfClipPlaneNodes();
  vtkMRMLMarkupsPlaneNode* GetNthClipPlaneNode(int n);

#ifndef __VTK_WRAP__ // lao:: types are not Python-wrappable
  const lao::LAOParameters& GetParameters() const {
    return this->Settings.lao;
  }
  const lao::Settings& GetSettings() const {
    return this->Settings;
  }
  /// Validate first; return false (and keep the current values) when validation fails.
  bool SetParameters(const lao::LAOParameters& parameters);
  bool SetSettings(const lao::Settings& settings);
#endif

  static const char* VolumeReferenceRole;
  static const char* VolumePropertyReferenceRole;
  static const char* ClipPlaneReferenceRole;

protected:
  vtkMRMLLAOParametersNode();
  ~vtkMRMLLAOParametersNode() override;
  vtkMRMLLAOParametersNode(const vtkMRMLLAOParametersNode&) = delete;
  void operator=(const vtkMRMLLAOParametersNode&) = delete;

  void OnNodeReferenceAdded(vtkMRMLNodeReference* reference) override;
  void OnNodeReferenceRemoved(vtkMRMLNodeReference* reference) override;
  void OnNodeReferenceModified(vtkMRMLNodeReference* reference) override;

private:
#ifndef __VTK_WRAP__
  template <typename Edit> void EditParameters(const char* what, Edit edit);
  void PushFunctionsToVTK();                     // lao -> the observed VTK objects, without feedback
  void PullFunctionFromVTK(vtkObject* function); // an edited VTK object -> lao
  void UpdateClipPlanesFromNodes();
#endif
  lao::Settings Settings;
  std::string Text; // what the const char* getters of enum rows return
  vtkSmartPointer<vtkColorTransferFunction> EmissionColor;
  vtkSmartPointer<vtkPiecewiseFunction> EmissionStrength;
  vtkSmartPointer<vtkPiecewiseFunction> AbsorptionOpacity;
  bool PushingToVTK = false;
};

#endif
