#include "vtkMRMLLAOParametersNode.h"

// MRML includes
#include <vtkMRMLScalarVolumeNode.h>

// VTK includes
#include <vtkObjectFactory.h>

// STD includes
#include <exception>

//----------------------------------------------------------------------------
vtkMRMLNodeNewMacro(vtkMRMLLAOParametersNode);

const char* vtkMRMLLAOParametersNode::VolumeReferenceRole = "volume";
const char* vtkMRMLLAOParametersNode::VolumePropertyReferenceRole = "volumeProperty";

//----------------------------------------------------------------------------
vtkMRMLLAOParametersNode::vtkMRMLLAOParametersNode() {
  // Explicit attribute names so that saved scenes read like Slicer's own (e.g. volumePropertyNodeID).
  this->AddNodeReferenceRole(VolumeReferenceRole, "volumeNodeRef");
  this->AddNodeReferenceRole(VolumePropertyReferenceRole, "volumePropertyNodeRef");
}

//----------------------------------------------------------------------------
vtkMRMLLAOParametersNode::~vtkMRMLLAOParametersNode() = default;

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::ReadXMLAttributes(const char** atts) {
  MRMLNodeModifyBlocker blocker(this);
  this->Superclass::ReadXMLAttributes(atts);

  // Pass every pair on: fromAttributes() ignores keys it does not know (id, name, references...).
  lao::AttributeMap attributes;
  for (const char** att = atts; att[0] != nullptr && att[1] != nullptr; att += 2) attributes[att[0]] = att[1];
  try {
    this->Parameters = lao::LAOParameters::fromAttributes(attributes);
    this->Modified();
  } catch (const std::exception& e) {
    vtkErrorMacro("ReadXMLAttributes: " << e.what() << " (keeping the previous LAO parameters)");
  }
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::WriteXML(ostream& of, int nIndent) {
  this->Superclass::WriteXML(of, nIndent);
  // Values are already decoded when ReadXMLAttributes receives them, so encoding here is symmetric.
  for (const auto& [key, value] : this->Parameters.toAttributes())
    of << " " << key << "=\"" << this->XMLAttributeEncodeString(value) << "\"";
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::CopyContent(vtkMRMLNode* anode, bool deepCopy /*=true*/) {
  MRMLNodeModifyBlocker blocker(this);
  this->Superclass::CopyContent(anode, deepCopy);
  vtkMRMLLAOParametersNode* node = vtkMRMLLAOParametersNode::SafeDownCast(anode);
  if (!node) return;
  if (!(this->Parameters == node->Parameters)) {
    this->Parameters = node->Parameters;
    this->Modified();
  }
}

//----------------------------------------------------------------------------
void vtkMRMLLAOParametersNode::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  for (const auto& [key, value] : this->Parameters.toAttributes())
    os << indent << key << ": " << value << "\n";
}

//----------------------------------------------------------------------------
bool vtkMRMLLAOParametersNode::SetParameters(const lao::LAOParameters& parameters) {
  try {
    parameters.validate();
  } catch (const std::exception& e) {
    vtkErrorMacro("SetParameters: " << e.what());
    return false;
  }
  if (parameters == this->Parameters) return true;
  this->Parameters = parameters;
  this->Modified();
  return true;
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
