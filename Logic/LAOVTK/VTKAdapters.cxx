#include "LAOVTK/VTKAdapters.h"

#include "LAOCore/Error.h"
#include "LAOCore/LargeBuffer.h"

#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkType.h>
#include <vtkVersion.h>
#include <vtkVolumeProperty.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace lao {
namespace vtk {

namespace {
// The owners of the buffers VTK arrays read in place (sharedArray), by data pointer; one entry per array.
std::mutex sharedMutex;
std::unordered_multimap<const void*, std::shared_ptr<const void>> sharedOwners;

// VTK's free function of those arrays (VTK_DATA_ARRAY_USER_DEFINED): drops the array's owner entry.
void releaseShared(void* data) {
  std::shared_ptr<const void> owner;
  {
    std::lock_guard<std::mutex> lock(sharedMutex);
    auto it = sharedOwners.find(data);
    if (it == sharedOwners.end()) return;
    owner = std::move(it->second);
    sharedOwners.erase(it);
  }
  releaseInBackground(std::move(owner));
}

template <typename Array, typename T>
vtkSmartPointer<Array> wrap(T* data, std::size_t values, int components, std::shared_ptr<const void> owner) {
  {
    std::lock_guard<std::mutex> lock(sharedMutex);
    sharedOwners.emplace(data, std::move(owner));
  }
  auto array = vtkSmartPointer<Array>::New();
  array->SetNumberOfComponents(components);
  array->SetArray(data, static_cast<vtkIdType>(values), 0, Array::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(releaseShared);
  return array;
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSamplesPerInterval = 32;

Geometry geometryFromMatrix(const glm::ivec3& dims, vtkMatrix4x4* m, const char* what) {
  if (!m) throw Error(cat(what, ": no matrix given"));
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(m->GetElement(r, c)))
        throw Error(cat(what, ": element [", r, "][", c, "] is not finite"));
  if (m->GetElement(3, 0) != 0.0 || m->GetElement(3, 1) != 0.0 || m->GetElement(3, 2) != 0.0 ||
      m->GetElement(3, 3) != 1.0)
    throw Error(cat(what, ": bottom row is (", m->GetElement(3, 0), ", ", m->GetElement(3, 1), ", ",
                    m->GetElement(3, 2), ", ", m->GetElement(3, 3), "), expected (0, 0, 0, 1)"));
  Geometry g;
  g.dims = dims;
  glm::dmat3 rasDirection(1.0);
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 col(m->GetElement(0, c), m->GetElement(1, c), m->GetElement(2, c));
    g.spacing[c] = glm::length(col);
    if (!(g.spacing[c] > 0.0))
      throw Error(
          cat(what, ": column ", c, " (axis ", "ijk"[c], ") has zero length, expected a spacing > 0"));
    rasDirection[c] = col / g.spacing[c];
  }
  // Same tolerance as Geometry::validate; a sheared grid has no lao::Geometry.
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      const double cosine = glm::dot(rasDirection[a], rasDirection[b]);
      if (std::abs(cosine) > 1e-4)
        throw Error(cat(what, ": axes ", "ijk"[a], " and ", "ijk"[b], " are not orthogonal (cosine ", cosine,
                        "): sheared matrices are not supported"));
    }
  g.direction = lpsRAS(rasDirection);
  g.origin = lpsRAS(glm::dvec3(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3)));
  g.validate(what);
  return g;
}

