#include "vtkMRMLLAOParametersNode.h"

// LAO includes
#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"
#include "LAOCore/RayDirections.h"
#include "LAOVTK/VTKAdapters.h"

// MRML includes
#include <vtkMRMLMarkupsNode.h>
#include <vtkMRMLMarkupsPlaneNode.h>
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLTransformableNode.h>

// VTK includes
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>

// STD includes
#include <cmath>
#include <exception>

namespace {
glm::dvec3 rasToLPS(const double v[3]) {
  return lao::vtk::lpsRAS(glm::dvec3(v[0], v[1], v[2]));
}
} // namespace

//----------------------------------------------------------------------------
vtkMRMLNodeNewMacro(vtkMRMLLAOParametersNode);

const char* vtkMRMLLAOParametersNode::VolumeReferenceRole = "volume";
const char* vtkMRMLLAOParametersNode::VolumePropertyReferenceRole = "volumeProperty";
const char* vtkMRMLLAOParametersNode::ClipPlaneReferenceRole = "clipPlane";

//----------------------------------------------------------------------------
vtkMRMLLAOParametersNode::vtkMRMLLAOParametersNode()
    : EmissionColor(vtkSmartPointer<vtkColorTransferFunction>::New()),
      EmissionStrength(vtkSmartPointer<vtkPiecewiseFunction>::New()),
      AbsorptionOpacity(vtkSmartPointer<vtkPiecewiseFunction>::New()) {
  this->AddNodeReferenceRole(VolumeReferenceRole, "volumeNodeRef");
  this->AddNodeReferenceRole(VolumePropertyReferenceRole, "volumePropertyNodeRef");
  // A plane moves through its control points (PointModifiedEvent) or its parent transform.
  vtkNew<vtkIntArray> planeEvents;
  planeEvents->InsertNextValue(vtkCommand::ModifiedEvent);
  planeEvents->InsertNextValue(vtkMRMLMarkupsNode::PointModifiedEvent);
  planeEvents->InsertNextValue(vtkMRMLTransformableNode::TransformModifiedEvent);
  this->AddNodeReferenceRole(ClipPlaneReferenceRole, "clipPlaneNodeRef", planeEvents);
  for (vtkObject* f :
       {static_cast<vtkObject*>(this->EmissionColor), static_cast<vtkObject*>(this->EmissionStrength),
        static_cast<vtkObject*>(this->AbsorptionOpacity)})
    this->MRMLObserverManager->ObserveObject(f); // ModifiedEvent
  this->PushFunctionsToVTK();
}

