#include "vtkSlicerLAOLogic.h"

// LAO includes
#include "Error.h"
#include "Pipeline.h"
#include "VTKAdapters.h"
#include "vtkMRMLLAOParametersNode.h"

// MRML includes
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLTransformNode.h>
#include <vtkMRMLVectorVolumeNode.h>
#include <vtkMRMLVolumePropertyNode.h>

// VTK includes
#include <vtkColorTransferFunction.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkVolumeProperty.h>

// STD includes
#include <algorithm>
#include <cstring>

namespace {
// The main TF as the pipeline takes it: component 0 of the node's vtkVolumeProperty (what Slicer's volume
// rendering draws), Slicer's shading coefficients.
lao::VolumeProperty toLAO(vtkVolumeProperty* p) {
  lao::VolumeProperty vp;
  vp.color = lao::vtk::fromVTK(p->GetRGBTransferFunction(0));
  vp.scalarOpacity = lao::vtk::fromVTK(p->GetScalarOpacity(0));
  vp.shade = p->GetShade(0) != 0;
  vp.ambient = p->GetAmbient(0);
  vp.diffuse = p->GetDiffuse(0);
  vp.specular = p->GetSpecular(0);
  vp.specularPower = p->GetSpecularPower(0);
  return vp;
}

lao::LODOptions lodOf(vtkMRMLLAOParametersNode* node) {
  lao::LODOptions lod;
  lod.mode = std::string(node->GetMultiresolution()) == "auto" ? lao::LODMode::Auto : lao::LODMode::Full;
  lod.settings.budgetBytes = static_cast<std::size_t>(node->GetMultiresolutionBudgetMB() * 1048576.0);
  return lod;
}
} // namespace

//----------------------------------------------------------------------------
vtkStandardNewMacro(vtkSlicerLAOLogic);

vtkSlicerLAOLogic::vtkSlicerLAOLogic() : Pipeline(std::make_unique<lao::Pipeline>()) {}

vtkSlicerLAOLogic::~vtkSlicerLAOLogic() {
  this->SetActiveParametersNode(nullptr);
}

void vtkSlicerLAOLogic::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ParametersNode: " << (this->ParametersNode ? this->ParametersNode->GetID() : "(none)")
     << "\n";
  os << indent << "Directions: " << this->Done << " of " << this->Total << "\n";
  os << indent << "LastError: " << this->LastError << "\n";
}

lao::Pipeline& vtkSlicerLAOLogic::GetPipeline() {
  return *this->Pipeline;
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
  scene->RegisterNodeClass(parametersNode);
}

void vtkSlicerLAOLogic::SetMRMLSceneInternal(vtkMRMLScene* newScene) {
  vtkNew<vtkIntArray> events;
  events->InsertNextValue(vtkMRMLScene::NodeRemovedEvent);
  events->InsertNextValue(vtkMRMLScene::EndCloseEvent);
  this->SetAndObserveMRMLSceneEventsInternal(newScene, events);
}

void vtkSlicerLAOLogic::OnMRMLSceneEndClose() {
  this->SetActiveParametersNode(nullptr); // drops every node observer
  this->LightVolumeNode = nullptr;
}

