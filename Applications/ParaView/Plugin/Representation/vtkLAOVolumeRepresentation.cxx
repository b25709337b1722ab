#include "vtkLAOVolumeRepresentation.h"

#include "LAOImageGeometry.h"

#include "LAOCore/Settings.h"
#include "LAOVTK/LAOVolumeRendering.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPVLODVolume.h>
#include <vtkPVRenderView.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct vtkLAOVolumeRepresentation::Internals {
  lao::vtk::LAOVolume volume;
  lao::LightVolume light;
  bool hasData = false, hasLight = false;
  bool lightShown = false; // the packed volume holds `light` (not the flat light of 1)
  // What was uploaded: the delivered piece (only compared, never dereferenced), its time and CT array.
  const vtkDataObject* piece = nullptr;
  vtkMTimeType pieceTime = 0;
  std::string array;
  lao::LAOParameters parameters;              // the light's (LAO Light's output field data)
  std::optional<lao::VolumeProperty> lightTF; // the main TF LAO Light made the light with, if recorded
  std::vector<lao::ClipPlane> clipped;        // the clip planes on the mapper
};

vtkStandardNewMacro(vtkLAOVolumeRepresentation);

vtkLAOVolumeRepresentation::vtkLAOVolumeRepresentation() : Impl(new Internals) {
  this->Impl->volume.volume()->SetVisibility(0); // until a piece is uploaded
  this->Impl->volume.setCompositable(true);      // IceT blends the ranks' 8-bit images
}

vtkLAOVolumeRepresentation::~vtkLAOVolumeRepresentation() {
  delete this->Impl;
}

namespace {
// The CT: the colour array the view selected (ColorArrayName, a point array), else the active scalars (LAO
// Light makes its CT array active), so "LAO Volume" draws without a colour array picked first.
vtkDataArray* ctArray(vtkImageData* image, vtkInformation* selection) {
  const bool selected = selection && selection->Has(vtkDataObject::FIELD_NAME()) &&
                        selection->Get(vtkDataObject::FIELD_NAME())[0] != '\0';
  if (!selected) return image->GetPointData()->GetScalars();
  if (selection->Has(vtkDataObject::FIELD_ASSOCIATION()) &&
      selection->Get(vtkDataObject::FIELD_ASSOCIATION()) != vtkDataObject::FIELD_ASSOCIATION_POINTS)
    return nullptr;
  return image->GetPointData()->GetArray(selection->Get(vtkDataObject::FIELD_NAME()));
}

// The piece's voxels as the engine's CT (HU rounded and clamped to int16) and its LAOLight, if any.
bool toEngine(vtkImageData* image, vtkDataArray* hu, lao::Volume* ct, lao::LightVolume* light) {
  const lao::Geometry g = lao::paraview::geometryOf(image);
  *ct = lao::Volume(g);
  for (std::size_t n = 0; n < ct->voxels.size(); ++n) {
    const double v = std::clamp(hu->GetTuple1(static_cast<vtkIdType>(n)), -32768.0, 32767.0);
    ct->voxels[n] = static_cast<std::int16_t>(std::lround(v));
  }
  vtkDataArray* l = image->GetPointData()->GetArray("LAOLight");
  if (!l || l->GetNumberOfComponents() != 3) return false;
  *light = lao::LightVolume(g);
  for (std::size_t n = 0; n < light->voxels.size(); ++n) {
    const auto id = static_cast<vtkIdType>(n);
    light->voxels[n] = {static_cast<float>(l->GetComponent(id, 0)),
                        static_cast<float>(l->GetComponent(id, 1)),
                        static_cast<float>(l->GetComponent(id, 2))};
  }
  return true;
}

// LAOVolume places the volume in RAS (the engine's LPS flipped); ParaView's world is the image's own frame
// (LAOImageGeometry.h), so the index axes and the piece's first voxel go in as the image states them.
vtkSmartPointer<vtkMatrix4x4> placement(vtkImageData* image) {
  const lao::Geometry g = lao::paraview::geometryOf(image);
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, g.direction[c][r]);
    m->SetElement(r, 3, g.origin[r]);
  }
  return m;
}

lao::RenderSettings renderSettings(double exposure) {
  const lao::Settings s;
  lao::RenderSettings rs;
  rs.shading = s.shading;
  rs.stepFactor = s.renderStep;
  rs.exposure = exposure;
  rs.emission = s.renderEmission;
  rs.quadraticLight = s.lightRead == lao::LightRead::Quadratic;
  rs.jitter = s.jitter;
  return rs;
}
} // namespace

namespace {
// What LAO Light made the light with: its output's field data `name` (key, value pairs: the MRML
// attributes); nothing for another source.
std::optional<lao::AttributeMap> recorded(vtkImageData* piece, const char* name) {
  auto* a = vtkStringArray::SafeDownCast(piece->GetFieldData()->GetAbstractArray(name));
  if (!a) return std::nullopt;
  lao::AttributeMap m;
  for (vtkIdType i = 0; i + 1 < a->GetNumberOfValues(); i += 2) m[a->GetValue(i)] = a->GetValue(i + 1);
  return m;
}

// The light's clip planes cut the drawing too. VTK's clipping planes are in world coordinates, here the
// engine's LPS frame (LAOImageGeometry.h): no RAS flip, unlike LAOVolume::setClipPlanes.
void clipMapper(vtkGPUVolumeRayCastMapper* mapper, const std::vector<lao::ClipPlane>& planes) {
  mapper->RemoveAllClippingPlanes();
  for (const lao::ClipPlane& c : planes) {
    const glm::dvec3 n = glm::normalize(c.normal);
    vtkNew<vtkPlane> plane; // keeps dot(n, p - o) >= 0, as ClipPlane
    plane->SetOrigin(c.origin.x, c.origin.y, c.origin.z);
    plane->SetNormal(n.x, n.y, n.z);
    mapper->AddClippingPlane(plane);
  }
}
} // namespace

