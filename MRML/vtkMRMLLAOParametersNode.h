#ifndef __vtkMRMLLAOParametersNode_h
#define __vtkMRMLLAOParametersNode_h
// MRML node holding one lao::Settings: the LAO parameters and every other setting of the field table
// (multiresolution, engine, slice subdivision, rendering). Read, write, copy and print go through
// Settings::toAttributes() / fromAttributes(), so they stay symmetric and a row added to the table
// (ParameterTable.h) is saved with the scene with no change here (docs/ARCHITECTURE.md, "Slicer layer").
//
// Scripting (Python in 3D Slicer): every row of the table by its attribute name, as
// vtkMRMLScriptedModuleNode's parameters: SetParameter(name, text or number), GetParameter(name) (text),
// GetNumericParameter(name), GetParameterNames(); validated by the table, so no setting has a hand-written
// accessor here. Only what is not one row has its own: the weight direction in RAS, the derived ray count,
// the clip plane nodes and the transfer functions. The emission colour, emission strength and absorption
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

  /// Any setting by its attribute name ("radius", "multiresolutionBudgetMB", "shading"...): as text in the
  /// scene file's form, or as a number (a bool row takes 0/1, an enum row its index). SetParameter
  /// validates (one error naming the setting and its range; the node keeps its value) and returns whether
  /// the value was taken. GetParameter of an unknown name is ""; GetNumericParameter of an unknown or
  /// non-numeric one is NaN.
  bool SetParameter(const std::string& name, const std::string& value);
  bool SetParameter(const std::string& name, double value);
  std::string GetParameter(const std::string& name);
  double GetNumericParameter(const std::string& name);
  std::vector<std::string> GetParameterNames();
  /// Base step as a fraction of the smallest voxel spacing.
  /// Directions of the current ray set (rayFamily, raySubdivision).
  int GetNumberOfRays();
  /// The direction light comes from for the weighting (Eq. 7), in RAS (the row weightDirection is LPS).
  void SetWeightDirectionRAS(double r, double a, double s);
  void GetWeightDirectionRAS(double direction[3]);
  /// Number of clip planes in effect (from the referenced plane nodes, or saved).
  int GetNumberOfClipPlanes();
  /// The TF objects, over HU: emission (Eq. 8) colour and strength, absorption opacity (Eq. 6).
  vtkColorTransferFunction* GetEmissionColor();
  vtkPiecewiseFunction* GetEmissionStrength();
  vtkPiecewiseFunction* GetAbsorptionOpacity();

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
  template <typename Apply> bool EditSetting(const std::string& name, Apply apply);
  void PushFunctionsToVTK();                     // lao -> the observed VTK objects, without feedback
  void PullFunctionFromVTK(vtkObject* function); // an edited VTK object -> lao
  void UpdateClipPlanesFromNodes();
#endif
  lao::Settings Settings;
  vtkSmartPointer<vtkColorTransferFunction> EmissionColor;
  vtkSmartPointer<vtkPiecewiseFunction> EmissionStrength;
  vtkSmartPointer<vtkPiecewiseFunction> AbsorptionOpacity;
  bool PushingToVTK = false;
};

#endif
