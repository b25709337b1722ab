#include "vtkSlicerLAOLogic.h"

// LAO includes
#include "LAOCore/Classification.h"
#include "LAOCore/DisplayVolume.h"
#include "LAOCore/Error.h"
#include "LAOCore/LargeBuffer.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOPipeline/PipelineWorker.h"
#include "LAOVTK/LAOPresentation.h"
#include "LAOVTK/VTKAdapters.h"
#include "vtkMRMLLAOParametersNode.h"

// Slicer includes
#include <vtkSlicerApplicationLogic.h>
#include <vtkSlicerVolumeRenderingLogic.h>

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
#include <chrono>
#include <cmath>
#include <cstring>

//----------------------------------------------------------------------------
vtkStandardNewMacro(vtkSlicerLAOLogic);

vtkSlicerLAOLogic::vtkSlicerLAOLogic()
    : Pipeline(std::make_unique<lao::Pipeline>()),
      Worker(std::make_unique<lao::PipelineWorker>(*Pipeline, 0.25)),
      Settings(std::make_unique<lao::RenderSettings>()) {
  this->Settings->shading = lao::Shading::LAOPhong; // as `lao render`
  // The worker packs each light for the 3D views: RGB, the clipped voxels masked (Slicer's displayable
  // manager draws no mapper clipping planes of ours).
  lao::DisplayOptions display;
  display.maskClipped = true;
  this->Worker->setDisplay(display);
  this->Worker->start();
}

vtkSlicerLAOLogic::~vtkSlicerLAOLogic() {
  this->SetActiveParametersNode(nullptr);
  this->Worker.reset(); // stops and joins before the pipeline goes
}

void vtkSlicerLAOLogic::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ParametersNode: " << (this->ParametersNode ? this->ParametersNode->GetID() : "(none)")
     << "\n";
  os << indent << "Directions: " << this->Done << " of " << this->Total << "\n";
  os << indent << "Shading: " << lao::toString(this->Settings->shading) << "\n";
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
  this->Presentation.reset(); // its nodes went with the scene
  this->ShownDisplay = lao::DisplayVolume{};
  this->ShownLight.reset();
  this->ShownGeneration = 0;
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
vtkMRMLVolumePropertyNode* vtkSlicerLAOLogic::SetInputVolume(vtkMRMLLAOParametersNode* node,
                                                             vtkMRMLScalarVolumeNode* volume,
                                                             const char* preset) {
  vtkMRMLScene* scene = this->GetMRMLScene();
  if (!scene || !node || !volume) {
    this->Fail("SetInputVolume: needs a scene, a parameters node and a volume");
    return nullptr;
  }
  MRMLNodeModifyBlocker blocker(node); // one Modified for the whole change
  node->SetAndObserveVolumeNodeID(volume->GetID());
  if (auto* existing = vtkMRMLVolumePropertyNode::SafeDownCast(node->GetVolumePropertyNode()))
    return existing;
  vtkMRMLVolumePropertyNode* property = nullptr;
  bool made = false;
  auto* volumeRendering = vtkSlicerVolumeRenderingLogic::SafeDownCast(
      this->GetApplicationLogic() ? this->GetApplicationLogic()->GetModuleLogic("VolumeRendering") : nullptr);
  if (volumeRendering) {
    vtkMRMLVolumeRenderingDisplayNode* display = volumeRendering->GetFirstVolumeRenderingDisplayNode(volume);
    made = !display;
    if (!display) {
      display = volumeRendering->CreateDefaultVolumeRenderingNodes(volume);
      if (display) display->SetVisibility(false); // LAO draws the volume; the plain rendering stays off
    }
    property = display ? display->GetVolumePropertyNode() : nullptr;
  } else {
    const std::string name = std::string(volume->GetName() ? volume->GetName() : "volume") + " LAO TF";
    property =
        vtkMRMLVolumePropertyNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLVolumePropertyNode", name));
    made = property != nullptr;
  }
  if (!property) {
    this->Fail(lao::cat("SetInputVolume: no volume property node could be made for ", volume->GetID()));
    return nullptr;
  }
  node->SetAndObserveVolumePropertyNodeID(property->GetID());
  if (made && preset && *preset && !this->ApplyPreset(node, preset)) return nullptr;
  return property;
}