void setImageGeometry(vtkImageData* image, const Geometry& g) {
  image->SetDimensions(g.dims.x, g.dims.y, g.dims.z);
  image->SetSpacing(g.spacing.x, g.spacing.y, g.spacing.z);
  const glm::dvec3 o = lpsRAS(g.origin);
  image->SetOrigin(o.x, o.y, o.z);
  const glm::dmat3 d = lpsRAS(g.direction);
  double rowMajor[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rowMajor[3 * r + c] = d[c][r];
  image->SetDirectionMatrix(rowMajor);
}

template <typename T> void convertScalars(const T* src, std::vector<std::int16_t>& dst) {
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  for (std::size_t n = 0; n < dst.size(); ++n) {
    if constexpr (std::is_same_v<T, std::int16_t>) {
      dst[n] = src[n];
    } else {
      double v = static_cast<double>(src[n]);
      if (std::isnan(v)) throw Error(cat("fromImageData: voxel ", n, " is NaN, expected a number"));
      v = std::round(v); // halves away from zero
      dst[n] = static_cast<std::int16_t>(v < lo ? lo : (v > hi ? hi : v));
    }
  }
}

// One VTK node: x, value (1 or 3 used), and the midpoint/sharpness of the interval it starts.
struct Node {
  double x;
  std::array<double, 3> v;
  double midpoint, sharpness;
};
struct Sample {
  double x;
  std::array<double, 3> v;
};

// Nodes -> lao points: joins nodes one ulp apart (toVTK's duplicate nudge), samples curved intervals and
// turns out-of-range values (clamping off, range colours) into points one ulp beyond the ends.
template <typename Eval>
std::vector<Sample> nodesToSamples(const std::vector<Node>& nodes, bool sampleAll, const Sample* below,
                                   const Sample* above, Eval eval) {
  std::vector<Sample> out;
  const std::size_t n = nodes.size();
  if (n == 0) return out;
  std::vector<double> x(n);
  x[n - 1] = nodes[n - 1].x;
  for (std::size_t i = n - 1; i-- > 0;)
    x[i] = nodes[i + 1].x == std::nextafter(nodes[i].x, kInf) ? x[i + 1] : nodes[i].x;
  if (below) out.push_back({std::nextafter(nodes.front().x, -kInf), below->v});
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back({x[i], nodes[i].v});
    if (i + 1 == n || x[i] == x[i + 1]) continue;
    const bool curved = nodes[i].midpoint != 0.5 || nodes[i].sharpness != 0.0;
    if (!curved && !sampleAll) continue;
    const double x0 = nodes[i].x, w = nodes[i + 1].x - x0;
    for (int k = 1; k < kSamplesPerInterval; ++k) {
      const double xs = x0 + w * k / kSamplesPerInterval;
      out.push_back({xs, eval(xs)});
    }
  }
  if (above) out.push_back({std::nextafter(nodes.back().x, kInf), above->v});
  return out;
}

// lao x values -> VTK x values: the earlier point of equal x moves one ulp down (VTK would replace it).
template <typename P> std::vector<double> nudgedX(const std::vector<P>& points) {
  std::vector<double> x(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) x[i] = points[i].x;
  for (std::size_t i = x.size(); i-- > 1;)
    if (x[i - 1] >= x[i]) x[i - 1] = std::nextafter(x[i], -kInf);
  return x;
}

} // namespace

vtkSmartPointer<vtkMatrix4x4> ijkToRAS(const Geometry& g) {
  const glm::dmat3 a =
      lpsRAS(g.direction) * glm::dmat3(glm::dvec3(g.spacing.x, 0.0, 0.0), glm::dvec3(0.0, g.spacing.y, 0.0),
                                       glm::dvec3(0.0, 0.0, g.spacing.z));
  const glm::dvec3 t = lpsRAS(g.origin);
  auto m = vtkSmartPointer<vtkMatrix4x4>::New(); // identity
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m->SetElement(r, c, a[c][r]);
    m->SetElement(r, 3, t[r]);
  }
  return m;
}

Geometry geometryFromIJKToRAS(const glm::ivec3& dims, vtkMatrix4x4* ijkToRASMatrix) {
  return geometryFromMatrix(dims, ijkToRASMatrix, "IJKToRAS");
}

vtkSmartPointer<vtkImageData> toImageData(const Volume& v) {
  v.geometry.validate("toImageData");
  if (v.voxels.size() != v.geometry.voxelCount())
    throw Error(cat("toImageData: ", v.voxels.size(), " voxels, expected ", v.geometry.voxelCount()));
  auto image = vtkSmartPointer<vtkImageData>::New();
  setImageGeometry(image, v.geometry);
  image->AllocateScalars(VTK_SHORT, 1);
  std::memcpy(image->GetScalarPointer(), v.voxels.data(), v.voxels.size() * sizeof(std::int16_t));
  return image;
}

vtkSmartPointer<vtkImageData> toImageData(const LightVolume& light) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "glm::vec3 must be three packed floats");
  light.geometry.validate("toImageData (light)");
  if (light.voxels.size() != light.geometry.voxelCount())
    throw Error(
        cat("toImageData (light): ", light.voxels.size(), " voxels, expected ", light.geometry.voxelCount()));
  auto image = vtkSmartPointer<vtkImageData>::New();
  setImageGeometry(image, light.geometry);
  image->AllocateScalars(VTK_FLOAT, 3);
  std::memcpy(image->GetScalarPointer(), light.voxels.data(), light.voxels.size() * sizeof(glm::vec3));
  return image;
}

