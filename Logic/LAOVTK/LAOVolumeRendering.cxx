#include "LAOVTK/LAOVolumeRendering.h"

#include "LAOCore/Error.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkGPUVolumeRayCastMapper.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPlaneCollection.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkShaderProperty.h>
#include <vtkShortArray.h>
#include <vtkUniforms.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace lao::vtk {

void applyCamera(const Camera& c, vtkCamera* out) {
  const glm::dvec3 p = lpsRAS(c.position), f = lpsRAS(c.focalPoint), u = lpsRAS(c.viewUp);
  out->SetPosition(p.x, p.y, p.z);
  out->SetFocalPoint(f.x, f.y, f.z);
  out->SetViewUp(u.x, u.y, u.z);
  out->SetParallelProjection(c.projection == Projection::Orthographic);
  out->SetParallelScale(c.parallelScale);
  out->SetViewAngle(c.viewAngle); // VTK's is the vertical full angle too
}

LAOVolume::LAOVolume()
    : presentation_(Placement::Physical), mapper_(vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New()),
      volume_(vtkSmartPointer<vtkVolume>::New()) {
  mapper_->SetInputData(presentation_.image());
  mapper_->AutoAdjustSampleDistancesOff();
  mapper_->SetUseJittering(0); // the replacement's own jitter (the own renderers' hash)
  volume_->SetMapper(mapper_);
  volume_->SetProperty(presentation_.property());
  volume_->SetShaderProperty(presentation_.shaderProperty());
}

LAOVolume::~LAOVolume() = default;
vtkVolume* LAOVolume::volume() const {
  return volume_;
}
vtkGPUVolumeRayCastMapper* LAOVolume::mapper() const {
  return mapper_;
}

void LAOVolume::setVolume(const Volume& ct) {
  setVolume(std::make_shared<const Volume>(ct));
}

DisplayOptions LAOVolume::options() const {
  DisplayOptions o;
  o.step = step_;
  return o;
}

void LAOVolume::setVolume(std::shared_ptr<const Volume> ct, int step) {
  if (!ct) throw Error("setVolume: no volume");
  ct->geometry.validate("volume");
  geometry_ = displayGrid(ct->geometry, step);
  ct_ = std::move(ct);
  step_ = step;
  presentation_.setDisplayVolume(packDisplayVolume(*ct_, nullptr, 1.0f, options(), lao_));
  volume_->SetUserMatrix(rigidIndexToRAS(geometry_));
}

void LAOVolume::setLight(const LightVolume* light, float fill) {
  if (!ct_) throw Error("setLight: no volume");
  if (!light) { // the packed CT stays; only the light it shows changes
    presentation_.setFlatLight(fill);
    return;
  }
  presentation_.setDisplayVolume(packDisplayVolume(*ct_, light, fill, options(), lao_));
}

void LAOVolume::setLight(const DisplayVolume& d) {
  if (d.empty() || !d.geometry.sameGrid(geometry_, 1e-4))
    throw Error(cat("packed LAO light on a ", d.geometry.dims.x, "x", d.geometry.dims.y, "x",
                    d.geometry.dims.z, " grid: expected the display grid's ", geometry_.dims.x, "x",
                    geometry_.dims.y, "x", geometry_.dims.z, " grid"));
  presentation_.setDisplayVolume(d);
}

void LAOVolume::setTransferFunctions(const VolumeProperty& vp, const LAOParameters& p) {
  lao_ = p;
  presentation_.setTransferFunctions(vp, p);
}

void LAOVolume::setShading(const RenderSettings& rs) {
  presentation_.setRenderSettings(rs);
  mapper_->SetSampleDistance(static_cast<float>(presentation_.sampleDistance()));
}

void LAOVolume::setInteractive(bool on) {
  presentation_.setInteractive(on);
}

void LAOVolume::setCompositable(bool on) {
  presentation_.setCompositable(on);
}

void LAOVolume::setClipPlanes(const std::vector<ClipPlane>& planes) {
  if (planes.empty()) {
    mapper_->RemoveAllClippingPlanes();
    return;
  }
  vtkNew<vtkPlaneCollection> collection;
  toVTKPlanes(planes, collection);
  mapper_->SetClippingPlanes(collection);
}

void LAOVolume::setSampleDistance(double mm) {
  mapper_->SetSampleDistance(static_cast<float>(mm));
}

OffscreenView::OffscreenView(int width, int height, const glm::dvec3& background)
    : window_(vtkSmartPointer<vtkRenderWindow>::New()), renderer_(vtkSmartPointer<vtkRenderer>::New()) {
  requireDisplay();
  window_->SetOffScreenRendering(1);
  window_->SetSize(width, height);
  window_->AddRenderer(renderer_);
  renderer_->SetBackground(background.x, background.y, background.z);
  if (!window_->SupportsOpenGL())
    throw EnvironmentError("the X server's OpenGL cannot run VTK's GPU ray caster (OpenGL 3.2 core needed)");
}

OffscreenView::~OffscreenView() = default;
vtkRenderWindow* OffscreenView::window() const {
  return window_;
}
vtkRenderer* OffscreenView::renderer() const {
  return renderer_;
}

vtkSmartPointer<vtkVolume> vtkShadedVolume(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p,
                                           double sampleDistance, bool shade) {
  vtkNew<vtkColorTransferFunction> color;
  toVTK(vp.color, color);
  vtkNew<vtkPiecewiseFunction> opacity;
  toVTK(vp.scalarOpacity, opacity);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->SetScalarOpacityUnitDistance(opacityUnitDistance(p, ct.geometry));
  property->SetAmbient(vp.ambient);
  property->SetDiffuse(vp.diffuse);
  property->SetSpecular(vp.specular);
  property->SetSpecularPower(vp.specularPower);
  property->SetShade(shade);
  vtkNew<vtkGPUVolumeRayCastMapper> mapper;
  vtkSmartPointer<vtkImageData> image = toImageData(ct);
  image->SetOrigin(0.0, 0.0, 0.0);
  vtkNew<vtkMatrix3x3> identity;
  image->SetDirectionMatrix(identity);
  mapper->SetInputData(image);
  mapper->AutoAdjustSampleDistancesOff();
  mapper->SetSampleDistance(static_cast<float>(sampleDistance));
  if (!p.clipPlanes.empty()) {
    vtkNew<vtkPlaneCollection> planes;
    toVTKPlanes(p.clipPlanes, planes);
    mapper->SetClippingPlanes(planes);
  }
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  volume->SetUserMatrix(rigidIndexToRAS(ct.geometry));
  return volume;
}

void OffscreenView::add(LAOVolume& v) {
  renderer_->AddVolume(v.volume());
}

RGBImage OffscreenView::render(const Camera& camera) {
  applyCamera(camera, renderer_->GetActiveCamera());
  renderer_->ResetCameraClippingRange();
  window_->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window_);
  grab->ReadFrontBufferOff();
  grab->SetInputBufferTypeToRGB();
  grab->Update();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  RGBImage out(dims[0], dims[1]);
  const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y) // VTK's first row is the bottom one
    std::memcpy(out.pixel(0, y), src + static_cast<std::size_t>(dims[1] - 1 - y) * dims[0] * 3,
                static_cast<std::size_t>(dims[0]) * 3);
  return out;
}

} // namespace lao::vtk