//----------------------------------------------------------------------------
vtkMRMLLAOParametersNode::~vtkMRMLLAOParametersNode() {
  for (vtkObject* f :
       {static_cast<vtkObject*>(this->EmissionColor), static_cast<vtkObject*>(this->EmissionStrength),
        static_cast<vtkObject*>(this->AbsorptionOpacity)})
    this->MRMLObserverManager->RemoveObjectEvents(f);
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::ReadXMLAttributes(const char** atts) {
  MRMLNodeModifyBlocker blocker(this);
  this->Superclass::ReadXMLAttributes(atts);

  // Pass every pair on: fromAttributes() ignores keys it does not know (id, name, references...) and keeps
  // the current value of every key the file lacks.
  lao::AttributeMap attributes;
  for (const char** att = atts; att[0] != nullptr && att[1] != nullptr; att += 2) attributes[att[0]] = att[1];
  try {
    this->SetSettings(lao::Settings::fromAttributes(attributes, this->Settings));
  } catch (const std::exception& e) {
    vtkErrorMacro("ReadXMLAttributes: " << e.what() << " (the node keeps its previous values)");
  }
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::WriteXML(ostream& of, int nIndent) {
  this->Superclass::WriteXML(of, nIndent);
  // Values are already decoded when ReadXMLAttributes receives them, so encoding here is symmetric.
  for (const auto& [key, value] : this->Settings.toAttributes())
    of << " " << key << "=\"" << this->XMLAttributeEncodeString(value) << "\"";
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::CopyContent(vtkMRMLNode* anode, bool deepCopy /*=true*/) {
  MRMLNodeModifyBlocker blocker(this);
  this->Superclass::CopyContent(anode, deepCopy);
  vtkMRMLLAOParametersNode* node = vtkMRMLLAOParametersNode::SafeDownCast(anode);
  if (node) this->SetSettings(node->Settings);
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  for (const auto& [key, value] : this->Settings.toAttributes()) os << indent << key << ": " << value << "\n";
}

//----------------------------------------------------------------------------
bool vtkMRMLLAOParametersNode::SetSettings(const lao::Settings& settings) {
  try {
    settings.validate();
  } catch (const std::exception& e) {
    vtkErrorMacro("SetSettings: " << e.what() << " (the node keeps its previous values)");
    return false;
  }
  if (settings == this->Settings) return true;
  this->Settings = settings;
  this->PushFunctionsToVTK();
  this->Modified();
  return true;
}

//----------------------------------------------------------------------------
template <typename Apply> bool vtkMRMLLAOParametersNode::EditSetting(const std::string& name, Apply apply) {
  const lao::ParameterField* f = lao::findParameterField(name);
  if (!f) {
    vtkErrorMacro("SetParameter: no setting '" << name << "' (GetParameterNames() lists them)");
    return false;
  }
  lao::Settings s = this->Settings;
  try {
    apply(*f, s);
  } catch (const std::exception& e) {
    vtkErrorMacro("SetParameter: " << e.what() << " (unchanged)");
    return false;
  }
  return this->SetSettings(s);
}

bool vtkMRMLLAOParametersNode::SetParameter(const std::string& name, const std::string& value) {
  return this->EditSetting(
      name, [&](const lao::ParameterField& f, lao::Settings& s) { lao::parseField(f, s, value); });
}

bool vtkMRMLLAOParametersNode::SetParameter(const std::string& name, double value) {
  return this->EditSetting(
      name, [&](const lao::ParameterField& f, lao::Settings& s) { lao::setNumericValue(f, s, value); });
}

double vtkMRMLLAOParametersNode::GetNumericParameter(const std::string& name) {
  const lao::ParameterField* f = lao::findParameterField(name);
  try {
    if (f) return lao::numericValue(*f, this->Settings);
  } catch (const std::exception&) {
  }
  return std::nan("");
}

std::string vtkMRMLLAOParametersNode::GetParameter(const std::string& name) {
  const lao::ParameterField* f = lao::findParameterField(name);
  return f ? lao::formatField(*f, this->Settings) : std::string();
}

std::vector<std::string> vtkMRMLLAOParametersNode::GetParameterNames() {
  std::vector<std::string> names;
  for (const lao::ParameterField& f : lao::parameterFields()) names.push_back(f.key);
  return names;
}

//----------------------------------------------------------------------------
bool vtkMRMLLAOParametersNode::SetParameters(const lao::LAOParameters& parameters) {
  lao::Settings s = this->Settings;
  s.lao = parameters;
  return this->SetSettings(s);
}

//----------------------------------------------------------------------------
template <typename Edit> void vtkMRMLLAOParametersNode::EditParameters(const char* what, Edit edit) {
  lao::LAOParameters p = this->Settings.lao;
  try {
    edit(p);
  } catch (const std::exception& e) {
    vtkErrorMacro(<< what << ": " << e.what() << " (unchanged)");
    return;
  }
  this->SetParameters(p);
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::PushFunctionsToVTK() {
  // The VTK objects mirror the lao TFs; their ModifiedEvents while we fill them are not edits.
  this->PushingToVTK = true;
  lao::vtk::toVTK(this->Settings.lao.emission.color, this->EmissionColor);
  lao::vtk::toVTK(this->Settings.lao.emission.strength, this->EmissionStrength);
  lao::vtk::toVTK(this->Settings.lao.absorption.opacity, this->AbsorptionOpacity);
  this->PushingToVTK = false;
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::PullFunctionFromVTK(vtkObject* function) {
  lao::LAOParameters p = this->Settings.lao;
  if (function == this->EmissionColor.GetPointer())
    p.emission.color = lao::vtk::fromVTK(this->EmissionColor.GetPointer());
  else if (function == this->EmissionStrength.GetPointer())
    p.emission.strength = lao::vtk::fromVTK(this->EmissionStrength.GetPointer());
  else
    p.absorption.opacity = lao::vtk::fromVTK(this->AbsorptionOpacity.GetPointer());
  if (!this->SetParameters(p)) this->PushFunctionsToVTK(); // an invalid edit is undone in the object too
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::ProcessMRMLEvents(vtkObject* caller, unsigned long event, void* callData) {
  if (caller == this->EmissionColor.GetPointer() || caller == this->EmissionStrength.GetPointer() ||
      caller == this->AbsorptionOpacity.GetPointer()) {
    if (event == vtkCommand::ModifiedEvent && !this->PushingToVTK) this->PullFunctionFromVTK(caller);
    return;
  }
  this->Superclass::ProcessMRMLEvents(caller, event, callData);
  if (vtkMRMLMarkupsPlaneNode::SafeDownCast(caller) &&
      this->HasNodeReferenceID(ClipPlaneReferenceRole, vtkMRMLNode::SafeDownCast(caller)->GetID()))
    this->UpdateClipPlanesFromNodes();
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::UpdateClipPlanesFromNodes() {
  const int n = this->GetNumberOfClipPlaneNodes();
  if (n == 0) return; // the saved planes stay
  std::vector<lao::ClipPlane> planes;
  for (int i = 0; i < n; ++i) {
    vtkMRMLMarkupsPlaneNode* plane = this->GetNthClipPlaneNode(i);
    if (!plane || !plane->GetIsPlaneValid()) continue; // not placed yet
    double origin[3], normal[3];
    plane->GetOriginWorld(origin);
    plane->GetNormalWorld(normal);
    planes.push_back({rasToLPS(origin), rasToLPS(normal)});
  }
  this->EditParameters("clip plane nodes", [&](lao::LAOParameters& p) { p.clipPlanes = planes; });
}

void vtkMRMLLAOParametersNode::OnNodeReferenceAdded(vtkMRMLNodeReference* reference) {
  this->Superclass::OnNodeReferenceAdded(reference);
  if (std::string(reference->GetReferenceRole()) == ClipPlaneReferenceRole) this->UpdateClipPlanesFromNodes();
}

void vtkMRMLLAOParametersNode::OnNodeReferenceRemoved(vtkMRMLNodeReference* reference) {
  this->Superclass::OnNodeReferenceRemoved(reference);
  if (std::string(reference->GetReferenceRole()) == ClipPlaneReferenceRole) this->UpdateClipPlanesFromNodes();
}

void vtkMRMLLAOParametersNode::OnNodeReferenceModified(vtkMRMLNodeReference* reference) {
  this->Superclass::OnNodeReferenceModified(reference);
  if (std::string(reference->GetReferenceRole()) == ClipPlaneReferenceRole) this->UpdateClipPlanesFromNodes();
}

//----------------------------------------------------------------------------
int vtkMRMLLAOParametersNode::GetNumberOfRays() {
  return static_cast<int>(
      lao::rayDirections(this->Settings.lao.rayFamily, this->Settings.lao.subdivision).size());
}
void vtkMRMLLAOParametersNode::SetWeightDirectionRAS(double r, double a, double s) {
  this->EditParameters("SetWeightDirectionRAS", [&](lao::LAOParameters& p) {
    p.weightDirection = lao::vtk::lpsRAS(glm::dvec3(r, a, s));
  });
}
void vtkMRMLLAOParametersNode::GetWeightDirectionRAS(double direction[3]) {
  const glm::dvec3 d = lao::vtk::lpsRAS(this->Settings.lao.weightDirection);
  for (int a = 0; a < 3; ++a) direction[a] = d[a];
}
int vtkMRMLLAOParametersNode::GetNumberOfClipPlanes() {
  return static_cast<int>(this->Settings.lao.clipPlanes.size());
}
vtkColorTransferFunction* vtkMRMLLAOParametersNode::GetEmissionColor() {
  return this->EmissionColor;
}
vtkPiecewiseFunction* vtkMRMLLAOParametersNode::GetEmissionStrength() {
  return this->EmissionStrength;
}
vtkPiecewiseFunction* vtkMRMLLAOParametersNode::GetAbsorptionOpacity() {
  return this->AbsorptionOpacity;
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::SetAndObserveVolumeNodeID(const char* volumeNodeID) {
  this->SetAndObserveNodeReferenceID(VolumeReferenceRole, volumeNodeID);
}
const char* vtkMRMLLAOParametersNode::GetVolumeNodeID() {
  return this->GetNodeReferenceID(VolumeReferenceRole);
}
vtkMRMLScalarVolumeNode* vtkMRMLLAOParametersNode::GetVolumeNode() {
  return vtkMRMLScalarVolumeNode::SafeDownCast(this->GetNodeReference(VolumeReferenceRole));
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::SetAndObserveVolumePropertyNodeID(const char* volumePropertyNodeID) {
  this->SetAndObserveNodeReferenceID(VolumePropertyReferenceRole, volumePropertyNodeID);
}
const char* vtkMRMLLAOParametersNode::GetVolumePropertyNodeID() {
  return this->GetNodeReferenceID(VolumePropertyReferenceRole);
}
vtkMRMLNode* vtkMRMLLAOParametersNode::GetVolumePropertyNode() {
  vtkMRMLNode* node = this->GetNodeReference(VolumePropertyReferenceRole);
  return node && node->IsA("vtkMRMLVolumePropertyNode") ? node : nullptr;
}

//----------------------------------------------------------------------------
// Each: one Modified (the reference change and the clip planes it brings, which would fire one each).
void vtkMRMLLAOParametersNode::AddAndObserveClipPlaneNodeID(const char* planeNodeID) {
  MRMLNodeModifyBlocker blocker(this);
  this->AddAndObserveNodeReferenceID(ClipPlaneReferenceRole, planeNodeID);
}
void vtkMRMLLAOParametersNode::RemoveClipPlaneNodeID(const char* planeNodeID) {
  MRMLNodeModifyBlocker blocker(this);
  for (int i = this->GetNumberOfClipPlaneNodes() - 1; i >= 0; --i) {
    const char* id = this->GetNthNodeReferenceID(ClipPlaneReferenceRole, i);
    if (id && planeNodeID && std::string(id) == planeNodeID)
      this->RemoveNthNodeReferenceID(ClipPlaneReferenceRole, i);
  }
}
void vtkMRMLLAOParametersNode::RemoveAllClipPlaneNodeIDs() {
  MRMLNodeModifyBlocker blocker(this);
  this->RemoveNodeReferenceIDs(ClipPlaneReferenceRole);
}
int vtkMRMLLAOParametersNode::GetNumberOfClipPlaneNodes() {
  return this->GetNumberOfNodeReferences(ClipPlaneReferenceRole);
}
vtkMRMLMarkupsPlaneNode* vtkMRMLLAOParametersNode::GetNthClipPlaneNode(int n) {
  return vtkMRMLMarkupsPlaneNode::SafeDownCast(this->GetNthNodeReference(ClipPlaneReferenceRole, n));
}