bool vtkSlicerLAOLogic::ApplyPreset(vtkMRMLLAOParametersNode* node, const char* name) {
  if (!node) return false;
  try {
    const lao::Preset preset = lao::findPreset(name ? name : "");
    MRMLNodeModifyBlocker blocker(node);
    if (preset.hasLao) {
      lao::LAOParameters p = preset.lao;
      const lao::LAOParameters current = node->GetParameters();
      p.clipPlanes = current.clipPlanes; // the user's cut stays (planes of referenced nodes too)
      p.clipMode = current.clipMode;
      if (!node->SetParameters(p))
        throw lao::Error(lao::cat("preset '", name, "': its LAO parameters were refused by the node"));
    }
    auto* property = vtkMRMLVolumePropertyNode::SafeDownCast(node->GetVolumePropertyNode());
    if (preset.hasVolumeProperty && property && property->GetVolumeProperty()) {
      vtkVolumeProperty* vp = property->GetVolumeProperty();
      MRMLNodeModifyBlocker propertyBlocker(property);
      lao::vtk::toVTK(preset.volumeProperty.color, vp->GetRGBTransferFunction(0));
      lao::vtk::toVTK(preset.volumeProperty.scalarOpacity, vp->GetScalarOpacity(0));
      vp->SetAmbient(preset.volumeProperty.ambient);
      vp->SetDiffuse(preset.volumeProperty.diffuse);
      vp->SetSpecular(preset.volumeProperty.specular);
      vp->SetSpecularPower(preset.volumeProperty.specularPower);
      vp->SetShade(preset.volumeProperty.shade);
      property->Modified();
    }
  } catch (const std::exception& e) {
    this->Fail(e.what());
    return false;
  }
  return true;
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
  const int requested = this->ParametersNode->GetSettings().sliceSubdivision;
  if (mtime == this->VolumeMTime && geometry == this->VolumeIJKToRAS && requested == this->SliceSubdivision)
    return false;
  // The conversion, the slice subdivision and the pipeline's scan of the new volume run on the worker
  // (about 1 s for the pancreas CT's 105 M subdivided voxels); this thread only takes a shallow copy of the
  // image (the voxel array is shared, and kept alive, not copied) and the geometry. A module that changed
  // the voxels in place meanwhile fires ImageDataModified, and the next Step() takes them again.
  vtkSmartPointer<vtkImageData> image = vtkSmartPointer<vtkImageData>::New();
  image->ShallowCopy(volume->GetImageData());
  vtkSmartPointer<vtkMatrix4x4> matrix = vtkSmartPointer<vtkMatrix4x4>::New();
  matrix->DeepCopy(ijkToRAS);
  const lao::Geometry g = lao::vtk::geometryFromIJKToRAS(
      glm::ivec3(image->GetDimensions()[0], image->GetDimensions()[1], image->GetDimensions()[2]), matrix);
  const int n = lao::sliceSubdivision(g, requested);
  lao::ReadOptions budget = lao::viewReadOptions(this->ParametersNode->GetSettings(), "LAO",
                                                 "the LAO parameters node's maxMemoryMB");
  budget.sliceSubdivision = n;
  lao::checkReadBudget(g, budget,
                       lao::cat("volume node ", volume->GetID(), " (",
                                volume->GetName() ? volume->GetName() : "",
                                ")")); // refused: the pipeline keeps the previous volume and its light
  this->SliceSubdivision = requested;
  this->SlicesSubdivided = n;
  // A view above the limit: the light and the 3D views' render volume on every step-th voxel.
  lao::Geometry subdivided = g;
  subdivided.dims.z = (g.dims.z - 1) * n + 1;
  subdivided.spacing.z = g.spacing.z / n;
  this->ViewStep = lao::viewStep(subdivided, this->ParametersNode->GetSettings());
  lao::DisplayOptions display;
  display.maskClipped = true;
  display.step = this->ViewStep;
  this->Worker->setDisplay(display);
  lao::Pipeline* pipeline = this->Pipeline.get();
  this->Worker->enqueue([pipeline, image, matrix, n] {
    auto input = std::make_shared<const lao::Volume>(lao::vtk::fromImageData(image, matrix));
    pipeline->setVolume(n > 1 ? std::make_shared<const lao::Volume>(lao::subdivideSlices(*input, n)) : input);
  });
  ++this->JobsPosted;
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
    this->Pipeline->setLOD(node->GetSettings().lod());
    this->Pipeline->setEngine(node->GetSettings().engine);
    this->Pipeline->setMemoryLimit(node->GetSettings().memoryLimitBytes());
    this->ApplyRenderSettings(node->GetSettings().render(*this->Settings)); // the node's rendering rows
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
  if (this->InputsChanged) {
    const std::uint64_t before = this->Pipeline->generation(), jobs = this->JobsPosted;
    if (!this->SyncPipeline()) return -1;
    if (this->Pipeline->generation() != before || this->JobsPosted != jobs) { // a real change: light of
                                                                              // the old state is not shown
      this->Done = 0;
      if (this->Presentation) {
        this->Presentation->setFlatLight(0.5f); // an open surface's A = 1/2: the TF colour (exposure 2)
        if (this->ShaderPropertyNode) this->ShaderPropertyNode->Modified();
      }
    }
    this->Worker->wake();
  }
  if (seconds > 0.0) this->Worker->wait(seconds);
  const lao::PipelineWorkerStatus status = this->Worker->status();
  // Until the worker has taken the new volume (SyncVolume), what it publishes belongs to the old one.
  const bool volumePending = status.jobsDone < this->JobsPosted;
  if (volumePending)
    this->Worker->take();
  else
    this->ShowPublished();
  if (!status.error.empty() && status.generation == this->Pipeline->generation()) {
    if (status.generation != this->FailedGeneration) this->Fail(status.error); // reported once
    this->LastError = status.error;
    this->FailedGeneration = status.generation;
    return -1;
  }
  this->EngineReason = status.engine;
  this->LODSummary = status.lod;
  if (this->ViewStep > 1)
    this->LODSummary += lao::cat("; the 3D views and the light volume hold every ",
                                 this->ViewStep == 2   ? "2nd"
                                 : this->ViewStep == 3 ? "3rd"
                                                       : "4th",
                                 " voxel (the memory limit, maxMemoryMB)");
  if (status.total > 0 && status.generation == this->Pipeline->generation()) this->Total = status.total;
  const bool complete =
      this->ShownGeneration == this->Pipeline->generation() && this->Total > 0 && this->Done == this->Total;
  return complete ? 1 : 0;
}