int vtkLAOVolumeRepresentation::ProcessViewRequest(vtkInformationRequestKey* request, vtkInformation* inInfo,
                                                   vtkInformation* outInfo) {
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo)) return 0;
  if (request == vtkPVView::REQUEST_RENDER()) this->UpdateLAO(inInfo);
  return 1;
}

// Before each render: the delivered piece (uploaded again only when it changed), the TFs of this->Property
// (ParaView's colour map and opacity function) and the shading.
void vtkLAOVolumeRepresentation::UpdateLAO(vtkInformation* inInfo) {
  Internals& d = *this->Impl;
  try {
    auto* piece = vtkImageData::SafeDownCast(vtkPVView::GetDeliveredPiece(inInfo, this, 0));
    vtkDataArray* hu =
        piece && piece->GetNumberOfPoints() > 0 ? ctArray(piece, this->GetInputArrayInformation(0)) : nullptr;
    const std::string name = hu && hu->GetName() ? hu->GetName() : "";
    if (!hu || hu->GetNumberOfComponents() != 1) {
      d.hasData = false;
    } else if (!d.hasData || piece != d.piece || piece->GetMTime() != d.pieceTime || d.array != name) {
      lao::Volume ct;
      d.hasLight = toEngine(piece, hu, &ct, &d.light);
      if (!d.hasLight) vtkWarningMacro("LAO Volume: the input has no LAOLight array (RGB); the light is 1");
      const auto parameters = recorded(piece, "LAOParameters");
      d.parameters = parameters ? lao::LAOParameters::fromAttributes(*parameters) : lao::LAOParameters{};
      const auto tf = recorded(piece, "LAOVolumeProperty");
      d.lightTF = tf ? std::optional(lao::VolumeProperty::fromAttributes(*tf)) : std::nullopt;
      d.volume.setVolume(std::make_shared<const lao::Volume>(std::move(ct)));
      d.volume.volume()->SetUserMatrix(placement(piece));
      d.lightShown = false;
      d.hasData = true;
      d.piece = piece;
      d.pieceTime = piece->GetMTime();
      d.array = name;
    }
    if (d.hasData) {
      // The light's own main TF unless the colour map is asked for (or the light did not record one).
      const bool own = this->LAOTransferFunction == 0 && d.lightTF;
      d.volume.setTransferFunctions(own ? *d.lightTF : lao::vtk::fromVTK(this->Property.GetPointer()),
                                    d.parameters);
      if (d.clipped != d.parameters.clipPlanes) {
        clipMapper(d.volume.mapper(), d.parameters.clipPlanes);
        d.clipped = d.parameters.clipPlanes;
      }
      d.volume.setShading(renderSettings(this->LAOExposure));
      const bool lit = this->LAOLighting && d.hasLight;
      if (lit && !d.lightShown) d.volume.setLight(&d.light);
      if (!lit) d.volume.setLight(nullptr, 1.0f);
      d.lightShown = lit;
    }
  } catch (const std::exception& e) {
    vtkErrorMacro(<< "LAO Volume: " << e.what());
    d.hasData = false;
  }
  d.volume.volume()->SetVisibility(d.hasData && this->GetVisibility());
}

void vtkLAOVolumeRepresentation::UpdateMapperParameters() {
  this->Superclass::UpdateMapperParameters();
  this->Actor->SetVisibility(0); // ParaView's own volume: its mapper is kept, the LAO volume is drawn
}

void vtkLAOVolumeRepresentation::SetVisibility(bool visible) {
  this->Superclass::SetVisibility(visible);
  this->Actor->SetVisibility(0);
  this->Impl->volume.volume()->SetVisibility(visible && this->Impl->hasData);
}

// Rendering only: not Modified(), which would run the representation's pipeline (and upload) again. The
// view calls UpdateLAO before every render.
void vtkLAOVolumeRepresentation::SetLAOLighting(bool on) {
  this->LAOLighting = on;
}

void vtkLAOVolumeRepresentation::SetLAOExposure(double exposure) {
  this->LAOExposure = exposure;
}

void vtkLAOVolumeRepresentation::SetLAOTransferFunction(int source) {
  this->LAOTransferFunction = source;
}

bool vtkLAOVolumeRepresentation::AddToView(vtkView* view) {
  auto* rview = vtkPVRenderView::SafeDownCast(view);
  if (!rview || !this->Superclass::AddToView(view)) return false;
  rview->GetRenderer()->AddVolume(this->Impl->volume.volume());
  return true;
}

bool vtkLAOVolumeRepresentation::RemoveFromView(vtkView* view) {
  if (auto* rview = vtkPVRenderView::SafeDownCast(view))
    rview->GetRenderer()->RemoveVolume(this->Impl->volume.volume());
  return this->Superclass::RemoveFromView(view);
}

void vtkLAOVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LAOLighting: " << this->LAOLighting << "\n";
  os << indent << "LAOExposure: " << this->LAOExposure << "\n";
  os << indent << "LAOTransferFunction: " << this->LAOTransferFunction << "\n";
}
