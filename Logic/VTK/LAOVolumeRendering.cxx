#include "LAOVolumeRendering.h"

#include "Error.h"
#include "VTKAdapters.h"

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

namespace {
glm::dvec3 toRAS(const glm::dvec3& lps) {
  return {-lps.x, -lps.y, lps.z};
}

// Rigid index-axes -> RAS: the image holds the spacing (origin 0), the volume's matrix the direction and
// origin (VTK 9.1's GPU ray caster does not apply an image's direction matrix).
void placeInRAS(vtkVolume* volume, const Geometry& g) {
  vtkNew<vtkMatrix4x4> m;
  const glm::dvec3 o = toRAS(g.origin);
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 axis = toRAS(g.direction[c]);
    for (int r = 0; r < 3; ++r) m->SetElement(r, c, axis[r]);
    m->SetElement(c, 3, o[c]);
  }
  volume->SetUserMatrix(m);
}

// Per sample (replaces VTK's //VTK::Shading::Impl; composite blend, premultiplied accumulation in
// g_fragColor as VTK's own code). The texture is VTK_SHORT x 4 (or x 2), which VTK uploads normalised
// (SNORM16: t = value / 32767): in_volume_scale/bias turn t.x into the TF tables' coordinate over the HU data
// range (VTK's own mapping), and the light is t.yzw (or t.y) * u_laoLightUnit (stored light * 32767 / unit).
const char* kShadingImpl = R"(
    if (!g_skip)
    {
      vec4 laoRaw = texture3D(in_volume[0], g_dataPos);
      float laoS = laoRaw.x * in_volume_scale[0].x + in_volume_bias[0].x;
      float laoAlpha = texture2D(in_opacityTransferFunc_0[0], vec2(laoS, 0.0)).r;
      if (laoAlpha > 0.0)
      {
        vec3 laoAlbedo = texture2D(in_colorTransferFunc_0[0], vec2(laoS, 0.0)).rgb;
        vec3 laoEmission = vec3(0.0); // a uniform branch: presets without emission skip the fetch
        if (u_laoEmission > 0.0) laoEmission = texture2D(in_colorTransferFunc_0[1], vec2(laoS, 0.0)).rgb;
        // RenderSettings::quadraticLight: the mean of eight reads at +-1/2 cell (RendererCore.h, lightAt).
        vec3 laoRead = LAO_LIGHT(laoRaw);
        if (u_laoQuadratic > 0.0)
        {
          laoRead = vec3(0.0);
          for (int laoC = 0; laoC < 8; ++laoC)
          {
            vec3 laoO = vec3((laoC & 1) != 0 ? 0.5 : -0.5, (laoC & 2) != 0 ? 0.5 : -0.5,
                             (laoC & 4) != 0 ? 0.5 : -0.5) * in_cellStep[0];
            vec4 laoAt = texture3D(in_volume[0], g_dataPos + laoO);
            laoRead += LAO_LIGHT(laoAt);
          }
          laoRead *= 0.125;
        }
        vec3 laoLight = mix(vec3(1.0), u_laoExposure * laoRead, u_laoUseLight);
        vec3 laoRGB = laoAlbedo * laoLight + laoEmission;
        g_srcColor = vec4(laoRGB * laoAlpha, laoAlpha);
        g_fragColor += (1.0 - g_fragColor.a) * g_srcColor;
      }
    }
)";

