#include "LAOVTK/LAOPresentation.h"

#include "LAOCore/Classification.h"
#include "LAOCore/Error.h"
#include "LAOCore/LargeBuffer.h"
#include "LAOVTK/VTKAdapters.h"
#include "LAOVTK/VTKEmbeddedFiles.h"

#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPlane.h>
#include <vtkPlaneCollection.h>
#include <vtkPointData.h>
#include <vtkShaderProperty.h>
#include <vtkShortArray.h>
#include <vtkUniforms.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lao::vtk {

namespace {
// Resources/Shaders, embedded at build time; $LAO_SHADER_DIR overrides them for development (as the GL
// passes' shaders).
std::string shaderText(const std::string& name) {
  if (const char* dir = std::getenv("LAO_SHADER_DIR")) {
    std::ifstream in(std::string(dir) + "/" + name);
    if (in) {
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }
  }
  for (const EmbeddedFile& f : embeddedFiles())
    if (name == f.name) return f.text;
  throw Error(cat("shader file '", name, "' is not among the embedded shaders"));
}

// A piecewise function over [lo, hi] as one over [x0, x1] (x' = x0 + (x - lo) / (hi - lo) * (x1 - x0)),
// with nodes at both ends: exact, as both are piecewise linear.
void remapped(const ScalarFunction& f, double lo, double hi, double x0, double x1,
              vtkPiecewiseFunction* out) {
  out->RemoveAllPoints();
  out->ClampingOn();
  const double w = std::max(hi - lo, 1e-6);
  auto add = [&](double x) {
    out->AddPoint(x0 + (x - lo) / w * (x1 - x0), std::clamp(f.evaluate(x), 0.0, 1.0));
  };
  add(lo);
  for (const ScalarPoint& p : f.points)
    if (p.x > lo && p.x < hi) add(p.x);
  add(hi);
}
} // namespace

EmissionTable emissionTable(const LAOParameters& p) {
  EmissionTable t;
  if (!p.emission.enabled) return t;
  std::vector<double> xs;
  for (const ColorPoint& c : p.emission.color.points) xs.push_back(c.x);
  for (const ScalarPoint& s : p.emission.strength.points) xs.push_back(s.x);
  if (xs.empty()) return t;
  t.on = true;
  t.lo = *std::min_element(xs.begin(), xs.end());
  t.hi = std::max(*std::max_element(xs.begin(), xs.end()), t.lo + 1e-3);
  for (int i = 0; i < kEmissionTableSize; ++i) {
    glm::dvec3 c;
    const double s = emissionStrength(p, t.lo + (t.hi - t.lo) * i / (kEmissionTableSize - 1), &c);
    for (int k = 0; k < 3; ++k) t.rgb[i][k] = static_cast<float>(s * c[k]);
  }
  return t;
}

bool ShadingVariant::operator==(const ShadingVariant& o) const {
  return rgb == o.rgb && useLight == o.useLight && phong == o.phong && emission == o.emission &&
         quadratic == o.quadratic && jitter == o.jitter && flat == o.flat && compositable == o.compositable;
}

std::string laoShadingDeclarations(const ShadingVariant& v) {
  // VTK's own tag first: its declarations stay, ours follow them.
  return cat("//VTK::Shading::Dec\n#define LAO_RGB_LIGHT ", int(v.rgb), "\n#define LAO_USE_LIGHT ",
             int(v.useLight), "\n#define LAO_PHONG ", int(v.phong), "\n#define LAO_EMISSION ",
             int(v.emission), "\n#define LAO_QUADRATIC ", int(v.quadratic), "\n#define LAO_JITTER ",
             int(v.jitter), "\n#define LAO_FLAT_LIGHT ", int(v.flat), "\n#define LAO_COMPOSITABLE ",
             int(v.compositable), "\n#define LAO_EMISSION_TABLE ", kEmissionTableSize, "\n",
             shaderText("vtk_lao_shading_dec.glsl"));
}

std::string laoShadingImplementation() {
  return shaderText("vtk_lao_shading_impl.glsl");
}

std::string laoShadingExit() {
  // After the ray: VTK's own exit code stays, then a premultiplied colour no brighter than its opacity.
  return "//VTK::Shading::Exit\n#if LAO_COMPOSITABLE\n  g_fragColor.rgb = min(g_fragColor.rgb, "
         "vec3(g_fragColor.a));\n#endif\n";
}