bool vtkSlicerLAOLogic::Compute() {
  for (;;) {
    const int r = this->Step(1.0);
    if (r != 0) return r == 1;
  }
}

void vtkSlicerLAOLogic::ShowPublished() {
  lao::PublishedLight p = this->Worker->take();
  const lao::LightSnapshot& s = p.snapshot;
  // Light of an older state, or not newer than the one shown, is dropped (Pipeline.h's guard).
  if (!s.light || s.generation != this->Pipeline->generation()) return;
  if (s.generation == this->ShownGeneration && s.done <= this->Done && this->ShownLight) return;
  this->ShownGeneration = s.generation;
  this->Done = s.done;
  this->Total = s.total;
  lao::releaseInBackground(std::move(this->ShownDisplay.data)); // hundreds of MB: freed off this thread
  this->ShownDisplay = std::move(p.display);
  this->WriteLight(s.light);
  if (this->ShowInThreeDViews) this->UpdateRendering();
}

int vtkSlicerLAOLogic::GetNumberOfDirectionsDone() {
  return this->Done;
}
int vtkSlicerLAOLogic::GetNumberOfDirections() {
  if (this->Total > 0 || !this->ParametersNode) return this->Total;
  return this->ParametersNode->GetNumberOfRays(); // before the first light: the ray set's size
}
long vtkSlicerLAOLogic::GetNumberOfLAORestarts() {
  return this->Pipeline->counters().laoRestarts;
}
long vtkSlicerLAOLogic::GetNumberOfRegionUpdates() {
  return this->Pipeline->counters().regionUpdates;
}
const char* vtkSlicerLAOLogic::GetLastError() {
  return this->LastError.c_str();
}
const char* vtkSlicerLAOLogic::GetLODSummary() {
  return this->LODSummary.c_str();
}