// A colour function over HU [lo, hi] as one over x = x0 + (HU - lo) / (hi - lo) * (x1 - x0), with nodes at
// exactly x0 and x1. LAOVolume uses [0, 1]: the mapper builds colour tables over the function's own range
// (ColorRangeType NATIVE) and the shader indexes them with u, so the table does not depend on the other
// components' data ranges. 3D Slicer's mapper builds them over each component's data range instead
// (ColorRangeType SCALAR): there [x0, x1] is that component's range.
template <typename Eval>
void remappedColor(const std::vector<double>& nodes, double lo, double hi, double x0, double x1,
                   const Eval& eval, vtkColorTransferFunction* out) {
  out->RemoveAllPoints();
  out->SetColorSpaceToRGB();
  out->ClampingOn();
  const double width = std::max(hi - lo, 1e-6);
  auto add = [&](double hu) {
    const glm::dvec3 c = eval(hu);
    out->AddRGBPoint(x0 + (hu - lo) / width * (x1 - x0), c.r, c.g, c.b);
  };
  add(lo);
  for (double x : nodes)
    if (x > lo && x < hi) add(x);
  add(hi);
}
} // namespace

void applyCamera(const Camera& c, vtkCamera* out) {
  const glm::dvec3 p = toRAS(c.position), f = toRAS(c.focalPoint), u = toRAS(c.viewUp);
  out->SetPosition(p.x, p.y, p.z);
  out->SetFocalPoint(f.x, f.y, f.z);
  out->SetViewUp(u.x, u.y, u.z);
  out->SetParallelProjection(c.projection == Projection::Orthographic);
  out->SetParallelScale(c.parallelScale);
  out->SetViewAngle(c.viewAngle); // VTK's is the vertical full angle too
}

LAOVolume::LAOVolume()
    : image_(vtkSmartPointer<vtkImageData>::New()), scalars_(vtkSmartPointer<vtkShortArray>::New()),
      mapper_(vtkSmartPointer<vtkGPUVolumeRayCastMapper>::New()),
      property_(vtkSmartPointer<vtkVolumeProperty>::New()), volume_(vtkSmartPointer<vtkVolume>::New()) {
  scalars_->SetNumberOfComponents(4);
  mapper_->SetInputData(image_);
  mapper_->AutoAdjustSampleDistancesOff();
  mapper_->SetColorRangeType(vtkGPUVolumeRayCastMapper::NATIVE); // colour tables over [0, 1] = u
  property_->IndependentComponentsOn();
  property_->SetInterpolationTypeToLinear();
  property_->ShadeOff();
  volume_->SetMapper(mapper_);
  volume_->SetProperty(property_);
  vtkShaderProperty* sp = volume_->GetShaderProperty();
  setUpLAOShading(sp, true);
}

LAOVolume::~LAOVolume() = default;
vtkVolume* LAOVolume::volume() const {
  return volume_;
}
vtkGPUVolumeRayCastMapper* LAOVolume::mapper() const {
  return mapper_;
}

void LAOVolume::setVolume(const Volume& ct) {
  ct.geometry.validate("volume");
  geometry_ = ct.geometry;
  range_ = scalarRange(ct);
  const Geometry& g = geometry_;
  image_->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
  image_->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  image_->SetOrigin(0.0, 0.0, 0.0);
  if (texture_) { // back to a buffer of the array's own (the packed one stays with its owner)
    scalars_->Initialize();
    scalars_->SetNumberOfComponents(4);
    texture_.reset();
  }
  scalars_->SetNumberOfTuples(static_cast<vtkIdType>(ct.voxels.size()));
  short* d = scalars_->GetPointer(0);
  for (std::size_t i = 0; i < ct.voxels.size(); ++i) {
    d[4 * i] = ct.voxels[i];
    d[4 * i + 1] = d[4 * i + 2] = d[4 * i + 3] = 32767; // light 1 (unit 1)
  }
  image_->GetPointData()->SetScalars(scalars_);
  placeInRAS(volume_, g);
  scalars_->Modified();
}