Volume fromImageData(vtkImageData* image, vtkMatrix4x4* ijkToRASMatrix) {
  if (!image) throw Error("fromImageData: no image given");
  int ext[6];
  image->GetExtent(ext);
  const glm::ivec3 dims(ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1);
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0)
    throw Error(cat("fromImageData: image is empty (extent ", ext[0], "..", ext[1], ", ", ext[2], "..",
                    ext[3], ", ", ext[4], "..", ext[5], ")"));
  vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars) throw Error("fromImageData: image has no point scalars");
  const int comps = scalars->GetNumberOfComponents();
  if (comps != 1)
    throw Error(cat("fromImageData: scalars '", scalars->GetDataTypeAsString(), "' have ", comps,
                    " components, expected 1 (a scalar CT volume)"));

  Geometry g;
  if (ijkToRASMatrix) {
    g = geometryFromMatrix(dims, ijkToRASMatrix, "fromImageData: IJKToRAS");
  } else {
    // The image's own index -> physical map as a 4x4, read like an IJKToRAS (negative spacing flips an axis).
    const double* s = image->GetSpacing();
    const double* o = image->GetOrigin();
    vtkMatrix3x3* d = image->GetDirectionMatrix();
    vtkNew<vtkMatrix4x4> m;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m->SetElement(r, c, d->GetElement(r, c) * s[c]);
      m->SetElement(r, 3, o[r]);
    }
    g = geometryFromMatrix(dims, m.GetPointer(), "fromImageData: image geometry");
  }
  // VTK indexes points by extent; lao's voxel 0 is the extent start.
  g.origin = g.indexToPhysical(glm::dvec3(ext[0], ext[2], ext[4]));

  Volume v(g);
  if (static_cast<std::size_t>(scalars->GetNumberOfTuples()) != v.voxels.size())
    throw Error(cat("fromImageData: ", scalars->GetNumberOfTuples(), " scalars, expected ", v.voxels.size(),
                    " (the extent's voxel count)"));
  const void* p = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType()) {
  case VTK_SHORT:
    convertScalars(static_cast<const std::int16_t*>(p), v.voxels);
    break;
  case VTK_UNSIGNED_SHORT:
    convertScalars(static_cast<const std::uint16_t*>(p), v.voxels);
    break;
  case VTK_CHAR:
    convertScalars(static_cast<const char*>(p), v.voxels);
    break;
  case VTK_SIGNED_CHAR:
    convertScalars(static_cast<const signed char*>(p), v.voxels);
    break;
  case VTK_UNSIGNED_CHAR:
    convertScalars(static_cast<const unsigned char*>(p), v.voxels);
    break;
  case VTK_INT:
    convertScalars(static_cast<const int*>(p), v.voxels);
    break;
  case VTK_FLOAT:
    convertScalars(static_cast<const float*>(p), v.voxels);
    break;
  case VTK_DOUBLE:
    convertScalars(static_cast<const double*>(p), v.voxels);
    break;
  default:
    throw Error(cat("fromImageData: scalar type '", scalars->GetDataTypeAsString(),
                    "' is not supported, expected short, unsigned short, char, int, float or double"));
  }
  return v;
}

ColorFunction fromVTK(vtkColorTransferFunction* f) {
  ColorFunction out;
  if (!f) return out;
  std::vector<Node> nodes(static_cast<std::size_t>(f->GetSize()));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    double n[6];
    f->GetNodeValue(static_cast<int>(i), n);
    nodes[i] = {n[0], {n[1], n[2], n[3]}, n[4], n[5]};
  }
  // Outside the nodes VTK gives the range colour if enabled, else the end colour (clamping) or black.
  Sample below{0.0, {0.0, 0.0, 0.0}}, above{0.0, {0.0, 0.0, 0.0}};
  if (f->GetUseBelowRangeColor()) f->GetBelowRangeColor(below.v.data());
  if (f->GetUseAboveRangeColor()) f->GetAboveRangeColor(above.v.data());
  const bool clamp = f->GetClamping() != 0;
  // Other colour spaces and the log scale interpolate non-linearly in RGB over x.
  const bool sampleAll = f->GetColorSpace() != VTK_CTF_RGB || f->GetScale() != VTK_CTF_LINEAR;
  const auto samples =
      nodesToSamples(nodes, sampleAll, f->GetUseBelowRangeColor() || !clamp ? &below : nullptr,
                     f->GetUseAboveRangeColor() || !clamp ? &above : nullptr, [f](double x) {
                       std::array<double, 3> rgb;
                       f->GetColor(x, rgb.data());
                       return rgb;
                     });
  for (const Sample& s : samples) out.points.push_back({s.x, glm::dvec3(s.v[0], s.v[1], s.v[2])});
  return out;
}

