#include "vtkSlicerLAOLogic.h"

// LAO includes
#include "Classification.h"
#include "Error.h"
#include "LAOVolumeRendering.h"
#include "Pipeline.h"
#include "VTKAdapters.h"
#include "vtkMRMLLAOParametersNode.h"

// MRML includes
#include <vtkMRMLGPURayCastVolumeRenderingDisplayNode.h>
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLShaderPropertyNode.h>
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
#include <vtkShaderProperty.h>
#include <vtkShortArray.h>
#include <vtkVolumeProperty.h>

// STD includes
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace {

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
  // Data level only when the voxels or the geometry changed: the node's own Modified (a rename, a display
  // change) is not a new volume. Slicer keeps the geometry in IJKToRAS (the image has origin 0, spacing 1).
  vtkNew<vtkMatrix4x4> ijkToRAS;
  volume->GetIJKToRASMatrix(ijkToRAS);
  std::array<double, 16> geometry;
  std::copy(&ijkToRAS->Element[0][0], &ijkToRAS->Element[0][0] + 16, geometry.begin());
  const vtkMTimeType mtime = volume->GetImageData()->GetMTime();
  if (mtime == this->VolumeMTime && geometry == this->VolumeIJKToRAS) return false;
  lao::Volume input = lao::vtk::fromImageData(volume->GetImageData(), ijkToRAS);
  this->SlicesSubdivided = lao::sliceSubdivision(input.geometry, this->SliceSubdivision);
  auto ct = std::make_shared<lao::Volume>(lao::subdivideSlices(input, this->SlicesSubdivided));
  this->Pipeline->setVolume(std::move(ct));
  this->VolumeMTime = mtime;
  this->VolumeIJKToRAS = geometry;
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
    this->Pipeline->setVolumeProperty(lao::vtk::fromVTK(vp));
    lao::LAOParameters p = node->GetParameters();
    // Opacities refer to the property's unit distance. Slicer's volume rendering measures it (and the
    // sample distance) in voxels, as its actor's matrix carries the spacing; the LAO pass measures in mm:
    // one unit is the property's value times the mean spacing (cube root of the voxel volume), exact for
    // isotropic voxels and between the axes' values otherwise.
    double spacing[3];
    this->ObservedVolume->GetSpacing(spacing);
    p.opacityUnitDistance =
        vp->GetScalarOpacityUnitDistance(0) * std::cbrt(spacing[0] * spacing[1] * spacing[2]);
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
void vtkSlicerLAOLogic::SetSliceSubdivision(int n) {
  if (n < 0 || n > 4) {
    vtkErrorMacro("SetSliceSubdivision(" << n << "): expected 0 (auto) or 1 to 4");
    return;
  }
  if (n == this->SliceSubdivision) return;
  this->SliceSubdivision = n;
  this->VolumeMTime = 0; // the next sync reloads the volume
  this->InputsChanged = true;
}
int vtkSlicerLAOLogic::GetSliceSubdivision() {
  return this->SliceSubdivision;
}

namespace {
// The input's IJKToRAS for a grid with n times its slices (the k column divided by n).
void subdividedIJKToRAS(vtkMRMLScalarVolumeNode* input, int n, vtkMatrix4x4* out) {
  input->GetIJKToRASMatrix(out);
  for (int r = 0; r < 3; ++r) out->SetElement(r, 2, out->GetElement(r, 2) / n);
}
} // namespace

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
  subdividedIJKToRAS(volume, this->SlicesSubdivided, ijkToRAS);
  {
    MRMLNodeModifyBlocker blocker(out);
    out->SetIJKToRASMatrix(ijkToRAS);
    out->SetAndObserveTransformNodeID(volume->GetTransformNodeID());
    out->SetAndObserveImageData(image);
  }
  if (this->ShowInThreeDViews) this->UpdateRendering();
}

//----------------------------------------------------------------------------
bool vtkSlicerLAOLogic::SetShowInThreeDViews(bool show) {
  this->ShowInThreeDViews = show;
  if (this->RenderDisplayNode) this->RenderDisplayNode->SetVisibility(show);
  return !show || !this->Pipeline->light().light || this->UpdateRendering();
}
bool vtkSlicerLAOLogic::GetShowInThreeDViews() {
  return this->ShowInThreeDViews;
}
vtkMRMLVectorVolumeNode* vtkSlicerLAOLogic::GetRenderVolumeNode() {
  return this->RenderVolumeNode;
}
vtkMRMLVolumeRenderingDisplayNode* vtkSlicerLAOLogic::GetRenderDisplayNode() {
  return this->RenderDisplayNode;
}

namespace {
// A node of `className` named `name` in the scene, made when `node` is null or no longer in it.
template <typename T>
T* ensureNode(vtkMRMLScene* scene, vtkWeakPointer<T>& node, const char* className, const std::string& name) {
  if (!node || !scene->IsNodePresent(node)) node = T::SafeDownCast(scene->AddNewNodeByClass(className, name));
  if (!node)
    throw lao::Error(
        lao::cat("the scene cannot make a ", className, " (is the Volume Rendering module's logic set up?)"));
  return node;
}
} // namespace