namespace {
void requireGrid(const Geometry& light, const Geometry& ct) {
  if (!light.sameGrid(ct, 1e-4))
    throw Error(cat("LAO light on a ", light.dims.x, "x", light.dims.y, "x", light.dims.z,
                    " grid: expected the CT's ", ct.dims.x, "x", ct.dims.y, "x", ct.dims.z, " grid"));
}
// 16 bits per channel, as the HU: 8 bytes a voxel, half of RGBA32F's texture traffic per sample. The unit
// is the largest light value (at least 1), so the step is at most unit / 32767 (3e-5 for light <= 1).
float lightUnit(const LightVolume* light, float fill) {
  float unit = std::max(1.0f, fill);
  if (light)
    for (const glm::vec3& l : light->voxels) unit = std::max({unit, l.x, l.y, l.z});
  return unit;
}
// Writes the light channels (1..3) of n interleaved voxels; null light: `fill` everywhere.
void writeLight(short* d, std::size_t n, const LightVolume* light, float fill, float unit) {
  const float scale = 32767.0f / unit;
  const short f = static_cast<short>(std::max(0.0f, fill) * scale + 0.5f); // light >= 0: rounds
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      d[4 * i + 1 + c] =
          light ? static_cast<short>(std::lround(std::max(0.0f, light->voxels[i][c]) * scale)) : f;
}
} // namespace

void emissionToVTK(const LAOParameters& p, double lo, double hi, double x0, double x1,
                   vtkColorTransferFunction* out) {
  // c_E = gain * strength * colour (Eq. 8): a product of two piecewise-linear functions, so nodes at both
  // functions' points and 8 between each pair keep it within the CPU table's per-HU interpolation.
  std::vector<double> enodes;
  if (p.emission.enabled) {
    std::vector<double> xs;
    for (const ColorPoint& c : p.emission.color.points) xs.push_back(c.x);
    for (const ScalarPoint& s : p.emission.strength.points) xs.push_back(s.x);
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
      for (int k = 0; k < 8; ++k) enodes.push_back(xs[i] + (xs[i + 1] - xs[i]) * k / 8.0);
    if (!xs.empty()) enodes.push_back(xs.back());
  }
  remappedColor(
      enodes, lo, hi, x0, x1,
      [&](double hu) {
        if (!p.emission.enabled) return glm::dvec3(0.0);
        return p.emission.color.evaluate(hu) *
               (p.emission.gain * std::max(0.0, p.emission.strength.evaluate(hu)));
      },
      out);
}

LightTexture packLight(const Volume& ct, const LightVolume& light) {
  requireGrid(light.geometry, ct.geometry);
  LightTexture t;
  t.geometry = ct.geometry;
  t.unit = lightUnit(&light, 1.0f);
  const std::size_t n = ct.voxels.size();
  t.data = std::make_shared<std::vector<short>>(4 * n);
  short* d = t.data->data();
  for (std::size_t i = 0; i < n; ++i) d[4 * i] = ct.voxels[i];
  writeLight(d, n, &light, 1.0f, t.unit);
  return t;
}

LightTexture packGreyLight(const Volume& ct, const LightVolume& light) {
  requireGrid(light.geometry, ct.geometry);
  LightTexture t;
  t.geometry = ct.geometry;
  t.components = 2;
  t.unit = lightUnit(&light, 1.0f);
  const float scale = 32767.0f / t.unit;
  const std::size_t n = ct.voxels.size();
  t.data = std::make_shared<std::vector<short>>(2 * n);
  short* d = t.data->data();
  t.lightRange[0] = 32767;
  t.lightRange[1] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 l = glm::max(light.voxels[i], glm::vec3(0.0f));
    const short g = static_cast<short>(std::lround((l.x + l.y + l.z) / 3.0f * scale));
    d[2 * i] = ct.voxels[i];
    d[2 * i + 1] = g;
    t.lightRange[0] = std::min(t.lightRange[0], g);
    t.lightRange[1] = std::max(t.lightRange[1], g);
  }
  return t;
}