ScalarFunction fromVTK(vtkPiecewiseFunction* f) {
  ScalarFunction out;
  if (!f) return out;
  std::vector<Node> nodes(static_cast<std::size_t>(f->GetSize()));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    double n[4];
    f->GetNodeValue(static_cast<int>(i), n);
    nodes[i] = {n[0], {n[1], 0.0, 0.0}, n[2], n[3]};
  }
  // UseLogScale is there from VTK 9.1 (Debian's); older VTK only interpolates linearly.
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 1, 0)
  const bool sampleAll = f->GetUseLogScale();
#else
  const bool sampleAll = false;
#endif
  const Sample zero{0.0, {0.0, 0.0, 0.0}};
  const bool clamp = f->GetClamping() != 0;
  const auto samples =
      nodesToSamples(nodes, sampleAll, clamp ? nullptr : &zero, clamp ? nullptr : &zero, [f](double x) {
        return std::array<double, 3>{f->GetValue(x), 0.0, 0.0};
      });
  for (const Sample& s : samples) out.points.push_back({s.x, s.v[0]});
  return out;
}

void toVTK(const ColorFunction& in, vtkColorTransferFunction* out) {
  if (!out) throw Error("toVTK: no vtkColorTransferFunction given");
  out->RemoveAllPoints();
  out->ClampingOn();
  out->SetColorSpaceToRGB();
  out->SetScaleToLinear();
  out->UseBelowRangeColorOff();
  out->UseAboveRangeColorOff();
  const std::vector<double> x = nudgedX(in.points);
  for (std::size_t i = 0; i < x.size(); ++i)
    out->AddRGBPoint(x[i], in.points[i].rgb.r, in.points[i].rgb.g, in.points[i].rgb.b);
}

void toVTK(const ScalarFunction& in, vtkPiecewiseFunction* out) {
  if (!out) throw Error("toVTK: no vtkPiecewiseFunction given");
  out->RemoveAllPoints();
  out->ClampingOn();
#if VTK_VERSION_NUMBER >= VTK_VERSION_CHECK(9, 1, 0)
  out->UseLogScaleOff();
#endif
  const std::vector<double> x = nudgedX(in.points);
  for (std::size_t i = 0; i < x.size(); ++i) out->AddPoint(x[i], in.points[i].y);
}

VolumeProperty fromVTK(vtkVolumeProperty* p) {
  VolumeProperty vp;
  vp.color = fromVTK(p->GetRGBTransferFunction(0));
  vp.scalarOpacity = fromVTK(p->GetScalarOpacity(0));
  vp.shade = p->GetShade(0) != 0;
  vp.ambient = p->GetAmbient(0);
  vp.diffuse = p->GetDiffuse(0);
  vp.specular = p->GetSpecular(0);
  vp.specularPower = p->GetSpecularPower(0);
  return vp;
}

vtkSmartPointer<vtkShortArray> sharedArray(std::shared_ptr<std::vector<short>> data, int components) {
  if (!data || data->empty()) throw Error("sharedArray: no data");
  short* p = data->data();
  const std::size_t n = data->size();
  return wrap<vtkShortArray>(p, n, components, std::move(data));
}

vtkSmartPointer<vtkFloatArray> sharedArray(std::shared_ptr<const LightVolume> light) {
  if (!light || light->voxels.empty()) throw Error("sharedArray: no light");
  // VTK arrays are writable: a script that writes through this one changes the published light it shows
  // (the pipeline computes on its own buffers, never on a published light).
  auto* p = const_cast<float*>(&light->voxels[0].x);
  const std::size_t n = 3 * light->voxels.size();
  return wrap<vtkFloatArray>(p, n, 3, std::move(light));
}

} // namespace vtk
} // namespace lao
