#include "vtkLAOLightFilter.h"

#include "LAOImageGeometry.h"

#include "LAOCore/Error.h"
#include "LAOCore/Halo.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/ParameterTable.h"
#include "LAOIO/Presets.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkExtentTranslator.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationIntegerRequestKey.h>
#include <vtkInformationVector.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkLAOLightFilter);

struct vtkLAOLightFilter::Internals {
  lao::Settings settings; // its LAO rows are the filter's parameters
  std::string preset = "ct-bone";
  vtkSmartPointer<vtkColorTransferFunction> color;
  vtkSmartPointer<vtkPiecewiseFunction> opacity;
  std::string text; // GetParameterText's result
};

namespace {
using SDDP = vtkStreamingDemandDrivenPipeline;

const lao::ParameterField* laoRow(const char* key) {
  const lao::ParameterField* f = key ? lao::findParameterField(key) : nullptr;
  return f && f->isLAO() && f->offeredBy(lao::kParaView) ? f : nullptr;
}

using lao::paraview::geometryOf;

// The HU of `box` (indices of the image's extent), rounded (halves away from zero) and clamped to int16 as
// the engine's other readers do: only the box is converted, not the image the source gave.
lao::Volume volumeOf(vtkImageData* image, vtkDataArray* scalars, const lao::IndexBox& box) {
  int e[6];
  image->GetExtent(e);
  const lao::Geometry all = geometryOf(image);
  lao::Geometry g = all;
  g.dims = box.dims();
  g.origin = all.indexToPhysical(glm::dvec3(box.lo - glm::ivec3(e[0], e[2], e[4])));
  lao::Volume v(g);
  std::size_t n = 0;
  for (int k = box.lo.z; k <= box.hi.z; ++k)
    for (int j = box.lo.y; j <= box.hi.y; ++j)
      for (int i = box.lo.x; i <= box.hi.x; ++i, ++n) {
        int ijk[3] = {i, j, k};
        const double hu = scalars->GetTuple1(image->ComputePointId(ijk));
        if (std::isnan(hu))
          throw lao::Error("LAO Light: the CT array holds NaN at voxel (" + std::to_string(i) + ", " +
                           std::to_string(j) + ", " + std::to_string(k) + "), expected HU values");
        v.voxels[n] = static_cast<std::int16_t>(std::clamp(std::round(hu), -32768.0, 32767.0));
      }
  return v;
}

// The light of `own` as a VTK array: the pass's own buffer when it lit just that box (no copy), else the
// box's rows copied out of it (the halo's light is dropped with the pass's).
vtkSmartPointer<vtkDataArray> lightArray(lao::LightVolume light, const lao::IndexBox& held,
                                         const lao::IndexBox& own) {
  if (held.lo == own.lo && held.hi == own.hi)
    return lao::vtk::sharedArray(std::make_shared<const lao::LightVolume>(std::move(light)));
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetNumberOfComponents(3);
  array->SetNumberOfTuples(static_cast<vtkIdType>(own.voxelCount()));
  float* to = array->GetPointer(0);
  const std::size_t row = static_cast<std::size_t>(own.dims().x);
  for (int k = own.lo.z; k <= own.hi.z; ++k)
    for (int j = own.lo.y; j <= own.hi.y; ++j, to += 3 * row) {
      const glm::ivec3 at = glm::ivec3(own.lo.x, j, k) - held.lo;
      const glm::vec3* from = &light.at(at.x, at.y, at.z);
      std::copy(&from->x, &from->x + 3 * row, to);
    }
  return array;
}

lao::IndexBox boxOf(const int e[6]) {
  return lao::IndexBox::fromExtent(e);
}
// The extent a request returns: the piece of a piece request.
lao::IndexBox ownExtent(vtkInformation* out) {
  int ext[6];
  out->Get(SDDP::UPDATE_EXTENT(), ext);
  const int pieces =
      out->Has(SDDP::UPDATE_NUMBER_OF_PIECES()) ? out->Get(SDDP::UPDATE_NUMBER_OF_PIECES()) : 1;
  if (pieces <= 1) return boxOf(ext);
  // What the executive makes of the piece request before RequestData (CAN_PRODUCE_SUB_EXTENT): the same
  // translator, so the piece lit here is the piece returned.
  int piece[6];
  const int mode = out->Has(vtkExtentTranslator::UPDATE_SPLIT_MODE())
                       ? out->Get(vtkExtentTranslator::UPDATE_SPLIT_MODE())
                       : vtkExtentTranslator::BLOCK_MODE;
  vtkNew<vtkExtentTranslator> translator;
  translator->PieceToExtentThreadSafe(out->Get(SDDP::UPDATE_PIECE_NUMBER()), pieces,
                                      out->Get(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS()), ext, piece, mode, 0);
  return boxOf(piece);
}

// The halo a piece needs (none when not asked for).
glm::ivec3 haloFor(vtkInformation* in, const lao::LAOParameters& p, bool requestHalo) {
  lao::Geometry g;
  if (in->Has(vtkDataObject::SPACING())) {
    double s[3];
    in->Get(vtkDataObject::SPACING(), s);
    g.spacing = {s[0], s[1], s[2]};
  }
  if (!requestHalo || !(p.radius > 0.0) || !glm::all(glm::greaterThan(g.spacing, glm::dvec3(0.0))))
    return glm::ivec3(0);
  return lao::haloVoxels(g, p);
}

// Attributes as a field data array of (key, value) pairs.
vtkSmartPointer<vtkStringArray> keyValues(const char* name, const lao::AttributeMap& m) {
  auto a = vtkSmartPointer<vtkStringArray>::New();
  a->SetName(name);
  for (const auto& [key, value] : m) {
    a->InsertNextValue(key);
    a->InsertNextValue(value);
  }
  return a;
}
} // namespace