const char* vtkSlicerLAOLogic::GetEngineReason() {
  return this->EngineReason.c_str();
}
namespace {
// The input's IJKToRAS for a grid with n times its slices (the k column divided by n).
// The light's grid: the input's slices subdivided n times, every step-th voxel of that (the view).
void subdividedIJKToRAS(vtkMRMLScalarVolumeNode* input, int n, int step, vtkMatrix4x4* out) {
  input->GetIJKToRASMatrix(out);
  for (int r = 0; r < 3; ++r) {
    out->SetElement(r, 2, out->GetElement(r, 2) / n);
    for (int c = 0; c < 3; ++c) out->SetElement(r, c, out->GetElement(r, c) * step);
  }
}
} // namespace

int vtkSlicerLAOLogic::GetViewStep() {
  return this->ViewStep;
}

vtkMRMLVectorVolumeNode* vtkSlicerLAOLogic::GetLightVolumeNode() {
  return this->LightVolumeNode;
}

//----------------------------------------------------------------------------
void vtkSlicerLAOLogic::WriteLight(std::shared_ptr<const lao::LightVolume> light) {
  vtkMRMLScene* scene = this->GetMRMLScene();
  vtkMRMLScalarVolumeNode* volume = this->ObservedVolume;
  if (!scene || !volume || !light) return;
  vtkMRMLVectorVolumeNode* out = this->LightVolumeNode;
  if (!out || !scene->IsNodePresent(out)) {
    const std::string name = std::string(volume->GetName() ? volume->GetName() : "volume") + " LAO light";
    out = vtkMRMLVectorVolumeNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLVectorVolumeNode", name));
    this->LightVolumeNode = out;
  }
  // The image reads the published light in place (no copy on this thread); the array keeps it alive. It
  // holds the voxels only (origin 0, spacing 1, no direction); the geometry is the input's IJKToRAS and
  // parent transform, as Slicer's volume nodes keep it.
  lao::releaseInBackground(std::move(this->ShownLight));
  this->ShownLight = std::move(light);
  const glm::ivec3 d = this->ShownLight->geometry.dims;
  vtkSmartPointer<vtkFloatArray> scalars = lao::vtk::sharedArray(this->ShownLight); // kept while VTK holds it
  vtkNew<vtkImageData> image;
  image->SetDimensions(d.x, d.y, d.z);
  image->GetPointData()->SetScalars(scalars);
  vtkNew<vtkMatrix4x4> ijkToRAS;
  subdividedIJKToRAS(volume, this->SlicesSubdivided, this->ViewStep, ijkToRAS);
  MRMLNodeModifyBlocker blocker(out);
  out->SetIJKToRASMatrix(ijkToRAS);
  out->SetAndObserveTransformNodeID(volume->GetTransformNodeID());
  out->SetAndObserveImageData(image);
}