LAOPresentation::LAOPresentation(Placement placement, vtkVolumeProperty* property, vtkShaderProperty* shader)
    : placement_(placement), image_(vtkSmartPointer<vtkImageData>::New()),
      property_(property ? vtkSmartPointer<vtkVolumeProperty>(property)
                         : vtkSmartPointer<vtkVolumeProperty>::New()),
      shader_(shader ? vtkSmartPointer<vtkShaderProperty>(shader)
                     : vtkSmartPointer<vtkShaderProperty>::New()) {
  updateUniforms(); // every uniform the replacement reads is declared before the first frame
}

LAOPresentation::~LAOPresentation() = default;

vtkImageData* LAOPresentation::image() const {
  return image_;
}
vtkVolumeProperty* LAOPresentation::property() const {
  return property_;
}
vtkShaderProperty* LAOPresentation::shaderProperty() const {
  return shader_;
}

void LAOPresentation::setDisplayVolume(const DisplayVolume& d) {
  if (d.empty()) throw Error("setDisplayVolume: no display volume");
  const bool ranges =
      d.lo != display_.lo || d.hi != display_.hi || d.components != display_.components || display_.empty();
  releaseInBackground(std::move(display_.data)); // the previous buffer: freed off this thread
  display_ = d;
  flat_ = 0.0f;
  const Geometry& g = d.geometry;
  image_->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
  if (placement_ == Placement::Physical)
    image_->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  else
    image_->SetSpacing(1.0, 1.0, 1.0);
  image_->SetOrigin(0.0, 0.0, 0.0);
  // A new array: the mapper re-uploads. It reads d's buffer in place and keeps it alive while VTK holds
  // it; the buffer it replaces is freed off this thread (sharedArray).
  vtkSmartPointer<vtkShortArray> scalars = sharedArray(d.data, d.components);
  scalars->SetName("LAO");
  image_->GetPointData()->SetScalars(scalars);
  image_->Modified();
  if (ranges) updateProperty();
  updateUniforms();
}

void LAOPresentation::setTransferFunctions(const VolumeProperty& vp, const LAOParameters& p) {
  vp_ = vp;
  lao_ = p;
  if (!display_.empty()) updateProperty();
  updateUniforms();
}

void LAOPresentation::setRenderSettings(const RenderSettings& rs) {
  rs_ = rs;
  updateUniforms();
}

void LAOPresentation::setFlatLight(float f) {
  flat_ = std::max(0.0f, f);
  updateUniforms();
}

void LAOPresentation::setInteractive(bool on) {
  interactive_ = on;
  updateUniforms();
}

void LAOPresentation::setCompositable(bool on) {
  compositable_ = on;
  updateUniforms();
}

double LAOPresentation::sampleDistance() const {
  const glm::dvec3 s = display_.empty() ? glm::dvec3(1.0) : display_.geometry.spacing;
  return rs_.stepFactor * (placement_ == Placement::Physical ? std::min({s.x, s.y, s.z}) : 1.0);
}

void LAOPresentation::updateProperty() {
  vtkVolumeProperty* p = property_;
  const bool rgb = display_.components == 4;
  p->SetIndependentComponents(rgb ? 0 : 1);
  p->SetInterpolationTypeToLinear(); // the light is reconstructed trilinearly, as the HU
  p->ShadeOff();                     // the replacement shades
  vtkNew<vtkColorTransferFunction> color;
  toVTK(vp_.color, color); // over HU: VTK builds the table over component 0's range, the HU
  p->SetColor(0, color);
  const double lo = display_.lo[0], hi = std::max<double>(display_.hi[0], lo + 1.0);
  const int oc = rgb ? 3 : 0; // whose range VTK builds the opacity table over
  vtkNew<vtkPiecewiseFunction> opacity;
  remapped(vp_.scalarOpacity, lo, hi, display_.lo[oc],
           std::max<double>(display_.hi[oc], display_.lo[oc] + 1.0), opacity);
  p->SetScalarOpacity(0, opacity);
  // Delta_0 (mm) in the image's units; VTK reads component 0's (independent) or 3's (dependent).
  const Geometry& g = display_.geometry;
  double unit = opacityUnitDistance(lao_, g);
  if (placement_ == Placement::IJK) unit /= std::cbrt(g.spacing.x * g.spacing.y * g.spacing.z);
  for (int c = 0; c < 4; ++c) p->SetScalarOpacityUnitDistance(c, unit);
  if (!rgb) { // component 1, the grey light, draws nothing of its own
    vtkNew<vtkPiecewiseFunction> none;
    none->AddPoint(display_.lo[1], 0.0);
    none->AddPoint(display_.hi[1], 0.0);
    p->SetScalarOpacity(1, none);
    vtkNew<vtkColorTransferFunction> black;
    black->AddRGBPoint(display_.lo[1], 0, 0, 0);
    black->AddRGBPoint(display_.hi[1], 0, 0, 0);
    p->SetColor(1, black);
    p->SetShade(1, 0);
  }
  p->Modified();
}