std::string laoShadingImpl(bool rgbLight) {
  std::string s = kShadingImpl;
  // Grey: VTK's own mapping of component 1 to [0, 1] over its data range, then that range in light units.
  const std::string read =
      rgbLight ? "(u_laoLightUnit * T.yzw)"
               : "vec3(mix(u_laoLightLo, u_laoLightHi, T.y * in_volume_scale[0].y + in_volume_bias[0].y))";
  for (std::size_t at; (at = s.find("LAO_LIGHT(")) != std::string::npos;) {
    const std::size_t close = s.find(')', at);
    const std::string texel = s.substr(at + 10, close - at - 10);
    std::string r = read;
    for (std::size_t t; (t = r.find("T.")) != std::string::npos;) r.replace(t, 1, texel);
    s.replace(at, close + 1 - at, r);
  }
  return s;
}

void setUpLAOShading(vtkShaderProperty* sp, bool rgbLight) {
  sp->ClearAllFragmentShaderReplacements();
  sp->AddFragmentShaderReplacement("//VTK::Shading::Impl", true, laoShadingImpl(rgbLight), false);
  setLAOUniforms(sp, RenderSettings{}, LightTexture{}, true);
}

void setLAOUniforms(vtkShaderProperty* sp, const RenderSettings& rs, const LightTexture& light,
                    bool emission) {
  vtkUniforms* u = sp->GetFragmentCustomUniforms();
  u->SetUniformf("u_laoExposure", static_cast<float>(rs.exposure));
  u->SetUniformf("u_laoLightUnit", light.unit);
  u->SetUniformf("u_laoLightLo", light.lightRange[0] * light.unit / 32767.0f);
  u->SetUniformf("u_laoLightHi", light.lightRange[1] * light.unit / 32767.0f);
  u->SetUniformf("u_laoUseLight", rs.shading == Shading::LAO ? 1.0f : 0.0f);
  u->SetUniformf("u_laoEmission", rs.emission && emission ? 1.0f : 0.0f);
  u->SetUniformf("u_laoQuadratic", rs.quadraticLight ? 1.0f : 0.0f);
}

void LAOVolume::setLight(const LightVolume* light, float fill) {
  if (light) requireGrid(light->geometry, geometry_);
  const float unit = lightUnit(light, fill);
  writeLight(scalars_->GetPointer(0), static_cast<std::size_t>(scalars_->GetNumberOfTuples()), light, fill,
             unit);
  volume_->GetShaderProperty()->GetFragmentCustomUniforms()->SetUniformf("u_laoLightUnit", unit);
  scalars_->Modified(); // the mapper re-uploads the texture at the next render
}

void LAOVolume::setLight(const LightTexture& t) {
  requireGrid(t.geometry, geometry_);
  const vtkIdType n = scalars_->GetNumberOfTuples();
  if (!t.data || t.data->size() != static_cast<std::size_t>(4 * n))
    throw Error(cat("packed LAO light of ", t.data ? t.data->size() : 0, " values: expected ", 4 * n));
  // save = 1: VTK does not free the buffer; texture_ keeps it alive while the array reads it.
  scalars_->SetVoidArray(t.data->data(), 4 * n, 1);
  texture_ = t.data;
  volume_->GetShaderProperty()->GetFragmentCustomUniforms()->SetUniformf("u_laoLightUnit", t.unit);
  scalars_->Modified();
}