//----------------------------------------------------------------------------
bool vtkSlicerLAOLogic::SetShowInThreeDViews(bool show) {
  this->ShowInThreeDViews = show;
  if (this->RenderDisplayNode) this->RenderDisplayNode->SetVisibility(show);
  return !show || this->ShownDisplay.empty() || this->UpdateRendering();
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

void vtkSlicerLAOLogic::SetShading(const char* shading) {
  try {
    lao::RenderSettings rs = *this->Settings;
    rs.shading = lao::parseShading(shading ? shading : "");
    this->SetRenderSettings(rs);
  } catch (const std::exception& e) {
    vtkErrorMacro("SetShading: " << e.what());
  }
}
const char* vtkSlicerLAOLogic::GetShading() {
  return lao::toString(this->Settings->shading);
}
// The rows the node declares (shading, exposure, light read, jitter, emission) go to the node, which the
// next Step() applies; the rest (image size, threads) stays here.
void vtkSlicerLAOLogic::SetRenderSettings(const lao::RenderSettings& settings) {
  settings.validate();
  if (this->ParametersNode) {
    lao::Settings s = this->ParametersNode->GetSettings();
    s.setRender(settings);
    this->ParametersNode->SetSettings(s);
  }
  this->ApplyRenderSettings(settings);
}
void vtkSlicerLAOLogic::ApplyRenderSettings(const lao::RenderSettings& settings) {
  lao::Settings now, next; // the rows the presentation draws with
  now.setRender(*this->Settings);
  next.setRender(settings);
  *this->Settings = settings;
  if (this->Presentation && !(now == next)) {
    this->Presentation->setRenderSettings(settings);
    if (this->ShaderPropertyNode) this->ShaderPropertyNode->Modified();
  }
}
const lao::RenderSettings& vtkSlicerLAOLogic::GetRenderSettings() const {
  return *this->Settings;
}

namespace {
// A node of `className` named `name` in the scene, made when `node` is null or no longer in it; true when
// made.
template <typename T>
bool ensureNode(vtkMRMLScene* scene, vtkWeakPointer<T>& node, const char* className,
                const std::string& name) {
  if (node && scene->IsNodePresent(node)) return false;
  node = T::SafeDownCast(scene->AddNewNodeByClass(className, name));
  if (!node)
    throw lao::Error(
        lao::cat("the scene cannot make a ", className, " (is the Volume Rendering module's logic set up?)"));
  return true;
}
} // namespace

// The render volume and its volume rendering nodes, made once; the presentation fills the property and
// shader property nodes' own VTK objects.
bool vtkSlicerLAOLogic::EnsureRenderNodes() {
  vtkMRMLScene* scene = this->GetMRMLScene();
  const std::string base = this->ObservedVolume->GetName() ? this->ObservedVolume->GetName() : "volume";
  bool made = ensureNode(scene, this->RenderVolumeNode, "vtkMRMLVectorVolumeNode", base + " LAO render");
  made |=
      ensureNode(scene, this->RenderPropertyNode, "vtkMRMLVolumePropertyNode", base + " LAO render property");
  made |= ensureNode(scene, this->ShaderPropertyNode, "vtkMRMLShaderPropertyNode", base + " LAO shading");
  made |= ensureNode(scene, this->RenderDisplayNode, "vtkMRMLGPURayCastVolumeRenderingDisplayNode",
                     base + " LAO rendering");
  if (made || !this->Presentation) {
    this->Presentation = std::make_unique<lao::vtk::LAOPresentation>(
        lao::vtk::Placement::IJK, this->RenderPropertyNode->GetVolumeProperty(),
        this->ShaderPropertyNode->GetShaderProperty());
    this->Presentation->setRenderSettings(*this->Settings);
  }
  return made;
}

bool vtkSlicerLAOLogic::UpdateRendering() {
  vtkMRMLScene* scene = this->GetMRMLScene();
  if (!scene || this->ShownDisplay.empty() || !this->ObservedVolume) return false;
  try {
    this->EnsureRenderNodes();
    // All cheap: the image reads the worker's buffer, the property and shader get their functions and
    // uniforms; VTK uploads the texture at the next frame.
    lao::vtk::LAOPresentation& p = *this->Presentation;
    {
      MRMLNodeModifyBlocker blockProperty(this->RenderPropertyNode);
      p.setTransferFunctions(this->Pipeline->volumeProperty(), this->Pipeline->parameters());
      p.setDisplayVolume(this->ShownDisplay);
      this->RenderPropertyNode->Modified();
    }
    this->ShaderPropertyNode->Modified();
    vtkMRMLVectorVolumeNode* volume = this->RenderVolumeNode;
    vtkNew<vtkMatrix4x4> ijkToRAS;
    subdividedIJKToRAS(this->ObservedVolume, this->SlicesSubdivided, this->ViewStep, ijkToRAS);
    {
      MRMLNodeModifyBlocker blocker(volume);
      volume->SetIJKToRASMatrix(ijkToRAS);
      volume->SetAndObserveTransformNodeID(this->ObservedVolume->GetTransformNodeID());
      if (volume->GetImageData() != p.image()) volume->SetAndObserveImageData(p.image());
      volume->Modified();
    }
    vtkMRMLVolumeRenderingDisplayNode* display = this->RenderDisplayNode;
    MRMLNodeModifyBlocker blocker(display);
    display->SetAndObserveVolumePropertyNodeID(this->RenderPropertyNode->GetID());
    display->SetAndObserveShaderPropertyNodeID(this->ShaderPropertyNode->GetID());
    display->SetVisibility(this->ShowInThreeDViews);
    if (volume->GetDisplayNode() != display) volume->AddAndObserveDisplayNodeID(display->GetID());
  } catch (const std::exception& e) {
    this->Fail(e.what());
    return false;
  }
  return true;
}
