#include "vtkSlicerLAOLogic.h"

// LAO MRML includes
#include "vtkMRMLLAOParametersNode.h"

// MRML includes
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>

// VTK includes
#include <vtkNew.h>
#include <vtkObjectFactory.h>

// STD includes
#include <string>

//----------------------------------------------------------------------------
vtkStandardNewMacro(vtkSlicerLAOLogic);

//----------------------------------------------------------------------------
vtkSlicerLAOLogic::vtkSlicerLAOLogic() = default;

//----------------------------------------------------------------------------
vtkSlicerLAOLogic::~vtkSlicerLAOLogic() = default;

//----------------------------------------------------------------------------
void vtkSlicerLAOLogic::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
}

//----------------------------------------------------------------------------
void vtkSlicerLAOLogic::RegisterNodes() {
  vtkMRMLScene* scene = this->GetMRMLScene();
  if (!scene) {
    vtkWarningMacro("RegisterNodes: no MRML scene");
    return;
  }
  // The scene keeps its own reference to the prototype.
  vtkNew<vtkMRMLLAOParametersNode> parametersNode;
  scene->RegisterNodeClass(parametersNode.GetPointer());
}

//----------------------------------------------------------------------------
vtkMRMLLAOParametersNode* vtkSlicerLAOLogic::CreateParametersNode(vtkMRMLScalarVolumeNode* volume) {
  vtkMRMLScene* scene = this->GetMRMLScene();
  if (!scene) {
    vtkErrorMacro("CreateParametersNode: no MRML scene");
    return nullptr;
  }
  const std::string baseName =
      volume && volume->GetName() ? std::string(volume->GetName()) + " LAO" : std::string("LAOParameters");
  vtkMRMLLAOParametersNode* node =
      vtkMRMLLAOParametersNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLLAOParametersNode", baseName));
  if (!node) {
    vtkErrorMacro("CreateParametersNode: the scene could not create a vtkMRMLLAOParametersNode"
                  " (is the node class registered?)");
    return nullptr;
  }
  if (volume) node->SetAndObserveVolumeNodeID(volume->GetID());
  return node;
}