bool vtkSlicerLAOLogic::UpdateRendering() {
  vtkMRMLScene* scene = this->GetMRMLScene();
  const lao::LightSnapshot s = this->Pipeline->light();
  const std::shared_ptr<const lao::Volume> ct = this->Pipeline->volume();
  if (!scene || !s.light || !ct || !this->ObservedVolume || !this->ObservedVolumeProperty) return false;
  try {
    const std::string base = this->ObservedVolume->GetName() ? this->ObservedVolume->GetName() : "volume";
    // The data: HU and the light (grey), 2 x int16 on the input's grid.
    lao::vtk::LightTexture t = lao::vtk::packGreyLight(*ct, *s.light);
    // The clip planes cut what is drawn in both clip modes (context mode differs in the light only): removed
    // voxels get the lowest HU and no light, as Slicer's own clipping masks voxels.
    lao::LAOParameters cut = this->Pipeline->parameters();
    cut.clipMode = lao::ClipMode::Cropped;
    const std::vector<glm::vec4> planes = lao::laoClipPlanesInIndexSpace(cut, ct->geometry);
    if (!planes.empty()) {
      const short air = static_cast<short>(lao::scalarRange(*ct).lo);
      const glm::ivec3 d = ct->geometry.dims;
      short* v = t.data->data();
      for (int k = 0, i = 0; k < d.z; ++k)
        for (int j = 0; j < d.y; ++j)
          for (int x = 0; x < d.x; ++x, ++i)
            if (lao::removedByClip(planes, glm::vec3(x, j, k))) v[2 * i] = air, v[2 * i + 1] = 0;
    }
    vtkNew<vtkShortArray> scalars;
    scalars->SetNumberOfComponents(2);
    scalars->SetNumberOfTuples(static_cast<vtkIdType>(ct->voxels.size()));
    std::copy(t.data->begin(), t.data->end(), scalars->GetPointer(0));
    vtkNew<vtkImageData> image;
    image->SetDimensions(ct->geometry.dims.x, ct->geometry.dims.y, ct->geometry.dims.z);
    image->GetPointData()->SetScalars(scalars);
    vtkMRMLVectorVolumeNode* volume =
        ensureNode(scene, this->RenderVolumeNode, "vtkMRMLVectorVolumeNode", base + " LAO render");
    vtkNew<vtkMatrix4x4> ijkToRAS;
    subdividedIJKToRAS(this->ObservedVolume, this->SlicesSubdivided, ijkToRAS);
    {
      MRMLNodeModifyBlocker blocker(volume);
      volume->SetIJKToRASMatrix(ijkToRAS);
      volume->SetAndObserveTransformNodeID(this->ObservedVolume->GetTransformNodeID());
      volume->SetAndObserveImageData(image);
    }
    // Component 0: the main TF as Slicer holds it (shading off: LAO replaces it); component 1: c_E over its
    // own data range (Slicer's mapper builds each table over its component's range), no opacity.
    vtkMRMLVolumePropertyNode* property = ensureNode(
        scene, this->RenderPropertyNode, "vtkMRMLVolumePropertyNode", base + " LAO render property");
    vtkVolumeProperty* vp = property->GetVolumeProperty();
    {
      MRMLNodeModifyBlocker blocker(property);
      vp->DeepCopy(this->ObservedVolumeProperty->GetVolumeProperty());
      vp->ShadeOff();
      vp->SetInterpolationTypeToLinear(); // the light is reconstructed trilinearly, as the HU
      const lao::HURange r = lao::scalarRange(*ct);
      const lao::LAOParameters& p = this->Pipeline->parameters();
      vtkNew<vtkColorTransferFunction> emission;
      const double l0 = t.lightRange[0], l1 = std::max<double>(t.lightRange[1], l0 + 1.0);
      lao::vtk::emissionToVTK(p, r.lo, r.hi, l0, l1, emission);
      vp->SetColor(1, emission);
      vtkNew<vtkPiecewiseFunction> none;
      none->AddPoint(l0, 0.0);
      none->AddPoint(l1, 0.0);
      vp->SetScalarOpacity(1, none);
      vp->SetShade(1, 0);
      property->Modified();
    }
    vtkMRMLShaderPropertyNode* shader =
        ensureNode(scene, this->ShaderPropertyNode, "vtkMRMLShaderPropertyNode", base + " LAO shading");
    lao::vtk::setUpLAOShading(shader->GetShaderProperty(), false);
    lao::vtk::setLAOUniforms(shader->GetShaderProperty(), lao::RenderSettings{}, t,
                             this->Pipeline->parameters().emission.enabled);
    shader->Modified();
    vtkMRMLVolumeRenderingDisplayNode* display =
        ensureNode(scene, this->RenderDisplayNode, "vtkMRMLGPURayCastVolumeRenderingDisplayNode",
                   base + " LAO rendering");
    MRMLNodeModifyBlocker blocker(display);
    display->SetAndObserveVolumePropertyNodeID(property->GetID());
    display->SetAndObserveShaderPropertyNodeID(shader->GetID());
    display->SetVisibility(this->ShowInThreeDViews);
    if (volume->GetDisplayNode() != display) volume->AddAndObserveDisplayNodeID(display->GetID());
  } catch (const std::exception& e) {
    this->Fail(e.what());
    return false;
  }
  return true;
}