vtkLAOLightFilter::vtkLAOLightFilter() : Impl(new Internals) {
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS,
                               vtkDataSetAttributes::SCALARS);
}

vtkLAOLightFilter::~vtkLAOLightFilter() {
  delete this->Impl;
}

void vtkLAOLightFilter::SetPreset(const char* nameOrPath) {
  const std::string p = nameOrPath ? nameOrPath : "";
  if (p == this->Impl->preset) return;
  this->Impl->preset = p;
  this->Modified();
}

const char* vtkLAOLightFilter::GetPreset() const {
  return this->Impl->preset.c_str();
}

void vtkLAOLightFilter::SetColorTransferFunction(vtkColorTransferFunction* f) {
  if (f == this->Impl->color) return;
  this->Impl->color = f;
  this->Modified();
}

void vtkLAOLightFilter::SetScalarOpacityFunction(vtkPiecewiseFunction* f) {
  if (f == this->Impl->opacity) return;
  this->Impl->opacity = f;
  this->Modified();
}

vtkMTimeType vtkLAOLightFilter::GetMTime() {
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Impl->color) t = std::max(t, this->Impl->color->GetMTime());
  if (this->Impl->opacity) t = std::max(t, this->Impl->opacity->GetMTime());
  return t;
}

void vtkLAOLightFilter::SetParameterNumber(const char* key, double v) {
  const lao::ParameterField* f = laoRow(key);
  if (!f || f->kind() == lao::FieldKind::Vec3 || f->kind() > lao::FieldKind::Vec3) {
    vtkErrorMacro("LAO Light: '" << (key ? key : "") << "' is not a numeric LAO parameter");
    return;
  }
  lao::Settings s = this->Impl->settings;
  lao::setNumericValue(*f, s, v);
  if (!lao::fieldEquals(*f, s, this->Impl->settings)) {
    this->Impl->settings = s;
    this->Modified();
  }
}

void vtkLAOLightFilter::SetParameterVector(const char* key, double x, double y, double z) {
  const lao::ParameterField* f = laoRow(key);
  if (!f || f->kind() != lao::FieldKind::Vec3) {
    vtkErrorMacro("LAO Light: '" << (key ? key : "") << "' is not a vector LAO parameter");
    return;
  }
  lao::Settings s = this->Impl->settings;
  lao::fieldValue<glm::dvec3>(*f, s) = {x, y, z};
  if (!lao::fieldEquals(*f, s, this->Impl->settings)) {
    this->Impl->settings = s;
    this->Modified();
  }
}

void vtkLAOLightFilter::SetParameterText(const char* key, const char* text) {
  const lao::ParameterField* f = laoRow(key);
  if (!f) {
    vtkErrorMacro("LAO Light: '" << (key ? key : "") << "' is not an LAO parameter");
    return;
  }
  lao::Settings s = this->Impl->settings;
  try {
    lao::parseField(*f, s, text ? text : "");
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return;
  }
  if (!lao::fieldEquals(*f, s, this->Impl->settings)) {
    this->Impl->settings = s;
    this->Modified();
  }
}

const char* vtkLAOLightFilter::GetParameterText(const char* key) {
  const lao::ParameterField* f = laoRow(key);
  this->Impl->text = f ? lao::formatField(*f, this->Impl->settings) : std::string();
  return f ? this->Impl->text.c_str() : nullptr;
}

int vtkLAOLightFilter::RequestInformation(vtkInformation*, vtkInformationVector**,
                                          vtkInformationVector* outputVector) {
  // Pieces: the executive then turns a piece request into an extent of the whole (vtkExtentTranslator).
  outputVector->GetInformationObject(0)->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

int vtkLAOLightFilter::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputVector,
                                           vtkInformationVector* outputVector) {
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  vtkInformation* out = outputVector->GetInformationObject(0);
  int whole[6];
  in->Get(SDDP::WHOLE_EXTENT(), whole);
  const lao::IndexBox own = ownExtent(out);
  const glm::ivec3 halo = haloFor(in, this->Impl->settings.lao, this->RequestHalo);
  std::copy(&halo.x, &halo.x + 3, this->Halo);
  // The piece grown by the halo, asked for as one extent: an image source reads just that (a source that
  // cannot gives more, and RequestData crops it). The ghost levels say the same to partitioned sources.
  const auto grown = own.grown(halo, boxOf(whole)).extent();
  in->Set(SDDP::UPDATE_EXTENT(), grown.data(), 6);
  in->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  in->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
  const int ghosts =
      out->Has(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS()) ? out->Get(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS()) : 0;
  in->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), ghosts + std::max({halo.x, halo.y, halo.z}));
  return 1;
}