void LAOPresentation::updateShader() {
  ShadingVariant v;
  v.rgb = display_.empty() || display_.components == 4;
  v.useLight = rs_.shading == Shading::LAO || rs_.shading == Shading::LAOPhong;
  // During a drag lao+phong draws LAO alone: its gradient costs 6 texture reads a sample (2.6x the frame
  // on llvmpipe); the still frame after the release has it again. Phong alone keeps its gradient.
  v.phong = rs_.shading == Shading::Phong || (rs_.shading == Shading::LAOPhong && !interactive_);
  v.emission = rs_.emission && emissionTable(lao_).on;
  v.quadratic = rs_.quadraticLight && !interactive_;
  v.jitter = rs_.jitter && !interactive_;
  v.flat = flat_ > 0.0f;
  v.compositable = compositable_;
  if (shaderInstalled_ && v == installed_) return;
  shader_->ClearAllFragmentShaderReplacements();
  shader_->AddFragmentShaderReplacement("//VTK::Shading::Dec", true, laoShadingDeclarations(v), false);
  shader_->AddFragmentShaderReplacement("//VTK::Shading::Impl", true, laoShadingImplementation(), false);
  shader_->AddFragmentShaderReplacement("//VTK::Shading::Exit", true, laoShadingExit(), false);
  installed_ = v;
  shaderInstalled_ = true;
}

void LAOPresentation::updateUniforms() {
  updateShader();
  vtkUniforms* u = shader_->GetFragmentCustomUniforms();
  u->SetUniformf("u_laoFlatLight", flat_);
  u->SetUniformf("u_laoExposure", static_cast<float>(rs_.exposure));
  const float ka = static_cast<float>(vp_.ambient), kd = static_cast<float>(vp_.diffuse);
  u->SetUniformf("u_laoKa", ka);
  u->SetUniformf("u_laoKd", kd);
  u->SetUniformf("u_laoKs", static_cast<float>(vp_.specular));
  u->SetUniformf("u_laoSpecularPower", static_cast<float>(vp_.specularPower));
  u->SetUniformf("u_laoNorm", 1.0f / std::max(1e-6f, ka + kd)); // RendererCore.h, laoNorm
  const glm::dvec3 s = display_.empty() ? glm::dvec3(1.0) : display_.geometry.spacing;
  const float spacing[3] = {static_cast<float>(s.x), static_cast<float>(s.y), static_cast<float>(s.z)};
  u->SetUniform3f("u_laoSpacing", spacing);
  // Component 0's data range, over which VTK builds the TF tables, and the light's unit.
  float hu[2] = {0.0f, 1.0f};
  if (!display_.empty()) {
    hu[0] = display_.lo[0];
    hu[1] = std::max<float>(display_.hi[0], display_.lo[0] + 1);
  }
  u->SetUniform2f("u_laoHURange", hu);
  u->SetUniformf("u_laoLightUnit", display_.empty() ? 1.0f : display_.unit);
  const EmissionTable e = emissionTable(lao_);
  u->SetUniformf("u_laoEmissionLo", static_cast<float>(e.lo));
  u->SetUniformf("u_laoEmissionHi", static_cast<float>(e.hi));
  float table[kEmissionTableSize][3];
  for (int i = 0; i < kEmissionTableSize; ++i) std::copy(e.rgb[i].begin(), e.rgb[i].end(), table[i]);
  u->SetUniform3fv("u_laoEmissionTable", kEmissionTableSize, table);
  shader_->Modified();
}

vtkSmartPointer<vtkMatrix4x4> rigidIndexToRAS(const Geometry& g) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  const glm::dvec3 o = lpsRAS(g.origin);
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 axis = lpsRAS(g.direction[c]);
    for (int r = 0; r < 3; ++r) m->SetElement(r, c, axis[r]);
    m->SetElement(c, 3, o[c]);
  }
  return m;
}

void toVTKPlanes(const std::vector<ClipPlane>& planes, vtkPlaneCollection* out) {
  out->RemoveAllItems();
  for (const ClipPlane& c : planes) {
    const glm::dvec3 o = lpsRAS(c.origin), n = lpsRAS(glm::normalize(c.normal));
    vtkNew<vtkPlane> plane; // VTK keeps dot(n, p - o) >= 0 too
    plane->SetOrigin(o.x, o.y, o.z);
    plane->SetNormal(n.x, n.y, n.z);
    out->AddItem(plane);
  }
}

} // namespace lao::vtk