void vtkSlicerLAOLogic::OnMRMLSceneNodeRemoved(vtkMRMLNode* node) {
  if (node && node == this->ParametersNode)
    this->SetActiveParametersNode(nullptr);
  else if (node && (node == this->ObservedVolume || node == this->ObservedVolumeProperty))
    this->ObserveInputs();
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

//----------------------------------------------------------------------------
void vtkSlicerLAOLogic::SetActiveParametersNode(vtkMRMLLAOParametersNode* node) {
  if (node == this->ParametersNode && node) return;
  vtkNew<vtkIntArray> events;
  events->InsertNextValue(vtkCommand::ModifiedEvent);
  events->InsertNextValue(vtkMRMLNode::ReferenceAddedEvent);
  events->InsertNextValue(vtkMRMLNode::ReferenceModifiedEvent);
  events->InsertNextValue(vtkMRMLNode::ReferenceRemovedEvent);
  vtkSetAndObserveMRMLNodeEventsMacro(this->ParametersNode, node, events);
  this->ObserveInputs();
  this->InputsChanged = true;
  this->Done = this->Total = 0;
}

vtkMRMLLAOParametersNode* vtkSlicerLAOLogic::GetActiveParametersNode() {
  return this->ParametersNode;
}

void vtkSlicerLAOLogic::ObserveInputs() {
  vtkMRMLScalarVolumeNode* volume = this->ParametersNode ? this->ParametersNode->GetVolumeNode() : nullptr;
  vtkMRMLVolumePropertyNode* property =
      this->ParametersNode
          ? vtkMRMLVolumePropertyNode::SafeDownCast(this->ParametersNode->GetVolumePropertyNode())
          : nullptr;
  if (volume != this->ObservedVolume) {
    vtkNew<vtkIntArray> events;
    events->InsertNextValue(vtkCommand::ModifiedEvent); // IJKToRAS
    events->InsertNextValue(vtkMRMLVolumeNode::ImageDataModifiedEvent);
    vtkSetAndObserveMRMLNodeEventsMacro(this->ObservedVolume, volume, events);
    this->VolumeMTime = 0;
    this->InputsChanged = true;
  }
  if (property != this->ObservedVolumeProperty) {
    vtkSetAndObserveMRMLNodeMacro(this->ObservedVolumeProperty, property);
    this->InputsChanged = true;
  }
}

void vtkSlicerLAOLogic::ProcessMRMLNodesEvents(vtkObject* caller, unsigned long event, void* callData) {
  // Only record: the pipeline takes the change at the next Step() (a drag fires many events).
  if (caller == this->ParametersNode && event != vtkCommand::ModifiedEvent) this->ObserveInputs();
  this->InputsChanged = true;
  this->Superclass::ProcessMRMLNodesEvents(caller, event, callData);
}

//----------------------------------------------------------------------------
void vtkSlicerLAOLogic::Fail(const std::string& line) {
  this->LastError = line;
  vtkErrorMacro(<< line);
}

bool vtkSlicerLAOLogic::SyncVolume() {
  vtkMRMLScalarVolumeNode* volume = this->ObservedVolume;
  if (!volume || !volume->GetImageData())
    throw lao::Error(volume ? lao::cat("volume node ", volume->GetID(), " has no image data")
                            : std::string("the LAO parameters node references no scalar volume"));
  const vtkMTimeType mtime = std::max(volume->GetImageData()->GetMTime(), volume->GetMTime());
  if (mtime == this->VolumeMTime) return false;
  // Slicer keeps the geometry in IJKToRAS (the image has origin 0, spacing 1); the pipeline takes LPS.
  vtkNew<vtkMatrix4x4> ijkToRAS;
  volume->GetIJKToRASMatrix(ijkToRAS);
  auto ct = std::make_shared<lao::Volume>(lao::vtk::fromImageData(volume->GetImageData(), ijkToRAS));
  this->Pipeline->setVolume(std::move(ct));
  this->VolumeMTime = mtime;
  return true;
}

bool vtkSlicerLAOLogic::SyncPipeline() {
  vtkMRMLLAOParametersNode* node = this->ParametersNode;
  try {
    if (!node) throw lao::Error("no active LAO parameters node");
    this->SyncVolume();
    vtkMRMLVolumePropertyNode* vpNode = this->ObservedVolumeProperty;
    if (!vpNode || !vpNode->GetVolumeProperty())
      throw lao::Error(lao::cat("LAO parameters node ", node->GetID(),
                                " references no volume property node (the main transfer function)"));
    vtkVolumeProperty* vp = vpNode->GetVolumeProperty();
    this->Pipeline->setVolumeProperty(toLAO(vp));
    lao::LAOParameters p = node->GetParameters();
    // Opacities refer to the property's unit distance, as in Slicer's own volume rendering.
    p.opacityUnitDistance = vp->GetScalarOpacityUnitDistance(0);
    this->Pipeline->setParameters(p);
    this->Pipeline->setLOD(lodOf(node));
    this->Pipeline->setEngine(lao::parseEngine(node->GetEngine()));
  } catch (const std::exception& e) {
    this->Fail(e.what());
    return false;
  }
  this->InputsChanged = false;
  return true;
}

//----------------------------------------------------------------------------
int vtkSlicerLAOLogic::Step(double seconds) {
  this->LastError.clear();
  if (this->InputsChanged && !this->SyncPipeline()) return -1;
  try {
    const lao::PipelineProgress p = this->Pipeline->step(seconds);
    this->EngineReason = this->Pipeline->engineReason();
    this->WriteLight();
    return p.complete() ? 1 : 0;
  } catch (const std::exception& e) {
    this->Fail(e.what());
    return -1;
  }
}

bool vtkSlicerLAOLogic::Compute() {
  for (;;) {
    const int r = this->Step(1e30);
    if (r != 0) return r == 1;
  }
}

int vtkSlicerLAOLogic::GetNumberOfDirectionsDone() {
  return this->Done;
}
int vtkSlicerLAOLogic::GetNumberOfDirections() {
  return this->Total;
}
long vtkSlicerLAOLogic::GetNumberOfLAORestarts() {
  return this->Pipeline->counters().laoRestarts;
}
const char* vtkSlicerLAOLogic::GetLastError() {
  return this->LastError.c_str();
}
const char* vtkSlicerLAOLogic::GetEngineReason() {
  return this->EngineReason.c_str();
}
vtkMRMLVectorVolumeNode* vtkSlicerLAOLogic::GetLightVolumeNode() {
  return this->LightVolumeNode;
}

//----------------------------------------------------------------------------
void vtkSlicerLAOLogic::WriteLight() {
  const lao::LightSnapshot s = this->Pipeline->light();
  this->Done = s.light ? s.done : 0;
  this->Total = s.total;
  if (!s.light) return;
  vtkMRMLScene* scene = this->GetMRMLScene();
  vtkMRMLScalarVolumeNode* volume = this->ObservedVolume;
  if (!scene || !volume) return;
  vtkMRMLVectorVolumeNode* out = this->LightVolumeNode;
  if (!out || !scene->IsNodePresent(out)) {
    const std::string name = std::string(volume->GetName() ? volume->GetName() : "volume") + " LAO light";
    out = vtkMRMLVectorVolumeNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLVectorVolumeNode", name));
    this->LightVolumeNode = out;
  }
  // The image holds the voxels only (origin 0, spacing 1, no direction); the geometry is the input's
  // IJKToRAS and parent transform, as Slicer's volume nodes keep it.
  vtkSmartPointer<vtkImageData> image = lao::vtk::toImageData(*s.light);
  image->SetOrigin(0, 0, 0);
  image->SetSpacing(1, 1, 1);
  vtkNew<vtkMatrix3x3> identity;
  image->SetDirectionMatrix(identity);
  vtkNew<vtkMatrix4x4> ijkToRAS;
  volume->GetIJKToRASMatrix(ijkToRAS);
  MRMLNodeModifyBlocker blocker(out);
  out->SetIJKToRASMatrix(ijkToRAS);
  out->SetAndObserveTransformNodeID(volume->GetTransformNodeID());
  out->SetAndObserveImageData(image);
}