void LAOVolume::setTransferFunctions(const VolumeProperty& vp, const LAOParameters& p) {
  const double lo = range_.lo, hi = range_.hi;
  std::vector<double> nodes;
  for (const ColorPoint& c : vp.color.points) nodes.push_back(c.x);
  vtkNew<vtkColorTransferFunction> color;
  remappedColor(
      nodes, lo, hi, 0.0, 1.0, [&](double hu) { return vp.color.evaluate(hu); }, color);
  vtkNew<vtkPiecewiseFunction> opacity; // over HU (ScalarOpacityRangeType SCALAR: the HU data range)
  opacity->ClampingOn();
  for (const ScalarPoint& s : vp.scalarOpacity.points) opacity->AddPoint(s.x, std::clamp(s.y, 0.0, 1.0));
  property_->SetColor(0, color);
  property_->SetScalarOpacity(0, opacity);
  property_->SetScalarOpacityUnitDistance(0, opacityUnitDistance(p, geometry_)); // Delta_0

  vtkNew<vtkColorTransferFunction> emission;
  emissionToVTK(p, lo, hi, 0.0, 1.0, emission);
  property_->SetColor(1, emission);
  emissionOn_ = p.emission.enabled;
  volume_->GetShaderProperty()->GetFragmentCustomUniforms()->SetUniformf(
      "u_laoEmission", emissionDrawn_ && emissionOn_ ? 1.0f : 0.0f);
  for (int c = 1; c < 4; ++c) { // the light components add no opacity of their own
    vtkNew<vtkPiecewiseFunction> none;
    none->AddPoint(0.0, 0.0);
    property_->SetScalarOpacity(c, none);
    if (c > 1) {
      vtkNew<vtkColorTransferFunction> black;
      black->AddRGBPoint(0.0, 0, 0, 0);
      black->AddRGBPoint(1.0, 0, 0, 0);
      property_->SetColor(c, black);
    }
  }
}

void LAOVolume::setShading(const RenderSettings& rs) {
  if (rs.shading != Shading::LAO && rs.shading != Shading::None)
    throw Error(
        cat("shading '", toString(rs.shading),
            "' is not drawn by the VTK renderer: it draws lao or none (phong is the own renderer's)"));
  vtkUniforms* u = volume_->GetShaderProperty()->GetFragmentCustomUniforms();
  const bool lao = rs.shading == Shading::LAO;
  u->SetUniformf("u_laoExposure", static_cast<float>(rs.exposure));
  u->SetUniformf("u_laoUseLight", lao ? 1.0f : 0.0f);
  emissionDrawn_ = rs.emission;
  u->SetUniformf("u_laoEmission", emissionDrawn_ && emissionOn_ ? 1.0f : 0.0f);
  quadratic_ = rs.quadraticLight;
  jitter_ = rs.jitter;
  setInteractive(interactive_);
  setSampleDistance(rs.stepFactor *
                    std::min({geometry_.spacing.x, geometry_.spacing.y, geometry_.spacing.z}));
}

void LAOVolume::setInteractive(bool on) {
  interactive_ = on;
  volume_->GetShaderProperty()->GetFragmentCustomUniforms()->SetUniformf(
      "u_laoQuadratic", quadratic_ && !interactive_ ? 1.0f : 0.0f);
  mapper_->SetUseJittering(jitter_ && !interactive_ ? 1 : 0); // VTK's own noise: not our pixels' hash
}

void LAOVolume::setClipPlanes(const std::vector<ClipPlane>& planes) {
  if (planes.empty()) {
    mapper_->RemoveAllClippingPlanes();
    return;
  }
  vtkNew<vtkPlaneCollection> collection;
  for (const ClipPlane& c : planes) {
    const glm::dvec3 o = toRAS(c.origin), n = toRAS(glm::normalize(c.normal));
    vtkNew<vtkPlane> plane; // VTK keeps dot(n, p - o) >= 0 too
    plane->SetOrigin(o.x, o.y, o.z);
    plane->SetNormal(n.x, n.y, n.z);
    collection->AddItem(plane);
  }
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
  for (const ClipPlane& c : p.clipPlanes) { // as LAOVolume::setClipPlanes
    const glm::dvec3 o = toRAS(c.origin), n = toRAS(glm::normalize(c.normal));
    vtkNew<vtkPlane> plane;
    plane->SetOrigin(o.x, o.y, o.z);
    plane->SetNormal(n.x, n.y, n.z);
    mapper->AddClippingPlane(plane);
  }
  auto volume = vtkSmartPointer<vtkVolume>::New();
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  placeInRAS(volume, ct.geometry);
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