int vtkLAOLightFilter::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                   vtkInformationVector* outputVector) {
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  vtkInformation* out = outputVector->GetInformationObject(0);
  int ext[6], inExt[6];
  out->Get(SDDP::UPDATE_EXTENT(), ext);
  input->GetExtent(inExt);
  const lao::IndexBox own = boxOf(ext);
  // The input may hold more than the grown piece (a source that reads whole): light only the grown piece,
  // so each rank's light depends on its halo alone.
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  int whole[6];
  in->Get(SDDP::WHOLE_EXTENT(), whole);
  lao::IndexBox held = own.grown(haloFor(in, this->Impl->settings.lao, this->RequestHalo), boxOf(whole));
  held = {glm::max(held.lo, boxOf(inExt).lo), glm::min(held.hi, boxOf(inExt).hi)};
  if (own.empty()) {
    output->Initialize();
    return 1;
  }
  if (glm::any(glm::lessThan(own.lo, held.lo)) || glm::any(glm::greaterThan(own.hi, held.hi))) {
    vtkErrorMacro("LAO Light: the input extent does not hold the requested one");
    return 0;
  }
  // An empty array name (a proxy made before its input ran) means the active scalars.
  vtkDataArray* scalars = this->GetInputArrayToProcess(0, inputVector);
  if (!scalars) scalars = input->GetPointData()->GetScalars();
  if (!scalars || scalars->GetNumberOfComponents() != 1) {
    vtkErrorMacro("LAO Light: the input needs a point array of HU with one component");
    return 0;
  }
  try {
    lao::VolumeProperty vp;
    if (this->Impl->color && this->Impl->opacity) {
      vp.color = lao::vtk::fromVTK(this->Impl->color.Get());
      vp.scalarOpacity = lao::vtk::fromVTK(this->Impl->opacity.Get());
    } else
      vp = lao::findPreset(this->Impl->preset).volumeProperty;
    vtkSmartPointer<vtkDataArray> array;
    { // the pass (its CT copy and field) is gone before the output's arrays are made
      const lao::Volume ct = volumeOf(input, scalars, held);
      lao::LAOReference lao(ct, vp, this->Impl->settings.lao);
      lao.lightOnly(own.lo - held.lo, own.hi - held.lo); // the halo is read, not lit
      lao::LAOComputeOptions options;
      options.progress = [this](double f) { this->UpdateProgress(f); };
      lao.computeAll(options);
      this->TracedVoxels = static_cast<vtkIdType>(lao.tracedPoints());
      array = lightArray(lao.takeResult(), held, own);
    }
    this->OwnVoxels = static_cast<vtkIdType>(own.voxelCount());
    this->HaloVoxels = static_cast<vtkIdType>(held.voxelCount() - own.voxelCount());

    // The input's point arrays on the own extent (ghost marks dropped: the halo is not returned), then the
    // light.
    output->SetExtent(ext);
    vtkPointData* from = input->GetPointData();
    vtkPointData* to = output->GetPointData();
    to->CopyFieldOff(vtkDataSetAttributes::GhostArrayName());
    to->CopyAllocate(from, this->OwnVoxels);
    vtkIdType n = 0;
    for (int k = ext[4]; k <= ext[5]; ++k)
      for (int j = ext[2]; j <= ext[3]; ++j)
        for (int i = ext[0]; i <= ext[1]; ++i) {
          int ijk[3] = {i, j, k};
          to->CopyData(from, input->ComputePointId(ijk), n++);
        }
    array->SetName("LAOLight");
    to->AddArray(array);
    if (scalars->GetName()) to->SetActiveScalars(scalars->GetName()); // the CT, for what draws it
    // What the light was made with, for what draws it (the LAO Volume representation): the LAO parameters
    // (emission, Delta_0, clip planes) and the main TF with its shading coefficients, as the MRML attributes.
    output->GetFieldData()->AddArray(keyValues("LAOParameters", this->Impl->settings.lao.toAttributes()));
    output->GetFieldData()->AddArray(keyValues("LAOVolumeProperty", vp.toAttributes()));
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkLAOLightFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Preset: " << this->Impl->preset << "\n";
  for (const lao::ParameterField& f : lao::parameterFields())
    if (laoRow(f.key)) os << indent << f.key << ": " << lao::formatField(f, this->Impl->settings) << "\n";
  os << indent << "RequestHalo: " << this->RequestHalo << "\n";
  os << indent << "Halo: " << this->Halo[0] << " " << this->Halo[1] << " " << this->Halo[2] << "\n";
}
